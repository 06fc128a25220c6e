"""Compiled per-fish loops of the rivalry leaves and the territory question (numba).

A fight involves one to a few fish per tree tick, where a dozen small numpy calls per
leaf cost far more than the arithmetic; each kernel here is one call per leaf visit and
reproduces its numpy formulation bit for bit (same operations in the same order, no
fast-math; the oracles are in tests/fish/test_rivalry_kernels.py):

* :func:`home_intruders` — for every fish with a home, the nearest fish of its species
  to that home that is neither itself nor its partner (``territory``);
* :func:`display_update` — Display's broadside circling, back-off and statuses;
* :func:`attack_update` — Chase's pursuit and statuses;
* :func:`feint_update` — FeintAttack's dash, turn-away and statuses.

Import this module lazily (inside functions): ``btstudio validate`` never loads numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from btstudio.bt.status import FAILED, RUNNING, SUCCESS

_SUCCESS, _FAILED, _RUNNING = int(SUCCESS), int(FAILED), int(RUNNING)  # compile-time constants
BACK_OFF = 0.75  # a displaying fish backs off inside this share of its display distance
BRAKE_MARGIN = 2.0  # the feint turns away at twice the braking distance (and a latency)


@njit(cache=True, nogil=True)
def _norm3(x: float, y: float, z: float) -> float:
    """``np.linalg.norm`` of one 3-vector (numpy sums the squares left to right)."""
    return np.sqrt(x * x + y * y + z * z)


@njit(cache=True, nogil=True)
def home_intruders(
    position: np.ndarray,
    home: np.ndarray,
    partner: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
    dist: np.ndarray,
    who: np.ndarray,
) -> None:
    """Per fish with a home, written in place: the distance from its home of the nearest
    other fish of its species that is not its partner, and that fish (ties: the lower
    index); ``inf`` / -1 rows are left for fish without a home or without such a fish.

    Species ``g`` are the world fish ``order[starts[g]:starts[g + 1]]`` in increasing
    order. The distance is ``sqrt(sum((home - p) ** 2))`` as ``Perception.nearest_to``
    computed it."""
    for g in range(starts.shape[0] - 1):
        lo, hi = starts[g], starts[g + 1]
        for a in range(lo, hi):
            i = order[a]
            hx, hy, hz = home[i, 0], home[i, 1], home[i, 2]
            if np.isnan(hx):
                continue
            best, pick = np.inf, -1
            for b in range(lo, hi):
                j = order[b]
                if j == i or j == partner[i]:
                    continue
                d = _norm3(hx - position[j, 0], hy - position[j, 1], hz - position[j, 2])
                if d < best:
                    best, pick = d, j
            dist[i] = best
            who[i] = pick


@njit(cache=True, nogil=True)
def _clip(x: float, low: float, high: float) -> float:
    """``np.clip`` of one float (NaN stays NaN; ties keep the bound, as numpy does)."""
    if np.isnan(x):
        return x
    v = x if x > low else low
    return v if v < high else high


@njit(cache=True, nogil=True)
def circle_point(
    fish: int,
    other: int,
    radius: float,
    position: np.ndarray,
    forward: np.ndarray,
    body_length: np.ndarray,
    size: np.ndarray,
    out: np.ndarray,
) -> None:
    """``fighting.circle_target`` for one fish, written into ``out`` (3,): the point to
    seek to circle ``other`` at ``radius``, flank turned to it."""
    rx = position[fish, 0] - position[other, 0]
    rz = position[fish, 2] - position[other, 2]
    ry = 0.0
    dist = _norm3(rx, ry, rz)
    if dist > 1e-9:
        scale = max(dist, 1e-9)
        rx, ry, rz = rx / scale, ry / scale, rz / scale
    else:
        rx, ry, rz = 1.0, 0.0, 0.0
    tx, ty, tz = rz, 0.0, -rx
    dot = tx * forward[fish, 0] + ty * forward[fish, 1] + tz * forward[fish, 2]
    sense = -1.0 if dot < 0 else 1.0
    inward = _clip(2.0 * (dist - radius) / max(radius, 1e-9), -1.0, 1.0)
    hx = sense * tx - inward * rx
    hy = sense * ty - inward * ry
    hz = sense * tz - inward * rz
    norm = _norm3(hx, hy, hz)
    hx, hy, hz = hx / norm, hy / norm, hz / norm
    margin = max(0.03, body_length[fish])
    out[0] = _clip(position[fish, 0] + 0.1 * hx, margin, size[0] - margin)
    out[1] = _clip(position[other, 1], margin, size[1] - margin)
    out[2] = _clip(position[fish, 2] + 0.1 * hz, margin, size[2] - margin)


@njit(cache=True, nogil=True)
def circle_targets(
    fish: np.ndarray,
    other: np.ndarray,
    radius: float,
    position: np.ndarray,
    forward: np.ndarray,
    body_length: np.ndarray,
    size: np.ndarray,
) -> np.ndarray:
    """:func:`circle_point` for each pair ``fish[i]``, ``other[i]`` (shape (n, 3))."""
    out = np.empty((fish.shape[0], 3))
    for i in range(fish.shape[0]):
        circle_point(fish[i], other[i], radius, position, forward, body_length, size, out[i])
    return out


@njit(cache=True, nogil=True)
def _rival_left(
    fish: int,
    rival: int,
    radii: float,
    position: np.ndarray,
    home: np.ndarray,
    territory_radius: np.ndarray,
) -> bool:
    """``fighting.rival_left`` for one fish (False without a rival or a home)."""
    if rival < 0:
        return False
    d = _norm3(
        position[rival, 0] - home[fish, 0],
        position[rival, 1] - home[fish, 1],
        position[rival, 2] - home[fish, 2],
    )
    return d >= radii * territory_radius[fish]


@njit(cache=True, nogil=True)
def _rival_distance(fish: int, rival: int, position: np.ndarray) -> float:
    """Centre distance to the rival (``inf`` without one)."""
    if rival < 0:
        return np.inf
    return _norm3(
        position[fish, 0] - position[rival, 0],
        position[fish, 1] - position[rival, 1],
        position[fish, 2] - position[rival, 2],
    )


@njit(cache=True, nogil=True)
def display_update(
    fish: np.ndarray,
    started: np.ndarray,
    time: float,
    rival: np.ndarray,
    position: np.ndarray,
    forward: np.ndarray,
    body_length: np.ndarray,
    home: np.ndarray,
    territory_radius: np.ndarray,
    size: np.ndarray,
    distance: float,
    speed: float,
    leave: float,
    duration: float,
    display_target: np.ndarray,
    evade_index: np.ndarray,
    speed_factor: np.ndarray,
    seek_target: np.ndarray,
    status: np.ndarray,
) -> None:
    """Display's update for the world fish ``fish`` (``started``: when each began):
    the intents written in place, the statuses into ``status`` (see
    ``fighting.Display``)."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        r = rival[f]
        has = r >= 0
        display_target[f] = 1.0 if has else 0.0
        near = has and _rival_distance(f, r, position) < BACK_OFF * distance
        evade_index[f] = r if near else -1
        speed_factor[f] = 1.3 if near else speed
        if has:
            circle_point(f, r, distance, position, forward, body_length, size, seek_target[f])
        gone = _rival_left(f, r, leave, position, home, territory_radius)
        late = time - started[i] >= duration - 1e-9
        status[i] = _FAILED if not has else (_SUCCESS if gone or late else _RUNNING)


