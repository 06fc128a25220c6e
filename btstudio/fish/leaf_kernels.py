"""One compiled call per leaf visit: the fish leaves' per-fish tests and intents.

Each kernel does what its leaf's numpy formulation did (the same operations in the same
order, no fast-math, so the same bits; the oracles are in tests/fish/test_leaf_kernels.py)
and writes the leaf's statuses into ``status``, a fresh intp array the leaf allocated
(numba boxing a returned array costs more than ``np.empty``) and returns, so the runtime
skips normalising it (``Leaf.TRUSTED_OUTPUT``). Arguments are the fish the leaf ticks
(``fish``: world indices; per-agent values already gathered, or the whole row when the
batch is everyone) plus whole world arrays and plain numbers: a handful of ufuncs on a
few fish cost more than one compiled call (1-5 µs each on numpy 2.4), and each array
argument costs numba a type check and an unboxing, so there are no more than needed.

Import this module lazily (inside functions): ``btstudio validate`` never loads numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.fish.kernels import rest_hold
from btstudio.fish.leaves.base import CORNER_SPEED

_SUCCESS, _FAILED, _RUNNING = int(SUCCESS), int(FAILED), int(RUNNING)  # compile-time constants


@njit(cache=True, nogil=True)
def _in_corner(
    f: int, position: np.ndarray, radius: np.ndarray, margin: np.ndarray, cx: float, cz: float
) -> bool:
    """``Tank.in_corner`` for fish ``f`` (``cx``, ``cz``: the tank's centre): its body
    within ``margin[f]`` of an x wall and a z wall, ``|p - c| - ((c - r) - m) > 0``."""
    r, m = radius[f], margin[f]
    dx = np.abs(position[f, 0] - cx) - ((cx - r) - m)
    dz = np.abs(position[f, 2] - cz) - ((cz - r) - m)
    return dx > 0.0 and dz > 0.0


@njit(cache=True, nogil=True)
def _late(time: float, started: float, duration: float) -> bool:
    """``timed_out``: ``duration`` seconds have passed since ``started``."""
    return time - started >= duration - 1e-9


@njit(cache=True, nogil=True)
def _active(f: int, start: np.ndarray, end: np.ndarray, hour: float) -> bool:
    """``Traits.active_hours`` for fish ``f`` at ``hour`` (0..24): inside its species'
    active hours, which wrap past midnight when they start after they end."""
    s, e = start[f], end[f]
    if s <= e:
        return s <= hour and hour < e
    return hour >= s or hour < e


@njit(cache=True, nogil=True)
def _mates_within(
    f: int,
    radius: float,
    k: int,
    position: np.ndarray,
    species: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
    social: np.ndarray,
) -> int:
    """How many of fish ``f``'s ``k`` nearest school mates (``Perception.nearest_mates``)
    lie within ``radius``: its same-species fish within it, at most ``k`` (none for a
    species that is not social). Distances as the all-pairs kernel and the kd-tree
    compute them (``kernels.nearest_others``), so the same fish count."""
    g = species[f]
    if not social[g]:
        return 0
    count = 0
    for b in range(starts[g], starts[g + 1]):
        j = order[b]
        if j == f:
            continue
        dx = position[j, 0] - position[f, 0]
        dy = position[j, 1] - position[f, 1]
        dz = position[j, 2] - position[f, 2]
        if np.sqrt(dx * dx + dy * dy + dz * dz) < radius:
            count += 1
    return min(count, k)


@njit(cache=True, nogil=True)
def _most_needed(fish: np.ndarray, need: np.ndarray) -> int:
    """``int(need[fish].max())``: how many nearest mates the leaf asks for (species
    files give ``min_neighbours`` as an integer of at least 1)."""
    most = need[fish[0]] if fish.shape[0] else 1.0
    for i in range(1, fish.shape[0]):
        if need[fish[i]] > most:
            most = need[fish[i]]
    return int(most)


@njit(cache=True, nogil=True)
def _corner_speed(
    f: int,
    position: np.ndarray,
    radius: np.ndarray,
    body_length: np.ndarray,
    cx: float,
    cz: float,
    speed: float,
) -> float:
    """``out_of_corners``: ``speed``, raised to :data:`CORNER_SPEED` in a corner zone."""
    if _in_corner(f, position, radius, body_length, cx, cz):
        return speed if speed > CORNER_SPEED else CORNER_SPEED
    return speed


@njit(cache=True, nogil=True)
def timer_statuses(
    started: np.ndarray, duration: np.ndarray, time: float, status: np.ndarray
) -> None:
    """A timed action's statuses: SUCCESS once its duration passed, else RUNNING."""
    n = started.shape[0]
    for i in range(n):
        status[i] = _SUCCESS if _late(time, started[i], duration[i]) else _RUNNING


@njit(cache=True, nogil=True)
def pause_statuses(
    fish: np.ndarray,
    started: np.ndarray,
    duration: np.ndarray,
    time: float,
    position: np.ndarray,
    radius: np.ndarray,
    body_length: np.ndarray,
    cx: float,
    cz: float,
    status: np.ndarray,
) -> None:
    """Pause: the timer's statuses, SUCCESS at once for a fish in a corner zone."""
    n = fish.shape[0]
    for i in range(n):
        if _in_corner(fish[i], position, radius, body_length, cx, cz):
            status[i] = _SUCCESS
        else:
            status[i] = _SUCCESS if _late(time, started[i], duration[i]) else _RUNNING


@njit(cache=True, nogil=True)
def flag_statuses(fish: np.ndarray, flags: np.ndarray, want: bool, status: np.ndarray) -> None:
    """SUCCESS where ``flags[fish] == want``, else FAILED (IsSchooling)."""
    n = fish.shape[0]
    for i in range(n):
        status[i] = _SUCCESS if flags[fish[i]] == want else _FAILED


@njit(cache=True, nogil=True)
def rest_time_statuses(
    fish: np.ndarray, start: np.ndarray, end: np.ndarray, hour: float, status: np.ndarray
) -> None:
    """IsRestTime: SUCCESS outside the species' active hours (``start``, ``end`` per
    fish) at ``hour``, else FAILED."""
    for i in range(fish.shape[0]):
        status[i] = _FAILED if _active(fish[i], start, end, hour) else _SUCCESS


@njit(cache=True, nogil=True)
def above_statuses(
    fish: np.ndarray,
    values: np.ndarray,
    limits: np.ndarray,
    limit: float,
    per_fish: bool,
    status: np.ndarray,
) -> None:
    """SUCCESS where ``values[fish] > limits[fish]`` (``per_fish``) or ``> limit``, else
    FAILED (IsTired, IsHungry)."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        bound = limits[f] if per_fish else limit
        status[i] = _SUCCESS if values[f] > bound else _FAILED


@njit(cache=True, nogil=True)
def outside_band_statuses(
    fish: np.ndarray,
    position: np.ndarray,
    height: float,
    band_low: np.ndarray,
    band_high: np.ndarray,
    margin: float,
    status: np.ndarray,
) -> None:
    """IsOutsideDepthBand: SUCCESS where ``y / height`` is below ``band_low - margin`` or
    above ``band_high + margin``."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        y = position[f, 1] / height
        out = (y < band_low[f] - margin) or (y > band_high[f] + margin)
        status[i] = _SUCCESS if out else _FAILED


@njit(cache=True, nogil=True)
def _clip(x: float, low: float, high: float) -> float:
    """``np.clip`` of one float (NaN stays NaN)."""
    if np.isnan(x):
        return x
    v = x if x > low else low
    return v if v < high else high


@njit(cache=True, nogil=True)
def depth_band_update(
    fish: np.ndarray,
    position: np.ndarray,
    forward: np.ndarray,
    body_length: np.ndarray,
    band_low: np.ndarray,
    band_high: np.ndarray,
    height: float,
    sx: float,
    sy: float,
    sz: float,
    seek_target: np.ndarray,
    status: np.ndarray,
) -> None:
    """KeepDepthBand: seek 10 cm ahead at the band's middle height, kept a body length
    (at least 3 cm) from the side glass and 3 cm from bottom and surface (``sx, sy,
    sz``: the tank size); SUCCESS once inside the band, else RUNNING."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        low, high = band_low[f] * height, band_high[f] * height
        bl = body_length[f]
        side = 0.03 if bl <= 0.03 else bl  # np.maximum(0.03, bl): NaN stays NaN
        tx = position[f, 0] + forward[f, 0] * 0.1
        tz = position[f, 2] + forward[f, 2] * 0.1
        seek_target[f, 0] = _clip(tx, side, sx - side)
        seek_target[f, 1] = _clip(0.5 * (low + high), 0.03, sy - 0.03)
        seek_target[f, 2] = _clip(tz, side, sz - side)
        y = position[f, 1]
        status[i] = _SUCCESS if (y >= low) and (y <= high) else _RUNNING


@njit(cache=True, nogil=True)
def lost_school_statuses(
    fish: np.ndarray,
    position: np.ndarray,
    species: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
    social: np.ndarray,
    lost_radius: np.ndarray,
    scale: float,
    need: np.ndarray,
    schools: np.ndarray,
    status: np.ndarray,
) -> None:
    """HasLostSchool: SUCCESS for a schooling fish with fewer than ``need`` of its ``k``
    nearest mates within ``lost_radius * scale``, ``k`` the most any of ``fish`` needs
    (``species`` … ``social``: the tables of ``Perception.mate_tables``)."""
    n = fish.shape[0]
    k = _most_needed(fish, need)
    for i in range(n):
        f = fish[i]
        radius = lost_radius[f] * scale
        near = _mates_within(f, radius, k, position, species, order, starts, social)
        status[i] = _SUCCESS if schools[f] and near < need[f] else _FAILED


@njit(cache=True, nogil=True)
def wait_school_update(
    fish: np.ndarray,
    species: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
    social: np.ndarray,
    lost_radius: np.ndarray,
    need: np.ndarray,
    started: np.ndarray,
    timeout: float,
    time: float,
    position: np.ndarray,
    radius: np.ndarray,
    body_length: np.ndarray,
    cx: float,
    cz: float,
    speed: float,
    speed_factor: np.ndarray,
    status: np.ndarray,
) -> None:
    """WaitForSchool: the crawl's speed factor (raised in a corner zone, in place);
    SUCCESS with ``need`` of its ``k`` nearest mates within ``lost_radius`` (``k`` the
    most any of ``fish`` needs), FAILED after ``timeout``, else RUNNING."""
    n = fish.shape[0]
    k = _most_needed(fish, need)
    for i in range(n):
        f = fish[i]
        speed_factor[f] = _corner_speed(f, position, radius, body_length, cx, cz, speed)
        near = _mates_within(f, lost_radius[f], k, position, species, order, starts, social)
        if near >= need[f]:
            status[i] = _SUCCESS
        elif _late(time, started[i], timeout):
            status[i] = _FAILED
        else:
            status[i] = _RUNNING


@njit(cache=True, nogil=True)
def rival_statuses(
    fish: np.ndarray,
    position: np.ndarray,
    home: np.ndarray,
    partner: np.ndarray,
    species: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
    territory_radius: np.ndarray,
    scale: float,
    rival: np.ndarray,
    status: np.ndarray,
) -> None:
    """IsRivalTooClose: ``rival[fish]`` (in place) is the fish of its species nearest its
    home that is neither itself nor its partner (ties: the lower index), where that one
    is inside the territory radius x ``scale`` of the home, else -1; SUCCESS where there
    is one. ``rivalry_kernels.home_intruders``' search and distances for just these fish
    (``order``, ``starts``: the fish by species, ``Perception.mate_tables``)."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        hx, hy, hz = home[f, 0], home[f, 1], home[f, 2]
        best, pick = np.inf, -1
        if not np.isnan(hx):
            g = species[f]
            for b in range(starts[g], starts[g + 1]):
                j = order[b]
                if j == f or j == partner[f]:
                    continue
                dx, dy, dz = hx - position[j, 0], hy - position[j, 1], hz - position[j, 2]
                d = np.sqrt(dx * dx + dy * dy + dz * dz)
                if d < best:
                    best, pick = d, j
        who = pick if best < territory_radius[f] * scale else -1
        rival[f] = who
        status[i] = _SUCCESS if who >= 0 else _FAILED


@njit(cache=True, nogil=True)
def avoid_update(
    fish: np.ndarray,
    started: np.ndarray,
    duration: float,
    time: float,
    rival: np.ndarray,
    position: np.ndarray,
    rival_radius: np.ndarray,
    distance: float,
    evade_index: np.ndarray,
    status: np.ndarray,
) -> None:
    """AvoidRival: evade the rival (``evade_index``, in place); FAILED without one,
    SUCCESS once ``distance`` rival radii away or after ``duration``, else RUNNING."""
    n = fish.shape[0]
    for i in range(n):
        f = fish[i]
        r = rival[f]
        if r < 0:
            evade_index[f] = -1
            status[i] = _FAILED
            continue
        evade_index[f] = r
        dx = position[f, 0] - position[r, 0]
        dy = position[f, 1] - position[r, 1]
        dz = position[f, 2] - position[r, 2]
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        safe = d > distance * rival_radius[f]
        status[i] = _SUCCESS if safe or _late(time, started[i], duration) else _RUNNING


@njit(cache=True, nogil=True)
def rest_update(
    fish: np.ndarray,
    schools: np.ndarray,
    rest_aligned: np.ndarray,
    fatigue: np.ndarray,
    rested_threshold: np.ndarray,
    start: np.ndarray,
    end: np.ndarray,
    hour: float,
    position: np.ndarray,
    forward: np.ndarray,
    species: np.ndarray,
    rest_place: np.ndarray,
    resting: np.ndarray,
    rest_point: np.ndarray,
    place_radius: np.ndarray,
    body_length: np.ndarray,
    radius: np.ndarray,
    cx: float,
    cz: float,
    speed: float,
    seek_target: np.ndarray,
    speed_factor: np.ndarray,
    status: np.ndarray,
) -> None:
    """Rest: :func:`btstudio.fish.kernels.rest_hold` for the fish (aligned: a schooling
    species that rests aligned; done: rested and in its active hours), its seek targets
    and corner-raised speed factors written in place, its statuses into ``status``."""
    n = fish.shape[0]
    aligned = np.empty(n, dtype=np.bool_)
    done = np.empty(n, dtype=np.bool_)
    spot = np.empty((n, 3))
    for i in range(n):
        f = fish[i]
        aligned[i] = schools[f] and rest_aligned[f]
        done[i] = fatigue[f] <= rested_threshold[f] and _active(f, start, end, hour)
        for a in range(3):
            spot[i, a] = rest_point[f, a]
    target, held = rest_hold(
        fish,
        aligned,
        position,
        forward,
        species,
        rest_place,
        resting,
        spot,
        place_radius,
        body_length,
        done,
    )
    for i in range(n):
        f = fish[i]
        for a in range(3):
            seek_target[f, a] = target[i, a]
        speed_factor[f] = _corner_speed(f, position, radius, body_length, cx, cz, speed)
        status[i] = held[i]
