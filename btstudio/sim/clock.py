"""Simulation clock with a day/night cycle.

Time advances by the fixed step ``dt`` only (never wall time), so runs replay exactly.
``day_length`` is how many simulated seconds one 24-hour day takes (a compressed day
keeps rest phases watchable); ``start_hour`` is the time of day at t = 0. The light
level is 1 by day, ``night_light`` at night, with a smooth (cosine) ``twilight`` ramp of
``twilight_hours`` centred on sunrise and sunset.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class Clock:
    """Simulated time and the time of day derived from it."""

    day_length: float = 1440.0  # simulated seconds per 24 h day
    start_hour: float = 9.0
    sunrise: float = 7.0
    sunset: float = 19.0
    twilight_hours: float = 1.0
    night_light: float = 0.05
    time: float = 0.0  # simulated seconds since start
    tick: int = 0

    def advance(self, dt: float) -> None:
        """Move on by one fixed step."""
        self.tick += 1
        self.time = self.tick * dt

    @property
    def hour(self) -> float:
        """Time of day in hours, 0 <= hour < 24."""
        return (self.start_hour + 24.0 * self.time / self.day_length) % 24.0

    @property
    def day_fraction(self) -> float:
        return self.hour / 24.0

    def _ramp(self, hour: float, centre: float) -> float:
        """0 before ``centre - twilight/2``, 1 after ``centre + twilight/2``, cosine between."""
        half = max(self.twilight_hours, 1e-9) / 2.0
        x = (hour - centre + half) / (2.0 * half)
        x = min(max(x, 0.0), 1.0)
        return 0.5 - 0.5 * math.cos(math.pi * x)

    @property
    def light(self) -> float:
        """Light level in [night_light, 1]."""
        h = self.hour
        day = self._ramp(h, self.sunrise) * (1.0 - self._ramp(h, self.sunset))
        return self.night_light + (1.0 - self.night_light) * day

    @property
    def is_day(self) -> bool:
        return self.sunrise <= self.hour < self.sunset
