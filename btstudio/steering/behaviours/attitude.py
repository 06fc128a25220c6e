"""Level (SteerForLevel, thesis 5.5.3) and balance (SteerToLevel, 5.5.4).

* level: with the band ``[low, high]`` (fractions of the tank height; the fish's species
  band unless the entry overrides it), below the band the force is
  ``+y * max_force * gain * (low*H - y) / falloff``, above it
  ``-y * max_force * gain * (y - high*H) / falloff``, inside it zero.
* balance: ``-y * max_force * gain * forward.y`` - drives the heading to the horizontal
  rest attitude.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.row_params import RowParams


def level(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    fish = ctx.world.fish
    height = ctx.world.tank.height
    low = np.where(np.isnan(p["band_low"]), fish.band_low[idx], p["band_low"])
    high = np.where(np.isnan(p["band_high"]), fish.band_high[idx], p["band_high"])
    y = ctx.position[idx, 1]
    below = np.maximum(low * height - y, 0.0)
    above = np.maximum(y - high * height, 0.0)
    scale = ctx.max_force[idx] * p["gain"] / p["falloff"]
    out = np.zeros((len(idx), 3))
    out[:, 1] = (below - above) * scale
    return out


def balance(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    out = np.zeros((len(idx), 3))
    out[:, 1] = -ctx.forward[idx, 1] * ctx.max_force[idx] * p["gain"]
    return out
