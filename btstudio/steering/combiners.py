"""The three combiners of thesis 5.4, evaluated for one profile's fish at once.

Every behaviour's new force first passes its per-steering accumulator (5.5.1.2):
``F_acc = F_acc_prev + (F_new - F_acc_prev) * accumulator``, stored per fish and per
behaviour type in ``fish.steer_acc`` (a fish a behaviour did not run for keeps its
accumulated value). ``limit`` is each fish's max force times the profile's multiplier.

* ``weighted_sum``: ``truncate(sum(weight * F_acc), limit)`` - every behaviour runs.
* ``running_sum`` (default): in priority order add ``weight * F_acc`` while the running
  magnitude is below the limit; the addition that would overflow is shortened to fill the
  remainder and the fish is done - lower priorities are **not computed** for that fish.
* ``dithering``: in priority order each still-undecided fish rolls ``probability``
  (one draw from the world's seeded RNG per fish and behaviour); for the fish that roll
  true the behaviour is computed, and a non-zero result is the fish's whole force.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, lengths, truncated
from btstudio.steering.behaviours import IMPLEMENTATIONS
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry, SteeringProfile


def evaluate(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry) -> FloatArray:
    """The accumulated (low-passed) force of one behaviour for fish ``idx``."""
    raw = IMPLEMENTATIONS[entry.type](ctx, idx, entry)
    acc = ctx.world.fish.accumulator(entry.type)
    if entry.accumulator >= 1.0:
        new = raw
    else:
        prev = acc[idx]
        new = prev + (raw - prev) * entry.accumulator
    acc[idx] = new
    if ctx.debug is not None:
        ctx.debug.record_force(entry.type, idx, new)
    return new


def weighted_sum(ctx: SteerContext, idx: IntArray, profile: SteeringProfile,
                 limit: FloatArray) -> FloatArray:
    total = np.zeros((len(idx), 3))
    for entry in profile.behaviours:
        total += evaluate(ctx, idx, entry) * entry.weight
    return truncated(total, limit)


def running_sum(ctx: SteerContext, idx: IntArray, profile: SteeringProfile,
                limit: FloatArray) -> FloatArray:
    total = np.zeros((len(idx), 3))
    active: IntArray | None = None  # None: every fish of the group is still active
    for entry in profile.behaviours:
        sub = idx if active is None else idx[active]
        if sub.size == 0:
            break
        add = evaluate(ctx, sub, entry)
        if entry.weight != 1.0:
            add = add * entry.weight
        if active is None:
            remaining = limit - lengths(total)
        else:
            remaining = limit[active] - lengths(total[active])
        size = lengths(add)
        fits = size < remaining
        if active is None and fits.all():
            total += add
            continue
        rows = np.arange(len(idx)) if active is None else active
        total[rows[fits]] += add[fits]
        over = ~fits
        scale = np.maximum(remaining[over], 0.0) / np.maximum(size[over], 1e-300)
        total[rows[over]] += add[over] * scale[:, None]
        active = rows[fits]
    return total


def dithering(ctx: SteerContext, idx: IntArray, profile: SteeringProfile,
              limit: FloatArray) -> FloatArray:
    total = np.zeros((len(idx), 3))
    undecided = np.arange(len(idx))
    for entry in profile.behaviours:
        if undecided.size == 0:
            break
        roll = ctx.world.rng.random(undecided.size) < entry.probability
        fire = undecided[roll]
        if fire.size == 0:
            continue
        force = evaluate(ctx, idx[fire], entry) * entry.weight
        nonzero = lengths(force) > 1e-12 * limit[fire]
        chosen = fire[nonzero]
        total[chosen] = truncated(force[nonzero], limit[chosen])
        undecided = np.setdiff1d(undecided, chosen, assume_unique=True)
    return total


COMBINE = {
    "weighted_sum": weighted_sum,
    "running_sum": running_sum,
    "dithering": dithering,
}


def combine(ctx: SteerContext, idx: IntArray, profile: SteeringProfile) -> FloatArray:
    """The combined steering force of fish ``idx`` under ``profile``."""
    limit = ctx.max_force[idx] * profile.max_force
    return COMBINE[profile.combiner](ctx, idx, profile, limit)