@njit(cache=True, nogil=True)
def attack_update(
    fish: np.ndarray,
    started: np.ndarray,
    duration: np.ndarray,
    time: float,
    rival: np.ndarray,
    position: np.ndarray,
    home: np.ndarray,
    territory_radius: np.ndarray,
    chase_off: float,
    pursue_index: np.ndarray,
    status: np.ndarray,
) -> None:
    """Chase's update for the world fish ``fish``: pursuit written in place, statuses
    into ``status`` (see ``fighting._Attack``)."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        r = rival[f]
        pursue_index[f] = r if r >= 0 else -1
        off = _rival_left(f, r, chase_off, position, home, territory_radius)
        late = time - started[i] >= duration[i] - 1e-9
        status[i] = _FAILED if r < 0 else (_SUCCESS if off or late else _RUNNING)


@njit(cache=True, nogil=True)
def feint_update(
    fish: np.ndarray,
    started: np.ndarray,
    turned: np.ndarray,
    time: float,
    dt: float,
    rival: np.ndarray,
    position: np.ndarray,
    velocity: np.ndarray,
    max_force: np.ndarray,
    mass: np.ndarray,
    home: np.ndarray,
    territory_radius: np.ndarray,
    params: np.ndarray,
    pursue_index: np.ndarray,
    evade_index: np.ndarray,
    chasing: np.ndarray,
    status: np.ndarray,
) -> None:
    """FeintAttack's update for the world fish ``fish``: ``turned`` (when each turned
    away, -1 not yet) and the intents written in place, statuses into ``status``.

    ``params``: min_distance, duration, retreat, chase_off (see ``fighting.FeintAttack``).
    """
    min_distance, duration, retreat, chase_off = params[0], params[1], params[2], params[3]
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        r = rival[f]
        has = r >= 0
        dist = _rival_distance(f, r, position)
        o = r if has else f
        scale = max(dist, 1e-9)
        ux = (position[o, 0] - position[f, 0]) / scale
        uy = (position[o, 1] - position[f, 1]) / scale
        uz = (position[o, 2] - position[f, 2]) / scale
        closing = max(
            (velocity[f, 0] - velocity[o, 0]) * ux
            + (velocity[f, 1] - velocity[o, 1]) * uy
            + (velocity[f, 2] - velocity[o, 2]) * uz,
            0.0,
        )
        brake = max_force[f] / mass[f]
        reach = BRAKE_MARGIN * (closing * closing) / (2.0 * brake) + 2.0 * closing * dt
        t = turned[i]
        if has and t < 0 and dist - min_distance <= reach + 0.005:
            t = time
        turned[i] = t
        away = t >= 0
        pursue_index[f] = r if has and not away else -1
        evade_index[f] = r if has and away else -1
        chasing[f] = has and not away
        off = _rival_left(f, r, chase_off, position, home, territory_radius)
        dash_over = not away and time - started[i] >= duration - 1e-9
        retreated = away and time - t >= retreat - 1e-9
        no_room = started[i] == time and dist < min_distance
        if not has or no_room:
            status[i] = _FAILED
        elif off or dash_over or retreated:
            status[i] = _SUCCESS
        else:
            status[i] = _RUNNING


@njit(cache=True, nogil=True)
def go_home_update(
    fish: np.ndarray,
    position: np.ndarray,
    home: np.ndarray,
    territory_radius: np.ndarray,
    arrive: float,
    seek_target: np.ndarray,
    status: np.ndarray,
) -> None:
    """GoHome's update for the world fish ``fish``: the home at the fish's own height as
    the seek target of a fish with a home (in place), statuses into ``status`` (FAILED
    without a home, SUCCESS within ``arrive`` territory radii across the ground)."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        d = np.hypot(position[f, 0] - home[f, 0], position[f, 2] - home[f, 2])
        if np.isnan(d):
            status[i] = _FAILED
            continue
        seek_target[f, 0] = home[f, 0]
        seek_target[f, 1] = position[f, 1]
        seek_target[f, 2] = home[f, 2]
        status[i] = _SUCCESS if d <= arrive * territory_radius[f] else _RUNNING
