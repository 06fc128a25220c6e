"""Per-fish debug data the overlays draw, as plain arrays filled from the sim/anim records.

Every field is optional (None = not available this frame). Arrays are indexed by fish
(first axis F, the same order as :class:`btstudio.render.frame.FishFrame`). NaN rows mean
"nothing for this fish" (e.g. no target).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

Array = np.ndarray

OVERLAYS = (
    "radar",
    "feelers",
    "avoidance",
    "bender",
    "forces",
    "velocity",
    "depth",
    "provenance",
    "target",
    "labels",
    "rest",
)
"""Overlay names, as used by the view's toggles and ``btstudio shot --overlays``."""


@dataclass
class OverlayData:
    """The debug record of one step, in the renderer's terms."""

    position: Array  # (F, 3) head positions
    forward: Array  # (F, 3) unit headings
    velocity: Array | None = None  # (F, 3)
    radius: Array | None = None  # (F,) body radius used by avoidance
    # radar: behaviour name -> (radius (F,), field-of-view half-angle in degrees (F,))
    radar: dict[str, tuple[Array, Array]] = field(default_factory=dict)
    feeler_tips: Array | None = None  # (F, K, 3)
    feeler_penetration: Array | None = None  # (F, K) >= 0 (0 = no contact)
    avoid_length: Array | None = None  # (F,) cylinder length ahead
    threat_index: Array | None = None  # (F,) obstacle index or -1
    obstacle_centres: Array | None = None  # (O, 3) for the threat highlight
    obstacle_radii: Array | None = None  # (O,)
    support_points: Array | None = None  # (F, P, 3) curve-bender path support points
    support_counts: Array | None = None  # (F,) valid points per fish
    bender_spheres: Array | None = None  # (F, S, 3) intersection sphere centres
    bender_radii: Array | None = None  # (F, S)
    forces: dict[str, Array] = field(default_factory=dict)  # behaviour -> (F, 3)
    combined_force: Array | None = None  # (F, 3)
    depth_band: Array | None = None  # (F, 2) low/high comfort heights (m)
    provenance: Array | None = None  # (F, 3)
    target: Array | None = None  # (F, 3), NaN rows = no target
    labels: list[str] | None = None  # per fish: running action and needs

    @property
    def count(self) -> int:
        return int(len(self.position))
