"""The per-step debug record behind the aquarium's overlays.

Filled only when a step is run with ``debug=True`` (the fast path computes none of
it). Arrays have one row per fish; rows of fish a behaviour did not run for are zero
(forces) or NaN / -1 (geometry), and ``computed[name]`` says which rows ran.

Per fish and per priority slot of its profile (row ``j`` of the fish's own table; the
steering-table editor shows them as live columns):

* ``row_force[i, j]`` - the magnitude of the row's weighted, accumulated force this
  step (``|weight * F_acc|``, newtons, before any truncation); NaN where the row was not
  computed this step (budget already spent, dithering already decided or roll failed,
  or no such row).
* ``row_cut[i, j]`` - True where the running sum's budget cut the row off: the row
  whose addition was shortened to fill the remaining budget, and every lower row of the
  fish's table, which was then not computed. Always False under ``weighted_sum`` (its
  total is truncated as a whole) and ``dithering`` (no budget).

Both have shape ``(n, depth)`` with ``depth`` the longest table in use.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from btstudio.sim.vecmath import BoolArray, FloatArray, IntArray


@dataclass
class StepDebug:
    """What the overlays draw for one step (see the module docstring)."""

    n: int
    forces: dict[str, FloatArray] = field(default_factory=dict)  # accumulated, unweighted
    computed: dict[str, BoolArray] = field(default_factory=dict)
    combined: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    feeler_tip: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    feeler_penetration: FloatArray = field(default_factory=lambda: np.zeros(0))
    avoidance_length: FloatArray = field(default_factory=lambda: np.zeros(0))
    avoidance_threat: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    corner_turn: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    radar_radius: dict[str, FloatArray] = field(default_factory=dict)
    radar_fov_deg: dict[str, FloatArray] = field(default_factory=dict)
    neighbour_count: dict[str, IntArray] = field(default_factory=dict)
    profile: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    row_force: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    row_cut: BoolArray = field(default_factory=lambda: np.zeros((0, 0), dtype=bool))

    @classmethod
    def empty(cls, n: int) -> StepDebug:
        return cls(
            n=n,
            combined=np.zeros((n, 3)),
            feeler_tip=np.full((n, 3), np.nan),
            feeler_penetration=np.zeros(n),
            avoidance_length=np.full(n, np.nan),
            avoidance_threat=np.full(n, -1, dtype=np.int64),
            corner_turn=np.zeros(n, dtype=np.int64),
            profile=np.zeros(n, dtype=np.int64),
        )

    def record_force(self, name: str, idx: IntArray, force: FloatArray) -> None:
        if name not in self.forces:
            self.forces[name] = np.zeros((self.n, 3))
            self.computed[name] = np.zeros(self.n, dtype=bool)
        self.forces[name][idx] = force
        self.computed[name][idx] = True

    def record_cone(
        self,
        name: str,
        idx: IntArray,
        radius: float | FloatArray,
        fov_deg: float | FloatArray,
        count: IntArray,
    ) -> None:
        if name not in self.radar_radius:
            self.radar_radius[name] = np.full(self.n, np.nan)
            self.radar_fov_deg[name] = np.full(self.n, np.nan)
            self.neighbour_count[name] = np.zeros(self.n, dtype=np.int64)
        self.radar_radius[name][idx] = radius
        self.radar_fov_deg[name][idx] = fov_deg
        self.neighbour_count[name][idx] = count
