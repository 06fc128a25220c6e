"""The three combiners of thesis 5.4, evaluated for many fish and profiles at once.

Every behaviour's new force first passes its per-steering accumulator (5.5.1.2):
``F_acc = F_acc_prev + (F_new - F_acc_prev) * accumulator``, stored per fish and per
behaviour type in ``fish.steer_acc`` (a fish a behaviour did not run for keeps its
accumulated value). ``limit`` is each fish's max force times its profile's multiplier.

* ``weighted_sum``: ``truncate(sum(weight * F_acc), limit)`` - every behaviour runs.
* ``running_sum`` (default): in priority order add ``weight * F_acc`` while the running
  magnitude is below the limit; the addition that would overflow is shortened to fill the
  remainder and the fish is done - lower priorities are **not computed** for that fish.
* ``dithering``: in priority order each still-undecided fish rolls its entry's
  ``probability`` (one draw from the world's seeded RNG per fish and behaviour); for the
  fish that roll true the behaviour is computed, and a non-zero result is the fish's
  whole force.

Fish under different profiles are evaluated together: priority slot by slot, the fish
still in play are grouped by the behaviour type at that slot of their own profile, and
each group is computed in one call with per-fish parameters (:mod:`row_params`). So the
number of behaviour calls per step depends on how many distinct behaviours sit at each
slot, not on how many profiles are in use.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, lengths, truncated
from btstudio.steering.behaviours import IMPLEMENTATIONS
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry, SteeringProfile
from btstudio.steering.row_params import RowParams


def evaluate(
    ctx: SteerContext,
    fish: IntArray,
    params: RowParams,
    accumulator: FloatArray | float,
    raw_only: bool | None = None,
) -> FloatArray:
    """The accumulated (low-passed) force of one behaviour type for ``fish``.

    ``raw_only`` (True: every accumulator is 1 or more, False: none is) lets a caller
    that knows skip the per-row test; ``None`` tests the rows.
    """
    raw = IMPLEMENTATIONS[params.type](ctx, fish, params)
    acc = ctx.world.fish.accumulator(params.type)
    if raw_only is None:
        a = accumulator if isinstance(accumulator, np.ndarray) else np.full(len(fish), accumulator)
        raw_only = bool((a >= 1.0).all())
    if raw_only:
        new = raw
    else:
        a = accumulator if isinstance(accumulator, np.ndarray) else np.full(len(fish), accumulator)
        prev = acc[fish]
        new = prev + (raw - prev) * a[:, None]
    acc[fish] = new
    if ctx.debug is not None:
        ctx.debug.record_force(params.type, fish, new)
    return new


class _Slot:
    """The entries of every profile at one priority slot, as lookup tables."""

    def __init__(self, profiles: Sequence[SteeringProfile], j: int) -> None:
        self.entries: list[BehaviourEntry | None] = [
            p.behaviours[j] if j < len(p.behaviours) else None for p in profiles
        ]
        self.types = sorted({e.type for e in self.entries if e is not None})
        code = {t: i for i, t in enumerate(self.types)}
        self.code = np.array(
            [code[e.type] if e is not None else -1 for e in self.entries], dtype=np.int64
        )
        self.weight = np.array([e.weight if e else 0.0 for e in self.entries])
        self.accumulator = np.array([e.accumulator if e else 1.0 for e in self.entries])
        self.probability = np.array([e.probability if e else 0.0 for e in self.entries])
        self._tables: dict[str, dict[str, FloatArray]] = {}
        # per type, facts true of every entry of that type (skip per-row tests)
        self.unit_weight: dict[str, bool] = {}
        self.raw_only: dict[str, bool | None] = {}
        for t in self.types:
            mine = [e for e in self.entries if e is not None and e.type == t]
            self.unit_weight[t] = all(e.weight == 1.0 for e in mine)
            raw = [e.accumulator >= 1.0 for e in mine]
            self.raw_only[t] = True if all(raw) else (False if not any(raw) else None)

    def groups(self, rows: IntArray, prof: IntArray) -> list[tuple[str, IntArray]]:
        """``(type, rows)`` per behaviour type at this slot (rows without one dropped)."""
        codes = self.code[prof[rows]]
        if len(self.types) == 1:
            hit = codes == 0
            if hit.all():
                return [(self.types[0], rows)]
            return [(self.types[0], rows[hit])] if hit.any() else []
        out = []
        for c, t in enumerate(self.types):
            hit = (codes == c).nonzero()[0]
            if hit.size:
                out.append((t, rows[hit]))
        return out

    def params(self, type_name: str, prof: IntArray) -> RowParams:
        tables = self._tables.get(type_name)
        if tables is None:
            entries = [e if e is not None and e.type == type_name else None for e in self.entries]
            tables = RowParams.tables(type_name, entries)
            self._tables[type_name] = tables
        return RowParams(type_name, tables=tables, rows=prof)


_SLOT_CACHE: dict[
    tuple[int, ...], tuple[Sequence[SteeringProfile], list[_Slot], tuple[FloatArray, IntArray]]
] = {}
_COMBINER_NAMES = ("weighted_sum", "running_sum", "dithering")  # the order COMBINE runs in


def _slots(profiles: Sequence[SteeringProfile]) -> list[_Slot]:
    """The slot tables of a profile list, cached while the same profile objects are used."""
    key = tuple(id(p) for p in profiles)
    hit = _SLOT_CACHE.get(key)
    if hit is None:
        if len(_SLOT_CACHE) > 32:
            _SLOT_CACHE.clear()
        depth = max((len(p.behaviours) for p in profiles), default=0)
        code = {name: i for i, name in enumerate(_COMBINER_NAMES)}
        per_profile = (
            np.array([p.max_force for p in profiles], dtype=float),
            np.array([code[p.combiner] for p in profiles], dtype=np.int64),
        )
        hit = (list(profiles), [_Slot(profiles, j) for j in range(depth)], per_profile)
        _SLOT_CACHE[key] = hit  # keeps the profiles alive, so their ids stay unique
    return hit[1]


def _run(
    ctx: SteerContext, idx: IntArray, prof: IntArray, slot: _Slot, t: str, rows: IntArray
) -> FloatArray:
    """Weighted accumulated force of behaviour ``t`` for group rows ``rows``."""
    whole = len(rows) == len(idx)
    p = prof if whole else prof[rows]
    raw_only = slot.raw_only[t]
    acc = slot.accumulator[p] if raw_only is not True else 1.0
    force = evaluate(ctx, idx if whole else idx[rows], slot.params(t, p), acc, raw_only)
    if slot.unit_weight[t]:
        return force
    return force * slot.weight[p][:, None]  # x * 1.0 == x: rows of weight 1 are exact


def weighted_sum(
    ctx: SteerContext,
    idx: IntArray,
    prof: IntArray,
    profiles: Sequence[SteeringProfile],
    limit: FloatArray,
) -> FloatArray:
    total = np.zeros((len(idx), 3))
    everyone = np.arange(len(idx))
    for slot in _slots(profiles):
        for t, rows in slot.groups(everyone, prof):
            total[rows] += _run(ctx, idx, prof, slot, t, rows)
    return truncated(total, limit)


def running_sum(
    ctx: SteerContext,
    idx: IntArray,
    prof: IntArray,
    profiles: Sequence[SteeringProfile],
    limit: FloatArray,
) -> FloatArray:
    n = len(idx)
    total = np.zeros((n, 3))
    active = np.arange(n)
    empty = True  # nothing added yet: the running magnitude is zero everywhere
    for slot in _slots(profiles):
        if active.size == 0:
            break
        groups = slot.groups(active, prof)
        if not groups:
            break
        # the groups of one slot are disjoint fish: one budget test for all of them
        if len(groups) == 1:
            t, rows = groups[0]
            add = _run(ctx, idx, prof, slot, t, rows)
        else:
            rows = np.concatenate([g for _, g in groups])
            add = np.concatenate([_run(ctx, idx, prof, slot, t, g) for t, g in groups])
        whole = len(groups) == 1 and len(rows) == n  # rows of several groups are unsorted
        if empty:
            remaining = limit if whole else limit[rows]
        else:
            remaining = (limit if whole else limit[rows]) - lengths(total if whole else total[rows])
        empty = False
        size = lengths(add)
        fits = size < remaining
        if fits.all():
            if whole:
                total += add
            else:
                total[rows] += add
            still = rows
        else:
            scale = np.where(fits, 1.0, np.maximum(remaining, 0.0) / np.maximum(size, 1e-300))
            if whole:
                total += add * scale[:, None]
            else:
                total[rows] += add * scale[:, None]
            still = rows[fits]
        active = np.sort(still) if len(groups) > 1 else still
    return total


def dithering(
    ctx: SteerContext,
    idx: IntArray,
    prof: IntArray,
    profiles: Sequence[SteeringProfile],
    limit: FloatArray,
) -> FloatArray:
    total = np.zeros((len(idx), 3))
    undecided = np.arange(len(idx))
    for slot in _slots(profiles):
        if undecided.size == 0:
            break
        chosen_all: list[IntArray] = []
        for t, rows in slot.groups(undecided, prof):
            roll = ctx.world.rng.random(rows.size) < slot.probability[prof[rows]]
            fire = rows[roll]
            if fire.size == 0:
                continue
            force = _run(ctx, idx, prof, slot, t, fire)
            nonzero = lengths(force) > 1e-12 * limit[fire]
            chosen = fire[nonzero]
            total[chosen] = truncated(force[nonzero], limit[chosen])
            chosen_all.append(chosen)
        if chosen_all:
            undecided = np.setdiff1d(undecided, np.concatenate(chosen_all), assume_unique=True)
    return total


Merged = Callable[
    [SteerContext, IntArray, IntArray, Sequence[SteeringProfile], FloatArray], FloatArray
]
COMBINE: dict[str, Merged] = {
    "weighted_sum": weighted_sum,
    "running_sum": running_sum,
    "dithering": dithering,
}


def combine_profiles(
    ctx: SteerContext, idx: IntArray, prof: IntArray, profiles: Sequence[SteeringProfile]
) -> FloatArray:
    """Combined forces of fish ``idx`` (sorted), each under ``profiles[prof[i]]``.

    Fish are split by their profile's combiner; each combiner runs once for all its fish.
    """
    _slots(profiles)
    multiplier, combiner_of = _SLOT_CACHE[tuple(id(p) for p in profiles)][2]
    codes = combiner_of[prof]
    first = int(codes[0]) if len(codes) else 0
    if len(codes) and (codes == first).all():  # one combiner for everyone: no split
        limit = ctx.max_force[idx] * multiplier[prof]
        return COMBINE[_COMBINER_NAMES[first]](ctx, idx, prof, profiles, limit)
    out = np.zeros((len(idx), 3))
    for code, name in enumerate(_COMBINER_NAMES):
        rows = (codes == code).nonzero()[0]
        if rows.size == 0:
            continue
        sub, p = idx[rows], prof[rows]
        limit = ctx.max_force[sub] * multiplier[p]
        out[rows] = COMBINE[name](ctx, sub, p, profiles, limit)
    return out


def combine(ctx: SteerContext, idx: IntArray, profile: SteeringProfile) -> FloatArray:
    """The combined steering force of fish ``idx`` (sorted) all under ``profile``."""
    return combine_profiles(ctx, idx, np.zeros(len(idx), dtype=np.int64), [profile])
