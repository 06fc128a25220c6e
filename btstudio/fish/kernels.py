"""Compiled per-fish loops of the fish layer (numba, GIL released).

Each kernel reproduces its numpy formulation bit for bit (same operations in the same
order, no fast-math), so swapping one in never changes a seeded run:

* :func:`nearest_others` — the all-pairs k nearest school mates of one species
  (``perception``), distances as the kd-tree computes them, ties to the lower index
  (a stable sort's order, NaN last); :func:`nearest_mates_grouped` runs it for every
  small species of a step in one call;
* :func:`flow_waypoints` — the flow-field cell lookup of every fish plus ``steps``
  moves along ``next_cell`` (``navigation.FlowField.waypoint``);
* :func:`rest_distances` and :func:`rest_approach` — GoToRestPlace's arithmetic
  around its flow-field waypoints (distance left, clamp, speed, statuses);
* :func:`rest_hold` — Rest's shared level headings, seek targets and statuses.

Import this module lazily (inside functions): ``btstudio validate`` never loads numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from btstudio.bt.status import FAILED, RUNNING, SUCCESS

_SUCCESS, _FAILED, _RUNNING = int(SUCCESS), int(FAILED), int(RUNNING)  # compile-time constants


@njit(cache=True, nogil=True)
def _before(a: float, b: float) -> bool:
    """Whether ``a`` sorts strictly before ``b`` (numpy's order: NaN after everything)."""
    if np.isnan(a):
        return False
    if np.isnan(b):
        return True
    return a < b


@njit(cache=True, nogil=True)
def nearest_others(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Distances and local indices of each point's ``min(k, m - 1)`` nearest other points.

    Equal to ``argsort(d, kind="stable")[:, :k]`` over the all-pairs distance matrix
    ``d[i, j] = |points[j] - points[i]|`` with ``d[i, i] = inf``.
    """
    m = points.shape[0]
    kk = min(k, m - 1)
    dist = np.empty((m, kk))
    index = np.empty((m, kk), dtype=np.int64)
    row = np.empty(m)
    for i in range(m):
        for j in range(m):
            dx = points[j, 0] - points[i, 0]
            dy = points[j, 1] - points[i, 1]
            dz = points[j, 2] - points[i, 2]
            row[j] = np.sqrt(dx * dx + dy * dy + dz * dz)
        row[i] = np.inf
        count = 0
        for j in range(m):
            dj = row[j]
            # stable insertion: after every kept entry that does not sort after dj
            pos = count
            while pos > 0 and _before(dj, dist[i, pos - 1]):
                pos -= 1
            if pos >= kk:
                continue
            last = min(count, kk - 1)
            for q in range(last, pos, -1):
                dist[i, q] = dist[i, q - 1]
                index[i, q] = index[i, q - 1]
            dist[i, pos] = dj
            index[i, pos] = j
            if count < kk:
                count += 1
    return dist, index


@njit(cache=True, nogil=True)
def flow_waypoints(
    positions: np.ndarray, cell_size: np.ndarray, next_cell: np.ndarray, steps: int
) -> np.ndarray:
    """The centre of the cell ``steps`` moves ahead on the flow field's path from each
    position (the position's cell clamped into the grid first)."""
    n = positions.shape[0]
    shape = next_cell.shape
    out = np.empty((n, 3))
    ijk = np.empty(3, dtype=np.int64)
    for r in range(n):
        for a in range(3):
            c = np.int64(np.floor(positions[r, a] / cell_size[a]))
            ijk[a] = min(max(c, 0), shape[a] - 1)
        for _ in range(max(1, steps)):
            i, j, k = ijk[0], ijk[1], ijk[2]
            ijk[0] = next_cell[i, j, k, 0]
            ijk[1] = next_cell[i, j, k, 1]
            ijk[2] = next_cell[i, j, k, 2]
        for a in range(3):
            out[r, a] = (ijk[a] + 0.5) * cell_size[a]
    return out


@njit(cache=True, nogil=True)
def nearest_mates_grouped(
    positions: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
    k: int,
    dist: np.ndarray,
    index: np.ndarray,
) -> None:
    """:func:`nearest_others` for several groups of fish in one call, written in place.

    Group ``g`` is the fish ``order[starts[g]:starts[g + 1]]`` (world indices); row
    ``f`` of ``dist`` / ``index`` receives fish ``f``'s ``min(k, m - 1)`` nearest other
    group members (world indices), the rest of the row is left as it was. The same
    operations in the same order as :func:`nearest_others` on the gathered points.
    """
    for g in range(starts.shape[0] - 1):
        members = order[starts[g] : starts[g + 1]]
        m = members.shape[0]
        if m < 2:
            continue
        points = np.empty((m, 3))
        for i in range(m):
            for a in range(3):
                points[i, a] = positions[members[i], a]
        d, j = nearest_others(points, k)
        for i in range(m):
            row = members[i]
            for q in range(d.shape[1]):
                dist[row, q] = d[i, q]
                index[row, q] = members[j[i, q]]


@njit(cache=True, nogil=True)
def rest_distances(
    positions: np.ndarray, spots: np.ndarray, place: np.ndarray, far_distance: float
) -> tuple[np.ndarray, np.ndarray]:
    """GoToRestPlace's distance left to the spot per fish (0 without a place) and
    whether the fish is still far (beyond ``far_distance``, flow field needed).

    ``norm(pos - where(has, spot, pos), axis=1)`` summed in numpy's order."""
    n = positions.shape[0]
    left = np.empty(n)
    far = np.empty(n, dtype=np.bool_)
    for r in range(n):
        has = place[r] >= 0
        s = 0.0
        for a in range(3):
            d = positions[r, a] - (spots[r, a] if has else positions[r, a])
            s = d * d if a == 0 else s + d * d
        left[r] = np.sqrt(s)
        far[r] = has and left[r] > far_distance
    return left, far


@njit(cache=True, nogil=True)
def _clip(x: float, low: float, high: float) -> float:
    """``np.clip`` of one float (NaN stays NaN; ties keep the bound, as numpy does)."""
    if np.isnan(x):
        return x
    v = x if x > low else low
    return v if v < high else high


@njit(cache=True, nogil=True)
def rest_approach(
    target: np.ndarray,
    left: np.ndarray,
    place: np.ndarray,
    margin: np.ndarray,
    size: np.ndarray,
    speed: float,
    arrive: float,
) -> tuple[np.ndarray, np.ndarray]:
    """GoToRestPlace's last part: ``target`` clamped inside the tank by ``margin`` (in
    place), the speed factor (slower near the spot) and the statuses (FAILED without a
    place, SUCCESS within ``arrive``, else RUNNING)."""
    n = target.shape[0]
    status = np.empty(n, dtype=np.intp)
    factor = np.empty(n)
    for r in range(n):
        for a in range(3):
            target[r, a] = _clip(target[r, a], margin[r], size[a] - margin[r])
        factor[r] = speed * _clip(left[r] / 0.15, 0.35, 1.0)
        if place[r] < 0:
            status[r] = _FAILED
        elif left[r] <= arrive:
            status[r] = _SUCCESS
        else:
            status[r] = _RUNNING
    return status, factor


@njit(cache=True, nogil=True)
def rest_hold(
    fish: np.ndarray,
    aligned: np.ndarray,
    position: np.ndarray,
    forward: np.ndarray,
    species: np.ndarray,
    rest_place: np.ndarray,
    resting: np.ndarray,
    spot: np.ndarray,
    place_radius: np.ndarray,
    body_length: np.ndarray,
    done: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Rest's seek targets and statuses for the world fish ``fish`` (``aligned``: its
    school rests aligned; ``done``: rested and in its active hours).

    The heading is the fish's own level forward, or for an aligned fish at a place the
    sum of the level forwards of its species' mates resting there (when not ~zero),
    normalised; inside the spot the fish creeps 5 cm ahead along it, outside it seeks
    the spot; its height moves at most 3 mm toward the spot's. Numpy's summation orders:
    the same bits as the numpy formulation (the oracle in tests/fish/test_rest_kernel.py)."""
    n = fish.shape[0]
    target = np.empty((n, 3))
    status = np.empty(n, dtype=np.intp)
    # level forward sums of the resting fish per (place, species), in fish order: O(N)
    n_places = place_radius.shape[0]
    n_species = species.max() + 1 if species.shape[0] else 0
    sums = np.zeros((n_places, n_species, 2))
    held = np.zeros((n_places, n_species), dtype=np.bool_)
    for j in range(position.shape[0]):
        p = rest_place[j]
        if resting[j] and p >= 0:
            s = species[j]
            if held[p, s]:
                sums[p, s, 0] += forward[j, 0]
                sums[p, s, 1] += forward[j, 2]
            else:
                sums[p, s, 0], sums[p, s, 1] = forward[j, 0], forward[j, 2]
                held[p, s] = True
    for i in range(n):
        f = fish[i]
        hx, hz = forward[f, 0], forward[f, 2]
        place = rest_place[f]
        if aligned[i] and place >= 0:
            mx, mz = sums[place, species[f], 0], sums[place, species[f], 1]
            if np.sqrt((mx * mx + 0.0) + mz * mz) > 1e-9:
                hx, hz = mx, mz
        norm = np.sqrt((hx * hx + 0.0) + hz * hz)
        if norm > 1e-9:
            scale = max(norm, 1e-12)
            hx, hz = hx / scale, hz / scale
        else:
            hx, hz = 1.0, 0.0
        dx = position[f, 0] - spot[i, 0]
        dz = position[f, 2] - spot[i, 2]
        away = np.sqrt(dx * dx + dz * dz)
        radius = max(place_radius[place] * 0.6, body_length[f]) if place >= 0 else body_length[f]
        if away < radius:
            target[i, 0] = position[f, 0] + hx * 0.05
            target[i, 2] = position[f, 2] + hz * 0.05
        else:
            target[i, 0] = spot[i, 0]
            target[i, 2] = spot[i, 2]
        target[i, 1] = position[f, 1] + _clip(spot[i, 1] - position[f, 1], -0.003, 0.003)
        status[i] = _SUCCESS if done[i] else _RUNNING
    return target, status


@njit(cache=True, nogil=True)
def needs_step(
    hunger: np.ndarray,
    stress: np.ndarray,
    fatigue: np.ndarray,
    resting: np.ndarray,
    active: np.ndarray,
    threat: np.ndarray,
    speed_fraction: np.ndarray,
    hunger_rate: np.ndarray,
    stress_gain: np.ndarray,
    stress_keep: np.ndarray,
    fatigue_rate: np.ndarray,
    sleepiness_rate: np.ndarray,
    recovery_rate: np.ndarray,
    dt: float,
) -> None:
    """``Needs.step`` in one pass, in place: the same operations per fish in numpy's
    order (``stress_keep`` is ``exp(-stress_decay * dt)``, computed by numpy)."""
    for i in range(hunger.shape[0]):
        h = hunger[i] + hunger_rate[i] * dt
        s = (stress[i] + stress_gain[i] * threat[i] * dt) * stress_keep[i]
        if active[i]:
            awake = fatigue_rate[i] * (0.5 + _clip(speed_fraction[i], 0.0, 2.0))
        else:
            awake = sleepiness_rate[i]
        f = fatigue[i] + (-recovery_rate[i] if resting[i] else awake) * dt
        hunger[i] = _clip(h, 0.0, 1.0)
        stress[i] = _clip(s, 0.0, 1.0)
        fatigue[i] = _clip(f, 0.0, 1.0)


@njit(cache=True, nogil=True)
def go_rest_update(
    fish: np.ndarray,
    position: np.ndarray,
    rest_point: np.ndarray,
    rest_place: np.ndarray,
    radius: np.ndarray,
    next_cells: np.ndarray,
    cell_size: np.ndarray,
    steps: int,
    far_distance: float,
    size: np.ndarray,
    speed: float,
    arrive: float,
    seek_target: np.ndarray,
    speed_factor: np.ndarray,
    status: np.ndarray,
) -> None:
    """GoToRestPlace's update for the world fish ``fish`` in one pass: the distance left
    (:func:`rest_distances`), the flow-field waypoint of a far fish (:func:`flow_waypoints`
    on ``next_cells[place]``), the clamp, speed and statuses (:func:`rest_approach`); the
    seek target (fish with a place) and speed factor written in place, the statuses into
    ``status``."""
    n = fish.shape[0]
    one = np.empty((1, 3))
    target = np.empty((1, 3))
    left = np.empty(1)
    place = np.empty(1, dtype=np.int64)
    margin = np.empty(1)
    for r in range(n):
        f = fish[r]
        p = rest_place[f]
        for a in range(3):
            one[0, a] = position[f, a]
            target[0, a] = rest_point[f, a]
        place[0] = p
        d, far = rest_distances(one, target, place, far_distance)
        if far[0]:
            way = flow_waypoints(one, cell_size, next_cells[p], steps)
            for a in range(3):
                target[0, a] = way[0, a]
        left[0] = d[0]
        margin[0] = radius[f] + 0.002
        st, factor = rest_approach(target, left, place, margin, size, speed, arrive)
        if p >= 0:
            for a in range(3):
                seek_target[f, a] = target[0, a]
        speed_factor[f] = factor[0]
        status[r] = st[0]
