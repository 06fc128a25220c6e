"""Feedback geometry drawn whatever overlays are on: the selected fish's outline and the
ripples of recent taps on the glass.

Both are :class:`LineSet`s built from the frame alone (fish joints, tap points and ages),
so the live view, ``btstudio shot`` and the tests draw exactly the same thing.
"""

from __future__ import annotations

import numpy as np

from btstudio.render.frame import FrameInput, TankView
from btstudio.render.line_geometry import LineSet, circles, concat, frames_of

Array = np.ndarray

OUTLINE_COLOUR = (1.0, 0.95, 0.25, 1.0)
OUTLINE_MARGIN = 0.006  # metres between the body and its outline
RIPPLE_SECONDS = 0.6  # a tap's rings expand and fade over this long
RIPPLE_RINGS = 3
RIPPLE_RADIUS = 0.07  # metres: the outermost ring's final radius
RIPPLE_COLOUR = (0.85, 0.97, 1.0)


def _body_width(t: Array, length: float) -> Array:
    """Half-width along the body (t = 0 snout .. 1 tail): full near the front, thin tail."""
    return length * (0.02 + 0.11 * np.sin(np.pi * np.clip(t, 0.0, 1.0) ** 0.7))


def fish_outline(joints: Array) -> LineSet:
    """Closed contours around a fish's spine ``joints`` (J, 3), snout first: in its
    vertical plane (reads from the side) and in its horizontal plane (from above), each
    drawn twice a few millimetres apart so the outline reads even with 1 px lines.

    One compiled call (:mod:`.outline_kernels`, imported here: only drawing needs it);
    :func:`fish_outline_reference` is the same in numpy.
    """
    joints = np.ascontiguousarray(joints, dtype=np.float64)
    if len(joints) < 2 or float(np.sqrt((np.diff(joints, axis=0) ** 2).sum(axis=1)).sum()) <= 1e-9:
        return LineSet.empty()
    from btstudio.render.outline_kernels import outline_segments

    segments = outline_segments(joints, _MARGINS, _WIDTHS)
    return LineSet(segments.astype(np.float32), _outline_colours(len(segments)))


_MARGINS = np.array([OUTLINE_MARGIN, 1.7 * OUTLINE_MARGIN])  # a doubled line reads as bold
_WIDTHS = np.array([1.0, 0.7])  # the vertical, the horizontal half-width: fish are tall


def fish_outline_reference(joints: Array) -> LineSet:
    """:func:`fish_outline` in numpy (the tests' oracle for the kernel)."""
    joints = np.asarray(joints, float)
    if len(joints) < 2:
        return LineSet.empty()
    seg = np.linalg.norm(np.diff(joints, axis=0), axis=1)
    length = float(seg.sum())
    if length <= 1e-9:
        return LineSet.empty()
    t = np.concatenate([[0.0], np.cumsum(seg)]) / length
    fwd = np.vstack([joints[0] - joints[1], joints[:-1] - joints[1:]])
    _, side, up = frames_of(fwd)
    ahead, behind = fwd[0] / np.linalg.norm(fwd[0]), fwd[-1] / np.linalg.norm(fwd[-1])
    # four loops at once (drawn every frame): each margin (a doubled line reads as bold)
    # in the vertical plane, then in the horizontal one (fish are taller than wide)
    margin = np.repeat([OUTLINE_MARGIN, 1.7 * OUTLINE_MARGIN], 2)[:, None, None]
    offset = np.stack([up, 0.7 * side, up, 0.7 * side])  # (4, J, 3)
    reach = margin + 0.03 * length
    head = joints[0] + reach * ahead  # (4, 1, 3)
    tail = joints[-1] - reach * behind
    spread = (_body_width(t, length)[None, :, None] + margin) * offset
    ring = np.concatenate([head, joints + spread, tail, (joints - spread)[:, ::-1], head], 1)
    segments = np.stack([ring[:, :-1], ring[:, 1:]], axis=2).reshape(-1, 2, 3)
    return LineSet(segments.astype(np.float32), _outline_colours(len(segments)))


def _outline_colours(count: int) -> Array:
    return np.broadcast_to(np.asarray(OUTLINE_COLOUR, np.float32), (count, 4)).copy()


def selection_outline(frame: FrameInput) -> LineSet:
    """The outline of ``frame.selected`` (empty when no fish is selected)."""
    if frame.selected is None:
        return LineSet.empty()
    try:
        joints = frame.fish.joints_of(int(frame.selected))
    except IndexError:
        return LineSet.empty()
    return fish_outline(joints)


def _glass_axes(point: Array, tank: TankView) -> tuple[Array, Array]:
    """Two unit vectors spanning the tank face nearest ``point``."""
    size = np.asarray(tank.size, float)
    gaps = np.concatenate([np.abs(point), np.abs(size - point)])
    normal = int(np.argmin(gaps)) % 3
    axes = [np.eye(3)[k] for k in range(3) if k != normal]
    return axes[0], axes[1]


def ripples(frame: FrameInput) -> LineSet:
    """Expanding, fading rings on the glass at each tap younger than RIPPLE_SECONDS."""
    taps = np.asarray(frame.taps, float).reshape(-1, 4)
    sets = []
    for x, y, z, age in taps:
        if not 0.0 <= age < RIPPLE_SECONDS:
            continue
        point = np.array([x, y, z])
        a, b = _glass_axes(point, frame.tank)
        phase = age / RIPPLE_SECONDS
        for k in range(RIPPLE_RINGS):
            grow = phase - 0.2 * k  # rings start one after another
            if grow <= 0.0:
                continue
            radius = RIPPLE_RADIUS * min(grow / (1.0 - 0.2 * k), 1.0)
            alpha = float(np.clip(1.0 - phase, 0.0, 1.0))
            sets.append(
                LineSet.of(
                    circles(point[None], a[None], b[None], np.array([radius]), 32),
                    (*RIPPLE_COLOUR, alpha),
                )
            )
    return concat(sets)


def feedback_lines(frame: FrameInput) -> LineSet:
    """Everything this module draws for ``frame``."""
    return concat([selection_outline(frame), ripples(frame)])
