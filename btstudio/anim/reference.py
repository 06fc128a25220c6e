"""The vectorised numpy reference of the animation frame (the tests' oracle).

:class:`ReferenceLocomotion` is the animation as it ran before the compiled kernels
(:mod:`.kernels`): numpy only, vectorised over fish and segments, one object per species.
The kernel :class:`~.locomotion.Locomotion` must give the same poses to 1e-9; the
benchmark's per-fish Python loop checks this one in turn.

One :class:`ReferenceLocomotion` serves all fish of one species (one spine layout: segment count
and bone fractions are species constants; body length varies per fish). Each frame::

    pose = loco.update(positions, velocities, forwards, dt)   # arrays (fish, 3)

1. the speed (smoothed) sets the tail-beat frequency and amplitude (:mod:`.gait`);
2. the lateral wave advances - spring/mass chain (default), travelling-sine reference,
   or none (``path`` mode) - per fish (:meth:`set_mode`);
3. the head's path gets new support points and is smoothed (:mod:`.path_buffer`,
   :mod:`.path_smoothing`);
4. the wave, blended by a percentage that drops in tight turns, is laid onto the path
   and the curve bender places the joints (:mod:`.curve_bender`), then the stiffness
   flattens the joint angles;
5. segment frames and fin angles follow.

Positions are the snout (joint 0); metres and seconds, y up unless ``up`` is given.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from btstudio.anim.curve_bender import bend, stiffen, unit_tangent, vertex_frames
from btstudio.anim.fins import FinAngles, FinOscillators, FinParams
from btstudio.anim.gait import SpringTuning, beat_frequency, tail_amplitude, wave_gain
from btstudio.anim.path_buffer import PathBuffer
from btstudio.anim.path_smoothing import subdivide
from btstudio.anim.pose import LocomotionDebug, Pose
from btstudio.anim.segment_frames import segment_frames
from btstudio.anim.sine_spine import sine_offsets
from btstudio.anim.spine_params import MODES, SpineParams
from btstudio.anim.spring_spine import SpringSpine
from btstudio.anim.vec import einsum

WORLD_UP = np.array([0.0, 1.0, 0.0])
BLEND_TIME = 0.25  # seconds: time constant of the turn-dependent blend
TRIM_MARGIN = 4  # support points kept beyond the tail's section
CHUNK = 1024  # fish bent at once; larger populations go in chunks (cache locality)


def _as_rows(value: np.ndarray | None, n: int, default: np.ndarray) -> np.ndarray:
    if value is None:
        return np.broadcast_to(default, (n, 3))
    out = np.asarray(value, dtype=float)
    return np.broadcast_to(out, (n, 3)) if out.ndim == 1 else out


class ReferenceLocomotion:
    """Animation state of the fish of one species, vectorised over fish and segments."""

    def __init__(
        self,
        spine: SpineParams,
        fins: FinParams,
        rng: np.random.Generator,
        body_lengths: np.ndarray | None = None,
        positions: np.ndarray | None = None,
        forwards: np.ndarray | None = None,
    ) -> None:
        self.spine = spine
        self.fin_params = fins
        self.rng = rng
        self.tuning = SpringTuning.from_params(spine)
        self.segments = spine.segments
        fractions = spine.bone_array
        spacing_frac = 0.5 * float(fractions.min())
        self.capacity = int(math.ceil(1.7 / spacing_frac)) + 8
        eff = spacing_frac / (2.0 if spine.smoothing else 1.0)
        # sections searched per bone: the arc of a bone bent round a tight turn
        # Path vertices searched per bone: skip those within 0.7 bone lengths of arc (they
        # are inside its sphere), reach 1.3 bone lengths (the arc of a bone bent round a
        # turn of radius ~0.6 bone lengths; tighter turns fall back to the last window
        # section, lengths still exact).
        self.windows: list[tuple[int, int]] = []
        for f in fractions:
            skip = max(0, int(math.floor(0.7 * float(f) / eff)) - 1)
            self.windows.append((skip, int(math.ceil(1.3 * float(f) / eff)) + 2 - skip))
        self._spacing_frac = spacing_frac
        self.body_length = np.zeros(0)
        self.bones = np.zeros((0, self.segments))
        self.speed = np.zeros(0)
        self.blend = np.zeros(0)
        self.turn = np.zeros(0)
        self.mode = np.zeros(0, dtype=np.int64)
        self.spring = SpringSpine(self.tuning, self.segments)
        self.paths = PathBuffer(self.capacity)
        self.fins = FinOscillators(fins)
        self._last: dict[str, Any] = {}
        if body_lengths is not None:
            n = len(body_lengths)
            pos = np.zeros((n, 3)) if positions is None else positions
            fwd = np.tile([1.0, 0.0, 0.0], (n, 1)) if forwards is None else forwards
            self.add_fish(body_lengths, pos, fwd)

    @property
    def theta(self) -> np.ndarray:
        """Drive phase per fish (radians): the tail-beat clock every wave model uses."""
        return self.spring.phase

    @property
    def n_fish(self) -> int:
        return int(self.body_length.shape[0])

    def add_fish(
        self, body_lengths: np.ndarray, positions: np.ndarray, forwards: np.ndarray
    ) -> np.ndarray:
        """Append fish lying straight behind ``positions`` along ``-forwards``; their indices."""
        lengths = np.asarray(body_lengths, dtype=float).reshape(-1)
        n = lengths.shape[0]
        pos = np.asarray(positions, dtype=float).reshape(n, 3)
        fwd = np.asarray(forwards, dtype=float).reshape(n, 3)
        fwd = fwd / np.linalg.norm(fwd, axis=1, keepdims=True)
        start = self.n_fish
        self.body_length = np.concatenate([self.body_length, lengths])
        self.bones = np.concatenate([self.bones, lengths[:, None] * self.spine.bone_array[None]])
        self.speed = np.concatenate([self.speed, np.zeros(n)])
        self.blend = np.concatenate([self.blend, np.full(n, self.spine.blend / 100.0)])
        self.turn = np.concatenate([self.turn, np.zeros(n)])
        self.mode = np.concatenate([self.mode, np.full(n, MODES.index(self.spine.mode))])
        self.spring.add(self.rng.uniform(0.0, 2 * math.pi, n))
        self.paths.add(pos, fwd, self._spacing_frac * lengths)
        self.fins.add(self.rng.uniform(0.0, 2 * math.pi, n))
        self._last = {}
        return np.arange(start, start + n)

    def remove_fish(self, indices: np.ndarray) -> None:
        """Delete fish ``indices``; later fish move down, keeping their order."""
        keep = np.ones(self.n_fish, dtype=bool)
        keep[np.asarray(indices, dtype=np.int64)] = False
        for name in ("body_length", "bones", "speed", "blend", "turn", "mode"):
            setattr(self, name, getattr(self, name)[keep])
        self.spring.remove(keep)
        self.paths.remove(keep)
        self.fins.remove(keep)
        self._last = {}

    def reset(self, indices: np.ndarray, positions: np.ndarray, forwards: np.ndarray) -> None:
        """Teleport fish: straight body behind ``positions``, spine at rest."""
        idx = np.asarray(indices, dtype=np.int64)
        fwd = np.asarray(forwards, dtype=float).reshape(len(idx), 3)
        fwd = fwd / np.linalg.norm(fwd, axis=1, keepdims=True)
        self.paths.reseed(idx, np.asarray(positions, dtype=float).reshape(len(idx), 3), fwd)
        self.spring.rest(idx)

    def set_mode(self, indices: np.ndarray | slice, mode: str) -> None:
        """Choose the lateral wave model (``spring``, ``sine`` or ``path``) of fish."""
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        self.mode[indices] = MODES.index(mode)

    def _offsets(self, half_tail: np.ndarray) -> np.ndarray:
        spring_on = self.mode == 0
        if spring_on.all():
            return self.spring.z
        out = np.zeros((self.n_fish, self.segments))
        out[spring_on] = self.spring.z[spring_on]
        sine_on = self.mode == 1
        if sine_on.any():
            out[sine_on] = sine_offsets(
                self.tuning,
                self.segments,
                self.theta[sine_on],
                half_tail[sine_on],
                self.spine.tail_gain,
            )
        return out

    def _turn_factor(self) -> np.ndarray:
        p = self.spine
        span = p.turn_blend_end - p.turn_blend_start
        drop = np.clip((np.degrees(self.turn) - p.turn_blend_start) / span, 0.0, 1.0)
        return 1.0 - drop * (1.0 - p.turn_blend_min / 100.0)

    def update(
        self,
        positions: np.ndarray,
        velocities: np.ndarray,
        forwards: np.ndarray,
        dt: float,
        up: np.ndarray | None = None,
    ) -> Pose:
        """Advance every fish by ``dt`` seconds and return its pose."""
        n = self.n_fish
        if n == 0:
            return self._empty_pose()
        pos = np.asarray(positions, dtype=float)
        fwd = np.asarray(forwards, dtype=float)
        ups = _as_rows(up, n, WORLD_UP)
        p = self.spine
        speed_now = np.sqrt(einsum("ij,ij->i", velocities, velocities))
        alpha = 1.0 if p.speed_smoothing <= 0 else 1.0 - math.exp(-dt / p.speed_smoothing)
        self.speed += alpha * (speed_now - self.speed)
        u = self.speed / self.body_length
        freq = beat_frequency(p, u)
        half_tail = 0.5 * tail_amplitude(p, u) * self.body_length
        dtheta = 2.0 * math.pi * freq * dt
        self.spring.advance(dtheta, half_tail * self.tuning.drive_scale)
        beta = 1.0 - math.exp(-dt / BLEND_TIME)
        self.blend += beta * (p.blend / 100.0 * self._turn_factor() - self.blend)
        offsets = self._offsets(half_tail) * (self.blend * wave_gain(p))[:, None]

        self.paths.push(pos)
        raw, raw_count = self.paths.logical(pos)
        centre = np.empty((n, self.segments + 1, 3))
        sections = np.empty((n, self.segments + 1), dtype=np.int64)
        geos = []
        for start in range(0, n, CHUNK):  # chunks keep the gathers inside the CPU caches
            c = slice(start, min(start + CHUNK, n))
            geos.append(
                self._bend_chunk(
                    c, raw, raw_count, offsets, fwd, ups, up is None, (centre, sections)
                )
            )
        tail_raw = sections[:, -1] // 2 if p.smoothing else sections[:, -1]
        self.paths.trim(tail_raw + 2 + TRIM_MARGIN)
        joints = stiffen(centre, self.bones, p.stiffness)
        seg_fwd, seg_side, seg_up = segment_frames(joints, ups)
        lag = np.where(self.mode == 0, self.segments, self.segments - 1) * self.tuning.stage_lag
        fins = self.fins.update(u, self.theta - lag, dt)
        self._last = {
            "raw": raw,
            "raw_count": raw_count,
            "paths": geos,
            "chunk": CHUNK,
            "centre": centre,
            "offsets": offsets,
            "joints": joints,
            "freq": freq,
        }
        unmeasured = np.full(n, np.nan)  # the reference does not measure the drawn beat
        return Pose(
            joints,
            seg_fwd,
            seg_side,
            seg_up,
            fins,
            freq,
            2.0 * half_tail,
            self.blend.copy(),
            unmeasured,
            unmeasured.copy(),
        )

    def _bend_chunk(
        self,
        c: slice,
        raw: np.ndarray,
        raw_count: np.ndarray,
        offsets: np.ndarray,
        fwd: np.ndarray,
        ups: np.ndarray,
        world_up: bool,
        out: tuple[np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray]:
        """Smooth, frame and bend the fish of slice ``c``: fills ``out`` and the turn angle.

        Returns the chunk's path geometry (6, fish, m) and valid vertex counts (debug).
        """
        raw, raw_count, fwd = raw[:, c], raw_count[c], fwd[c]
        n = raw.shape[1]
        if self.spine.smoothing:
            geo = np.empty((6, n, 2 * raw.shape[2] - 1))
            count = subdivide(raw, raw_count, geo[:3])
        else:
            geo = np.empty((6, n, raw.shape[2]))
            geo[:3] = raw
            count = raw_count
        tangents = vertex_frames(geo, count, fwd, ups[c], world_up=world_up)
        joints, sections = bend(geo, count, offsets[c], self.bones[c], fwd, self.windows)
        out[0][c] = joints
        out[1][c] = sections
        head_tangent = unit_tangent(tangents, np.zeros(n, dtype=np.int64), fwd)
        tail_tangent = unit_tangent(tangents, sections[:, -1], fwd)
        cos_turn = np.clip(einsum("ij,ij->i", head_tangent, tail_tangent), -1.0, 1.0)
        self.turn[c] = np.arccos(cos_turn)
        return geo, count

    def _empty_pose(self) -> Pose:
        s = self.segments
        none = np.zeros(0)
        fins = FinAngles(none, none.copy(), none.copy(), none.copy(), none.copy())
        frame = np.zeros((0, s, 3))
        return Pose(
            np.zeros((0, s + 1, 3)),
            frame,
            frame.copy(),
            frame.copy(),
            fins,
            none.copy(),
            none.copy(),
            none.copy(),
            none.copy(),
            none.copy(),
        )

    def debug(self, fish: int) -> LocomotionDebug:
        """Overlay data of fish ``fish`` from the last :meth:`update`."""
        if not self._last:
            raise RuntimeError("debug() needs an update() first")
        last = self._last
        rc = int(last["raw_count"][fish])
        chunk = last["chunk"]
        geo, count = last["paths"][fish // chunk]
        pc = int(count[fish % chunk])
        return LocomotionDebug(
            support_points=last["raw"][:, fish, :rc].T.copy(),
            support_count=rc,
            path=geo[:3, fish % chunk, :pc].T.copy(),
            sphere_centres=last["centre"][fish, :-1].copy(),
            sphere_radii=self.bones[fish].copy(),
            lateral_offsets=last["offsets"][fish].copy(),
            joints=last["joints"][fish].copy(),
            blend=float(self.blend[fish]),
            frequency=float(last["freq"][fish]),
            mode=MODES[int(self.mode[fish])],
        )
