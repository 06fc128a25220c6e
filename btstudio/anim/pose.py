"""What one animation frame hands the renderer and the overlays.

:class:`Pose` is the population's frame (rows padded to the largest segment count,
:meth:`Pose.rows` cuts one species out as views); :class:`LocomotionDebug` is one fish's
overlay data (support points, smoothed path, intersection spheres, lateral offsets).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from btstudio.anim.fins import FinAngles


@dataclass
class Pose:
    """One frame of animation output for the fish of a :class:`Locomotion`.

    Rows are padded to the largest segment count of the population: a fish with fewer
    segments repeats its tail joint and last frame (see :meth:`rows`).
    """

    joints: np.ndarray  # (fish, S+1, 3), snout first
    forward: np.ndarray  # (fish, S, 3) per segment, toward the head
    side: np.ndarray  # (fish, S, 3) fish's right
    up: np.ndarray  # (fish, S, 3)
    fins: FinAngles
    frequency: np.ndarray  # (fish,) tail-beat frequency, Hz
    amplitude: np.ndarray  # (fish,) target peak-to-peak tail excursion, metres
    blend: np.ndarray  # (fish,) share of the lateral wave applied, 0..1
    # the tail beat as drawn, over the last complete drive cycle (NaN before the first):
    tail_amplitude: np.ndarray  # (fish,) peak-to-peak lateral tail excursion, metres
    tail_frequency: np.ndarray  # (fish,) beats per second, Hz

    def rows(self, start: int, stop: int, segments: int) -> Pose:
        """Fish ``start:stop`` cut to ``segments`` bones: views, no copies."""
        c, f = slice(start, stop), self.fins
        return Pose(
            self.joints[c, : segments + 1],
            self.forward[c, :segments],
            self.side[c, :segments],
            self.up[c, :segments],
            FinAngles(
                f.pectoral_left[c], f.pectoral_right[c], f.dorsal_raise[c], f.dorsal[c], f.caudal[c]
            ),
            self.frequency[c],
            self.amplitude[c],
            self.blend[c],
            self.tail_amplitude[c],
            self.tail_frequency[c],
        )


@dataclass
class LocomotionDebug:
    """What the overlays draw for one fish (all in world coordinates)."""

    support_points: np.ndarray  # (n, 3): head, then stored points newest first
    support_count: int
    path: np.ndarray  # (m, 3) the polyline the spheres were intersected with
    sphere_centres: np.ndarray  # (S, 3) joints before stiffening, head first
    sphere_radii: np.ndarray  # (S,) bone lengths
    lateral_offsets: np.ndarray  # (S,) applied offsets of joints 1..S, metres
    joints: np.ndarray  # (S+1, 3) final joints
    blend: float
    frequency: float
    mode: str
