"""Data layout for the compiled steering pass: world arrays in, forces (and debug) out.

:func:`run_kernels` gathers what :func:`btstudio.steering.kernels.steer_all` reads,
pre-draws its random numbers from the world's generator and afterwards rewinds the
generator so that exactly the numbers the kernel consumed are spent (the same stream,
in the same order, as the vectorised combiners drew), and fills the
:class:`~btstudio.steering.debug.StepDebug` from the kernel's debug arrays.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, einsum
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug
from btstudio.steering.kernels import steer_all
from btstudio.steering.tables import NAMES, ProfileTables

_EMPTY_I = np.zeros(0, dtype=np.int64)
# the debug arguments of a step without a debug record (the kernel writes none of them)
_NO_DEBUG_F = (np.zeros((0, 3)), np.zeros(0), np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0)))
_NO_DEBUG_I = (_EMPTY_I, np.zeros((0, 0), dtype=np.int64))
_NO_DEBUG_ACC = np.zeros((0, 0, 3))
_NO_DEBUG_B = np.zeros((0, 0), dtype=np.bool_)


def _draw(world: World, count: int) -> tuple[FloatArray, dict[str, Any] | None]:
    """``count`` standard uniforms and the generator state to rewind to."""
    if count == 0:
        return np.zeros(0), None
    state = dict(world.rng.bit_generator.state)
    return world.rng.random(count), state


def _rewind(world: World, state: dict[str, Any] | None, drawn: int, used: int) -> None:
    """Leave the generator as if only ``used`` of the ``drawn`` numbers were drawn."""
    if state is None or used == drawn:
        return
    world.rng.bit_generator.state = state
    if used:
        world.rng.random(used)


def _c(a: np.ndarray, dtype: type = np.float64) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=dtype)


def run_kernels(
    world: World,
    tables: ProfileTables,
    profile_of: IntArray,
    lists: tuple[IntArray, IntArray, FloatArray],
    candidates: IntArray,
    record: StepDebug | None,
    draws: IntArray,
    motion: tuple[FloatArray, FloatArray] | None = None,
) -> FloatArray:
    """Every fish's combined steering force (``draws[p]``: most numbers profile p uses;
    ``lists``: the radar's filtered neighbour lists, one per fish and flocking slot;
    ``motion``: the fish's contiguous velocities and their speeds, if already made)."""
    f = world.fish
    n = f.n
    nb_start, nb_index, nb_dist = lists
    if motion is None:
        velocity = _c(f.velocity)
        speed = np.sqrt(einsum("ij,ij->i", velocity, velocity))
    else:
        velocity, speed = motion
    intents = world.intents
    obstacles = world.obstacles
    world_f = (
        _c(f.position),
        velocity,
        _c(f.forward),
        speed,
        _c(world.max_speed_now()),
        _c(f.max_force),
        _c(f.radius),
        _c(f.band_low),
        _c(f.band_high),
        _c(f.provenance),
        f.wander if f.wander.flags.c_contiguous else _c(f.wander),
        _c(intents.seek_target),
        _c(intents.flee_target),
        _c(obstacles.centres).reshape(-1, 3),
        _c(obstacles.radii),
        nb_dist,
    )
    if not f.corner_turn.flags.c_contiguous or f.corner_turn.dtype != np.int64:
        f.corner_turn = _c(f.corner_turn, np.int64)
    world_i = (
        _c(f.species, np.int64),
        f.corner_turn,
        _c(intents.pursue_index, np.int64),
        _c(intents.evade_index, np.int64),
        candidates,
        nb_start,
        nb_index,
    )
    f.wander = world_f[10]
    box = world.tank  # its centre (size * 0.5) and height
    tank = np.array([box.width * 0.5, box.height * 0.5, box.depth * 0.5, box.height], float)
    acc, missing = f.accumulator_block(NAMES)
    fresh = np.zeros(len(NAMES), dtype=np.bool_)
    if missing:
        fresh[missing] = True
    drawn = int(draws[profile_of].sum()) if draws.size else 0
    rand, state = _draw(world, drawn)
    out = np.empty((n, 3))
    debug = record is not None
    t = len(NAMES)
    depth = tables.max_depth
    if record is not None:
        dbg_f = (
            record.feeler_tip,
            record.feeler_penetration,
            record.avoidance_length,
            np.full((t, n), np.nan),
            np.full((t, n), np.nan),
        )
        dbg_i = (record.avoidance_threat, np.zeros((t, n), dtype=np.int64))
        dbg_acc = np.zeros((t, n, 3))
        dbg_computed = np.zeros((t, n), dtype=np.bool_)
        row_force = np.full((n, depth), np.nan)
        row_cut = np.zeros((n, depth), dtype=np.bool_)
    else:
        dbg_f, dbg_i, dbg_acc = _NO_DEBUG_F, _NO_DEBUG_I, _NO_DEBUG_ACC
        dbg_computed, row_force, row_cut = _NO_DEBUG_B, _NO_DEBUG_F[3], _NO_DEBUG_B
    first = np.full(t, -1, dtype=np.int64)
    tables_i = (
        tables.row_start,
        tables.combiner,
        tables.code,
        tables.slot_types,
        tables.slot_raw,
    )
    tables_f = (
        tables.multiplier,
        tables.weight,
        tables.accumulator,
        tables.probability,
        tables.params,
    )
    used = steer_all(
        profile_of,
        tables_i,
        tables_f,
        world_f,
        world_i,
        tank,
        acc,
        rand,
        out,
        debug,
        dbg_f,
        dbg_i,
        dbg_acc,
        dbg_computed,
        row_force,
        row_cut,
        first,
        fresh,
    )
    if missing:
        order = first.tolist()
        new = sorted((order[c], c) for c in missing if order[c] >= 0)
        if new:
            f.adopt_accumulators(acc, NAMES, [NAMES[c] for _, c in new])
    _rewind(world, state, drawn, int(used))
    if record is not None:
        _fill_record(record, dbg_f, dbg_i, dbg_acc, dbg_computed, row_force, row_cut)
    return out


def _fill_record(
    record: StepDebug,
    dbg_f: tuple[FloatArray, ...],
    dbg_i: tuple[IntArray, ...],
    dbg_acc: FloatArray,
    dbg_computed: np.ndarray,
    row_force: FloatArray,
    row_cut: np.ndarray,
) -> None:
    """Copy the kernel's per-behaviour debug arrays into the record's dicts."""
    cone_r, cone_fov = dbg_f[3], dbg_f[4]
    cone_n = dbg_i[1]
    for code, name in enumerate(NAMES):
        rows = dbg_computed[code]
        if not rows.any():
            continue
        record.forces[name] = dbg_acc[code]
        record.computed[name] = rows
        if not np.isnan(cone_r[code]).all():
            record.radar_radius[name] = cone_r[code]
            record.radar_fov_deg[name] = cone_fov[code]
            record.neighbour_count[name] = cone_n[code]
    record.row_force = row_force
    record.row_cut = row_cut
