"""Steering profiles compiled into flat arrays for the compiled kernels.

The kernels (:mod:`btstudio.steering.kernels`) run every fish of every profile in one
pass; they see the profiles only as these tables. Profile ``p`` owns the rows
``row_start[p] .. row_start[p + 1] - 1`` (its priority table, highest first); each row has
a behaviour code (:data:`CODES`, the catalogue's order), weight, accumulator, dithering
probability and the behaviour's parameters in catalogue order (``params[row, :]``, NaN for
``None``, booleans 0/1). Flocking rows also carry in column :data:`FLOCK_SLOT` their
place ``b`` among the profile's flocking rows: the radar answers one filtered, capped
neighbour list per fish and slot (:class:`~btstudio.sim.radar.NeighbourFilters`, whose
per-profile rows ``filter_*`` are built here; the cosine of half the field of view is
computed with numpy once, ``-2`` for all around).

``slot_types[j]`` lists the behaviour codes present at priority slot ``j`` in any
profile, sorted by behaviour *name*: the order the vectorised combiners evaluated the
groups of one slot in, which the kernel keeps so the seeded random numbers (wander
jitter, dithering rolls) are drawn in the same order as before. ``slot_raw[j, code]``
says whether every row of that code at that slot has accumulator >= 1 (1), none has
(0) or it is mixed (-1: the kernel then decides per evaluated group, as before).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray
from btstudio.steering.catalogue import BEHAVIOURS
from btstudio.steering.profile import SteeringProfile

NAMES: tuple[str, ...] = tuple(BEHAVIOURS)
"""Behaviour names by kernel code (the catalogue's order)."""
CODES: dict[str, int] = {name: i for i, name in enumerate(NAMES)}
COMBINER_CODES: dict[str, int] = {"weighted_sum": 0, "running_sum": 1, "dithering": 2}
"""Combiner codes, in the order fish of different combiners are evaluated."""
PARAM_COLUMNS = 10
FLOCK_SLOT = 9
_WIDTH = max(len(spec.params) for spec in BEHAVIOURS.values())
assert _WIDTH <= FLOCK_SLOT, "a behaviour has more parameters than the kernel table holds"


def _number(value: object) -> float:
    return float("nan") if value is None else float(value)  # type: ignore[arg-type]


@dataclass(frozen=True)
class ProfileTables:
    """The flat form of a profile list (see the module docstring)."""

    row_start: IntArray  # (P + 1,)
    combiner: IntArray  # (P,) COMBINER_CODES
    multiplier: FloatArray  # (P,) max-force multiplier
    code: IntArray  # (R,)
    weight: FloatArray  # (R,)
    accumulator: FloatArray  # (R,)
    probability: FloatArray  # (R,)
    params: FloatArray  # (R, PARAM_COLUMNS)
    slot_types: IntArray  # (depth, len(NAMES)), -1 padded
    slot_raw: IntArray  # (depth, len(NAMES))
    uses_wander: np.ndarray  # (P,) bool
    depth: IntArray  # (P,) rows per profile
    filter_radius: FloatArray  # (P, B) per flocking slot: radius (m)
    filter_cos_half: FloatArray  # (P, B) cosine of half the field of view (-2: all around)
    filter_kin: IntArray  # (P, B) 1: same species only
    filter_cap: IntArray  # (P, B) max_neighbours (0: no such slot)

    @property
    def max_depth(self) -> int:
        return int(self.slot_types.shape[0])


_CACHE: dict[tuple[int, ...], tuple[Sequence[SteeringProfile], ProfileTables, IntArray]] = {}


def compiled(
    profiles: Sequence[SteeringProfile], key: tuple[int, ...] | None = None
) -> tuple[ProfileTables, IntArray]:
    """The tables of ``profiles`` and, per profile, the most random numbers one of its fish
    uses per step (3 for wander, one roll per row under dithering); cached while the same
    profile objects are in use (kept out of the objects a snapshot walks). ``key``: the
    ids of ``profiles``, when the caller has them."""
    key = tuple(map(id, profiles)) if key is None else key
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) > 32:
            _CACHE.clear()
        t = compile_profiles(profiles)
        draws = 3 * t.uses_wander + t.depth * (t.combiner == COMBINER_CODES["dithering"])
        hit = (list(profiles), t, draws.astype(np.int64))  # keeps the ids unique
        _CACHE[key] = hit
    return hit[1], hit[2]


def compile_profiles(profiles: Sequence[SteeringProfile]) -> ProfileTables:
    """The tables of ``profiles`` (index = profile index)."""
    rows = [e for p in profiles for e in p.behaviours]
    depth = np.array([len(p.behaviours) for p in profiles], dtype=np.int64)
    row_start = np.concatenate([[0], np.cumsum(depth)]).astype(np.int64)
    params = np.full((len(rows), PARAM_COLUMNS), np.nan)
    flocking = [[e for e in p.behaviours if BEHAVIOURS[e.type].uses_neighbours] for p in profiles]
    width = max(1, max((len(f) for f in flocking), default=0))
    f_radius = np.zeros((len(profiles), width))
    f_fov = np.full((len(profiles), width), 360.0)
    f_kin = np.zeros((len(profiles), width), dtype=np.int64)
    f_cap = np.zeros((len(profiles), width), dtype=np.int64)
    for pi, flock in enumerate(flocking):
        for b, e in enumerate(flock):
            f_radius[pi, b] = float(e.param("radius"))
            f_fov[pi, b] = float(e.param("fov_deg"))
            f_kin[pi, b] = 1 if e.param("same_species") else 0
            f_cap[pi, b] = int(e.param("max_neighbours"))
    slots = [b for flock in flocking for b in range(len(flock))]
    at = 0
    for r, e in enumerate(rows):
        spec = BEHAVIOURS[e.type]
        for c, p in enumerate(spec.params):
            params[r, c] = _number(e.param(p.name))
        if spec.uses_neighbours:
            params[r, FLOCK_SLOT] = slots[at]
            at += 1
    # the same numpy expression the vectorised flocking uses (cos of an array)
    f_cos = np.where(f_fov < 360.0, np.cos(np.radians(f_fov) / 2.0), -2.0)
    max_depth = int(depth.max(initial=0))
    slot_types = np.full((max_depth, len(NAMES)), -1, dtype=np.int64)
    slot_raw = np.ones((max_depth, len(NAMES)), dtype=np.int64)
    for j in range(max_depth):
        entries = [p.behaviours[j] for p in profiles if j < len(p.behaviours)]
        types = sorted({e.type for e in entries})
        slot_types[j, : len(types)] = [CODES[t] for t in types]
        for t in types:
            raw = [e.accumulator >= 1.0 for e in entries if e.type == t]
            slot_raw[j, CODES[t]] = 1 if all(raw) else (0 if not any(raw) else -1)
    return ProfileTables(
        row_start=row_start,
        combiner=np.array([COMBINER_CODES[p.combiner] for p in profiles], dtype=np.int64),
        multiplier=np.array([p.max_force for p in profiles], dtype=float),
        code=np.array([CODES[e.type] for e in rows], dtype=np.int64),
        weight=np.array([e.weight for e in rows], dtype=float),
        accumulator=np.array([e.accumulator for e in rows], dtype=float),
        probability=np.array([e.probability for e in rows], dtype=float),
        params=params,
        slot_types=slot_types,
        slot_raw=slot_raw,
        uses_wander=np.array([p.entry("wander") is not None for p in profiles], dtype=bool),
        depth=depth,
        filter_radius=f_radius,
        filter_cos_half=f_cos,
        filter_kin=f_kin,
        filter_cap=f_cap,
    )
