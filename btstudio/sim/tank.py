"""The tank: an axis-aligned box of water, in metres.

Axes (every package reads positions in this frame):

* x = width, left glass at x = 0, right glass at x = ``width`` (as seen by the viewer);
* y = height, up; the bottom is y = 0 and the water surface y = ``height``;
* z = depth, the back wall at z = 0 and the **front glass at z = depth**, the side the
  viewer looks through. (x, y, z) is right-handed, so a camera in front of the tank looks
  along -z with x to its right and y up.

Heights in species files are given in percent of the tank height (0 % bottom, 100 %
surface); :meth:`Tank.level_y` converts them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from btstudio.sim.vecmath import BoolArray, FloatArray


@dataclass(frozen=True)
class Tank:
    """Inner dimensions of the tank in metres."""

    width: float = 1.2
    height: float = 0.5
    depth: float = 0.45

    @property
    def size(self) -> FloatArray:
        """``[width, height, depth]`` as an array (upper corner of the box)."""
        return np.array([self.width, self.height, self.depth], dtype=float)

    @property
    def centre(self) -> FloatArray:
        return self.size * 0.5

    @property
    def volume(self) -> float:
        return self.width * self.height * self.depth

    def level_y(self, fraction: float | FloatArray) -> float | FloatArray:
        """Height in metres of a level given as a fraction of the tank height (0..1)."""
        return fraction * self.height

    def body_outside(self, positions: FloatArray, radii: FloatArray) -> BoolArray:
        """True for each fish whose body sphere pokes through a wall, bottom or surface."""
        size = self.size
        r = radii[:, None]
        return np.any((positions - r < 0.0) | (positions + r > size), axis=1)

    def clamp_inside(self, positions: FloatArray, margin: FloatArray | float) -> FloatArray:
        """Positions moved inside the box shrunk by ``margin`` (scalar or per row)."""
        m = np.asarray(margin, dtype=float)
        if m.ndim == 1:
            m = m[:, None]
        return np.clip(positions, m, self.size - m)

    def in_corner(self, positions: FloatArray, radii: FloatArray, margin: FloatArray) -> BoolArray:
        """True for each fish whose body is within ``margin`` (per fish) of an x wall and a
        z wall at once: the run report's corner zone with half a body length (its metrics
        kernel computes the same), the slow actions' with one (they never hold a fish
        there)."""
        half = self.centre[None, :] - radii[:, None]
        depth = np.abs(positions - self.centre) - (half - margin[:, None])
        return np.asarray((depth[:, 0] > 0.0) & (depth[:, 2] > 0.0), dtype=bool)
