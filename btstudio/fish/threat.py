"""Perceived threat per fish: knocks on the glass and chasing rivals.

A tap at a point with a strength is felt (through the lateral line, in every direction,
never delayed by a radar interval) by each fish within ``panic.reach × strength`` of the
point. Its felt level is ``strength × (0.6 + 0.4 × (1 − d / reach))`` — at least 60 % of
the strength anywhere inside the reach, more close by — and fades with the tap's age,
``× exp(−age / memory)``. A chasing rival adds a threat at the chaser's position.
Each step :meth:`Threats.perceive` recomputes ``level`` (the strongest threat per fish)
and ``source`` (where it comes from); leaves read both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tap:
    """A knock on the glass at ``point`` (metres) with ``strength`` (1 = a firm knock)."""

    time: float
    point: tuple[float, float, float]
    strength: float


class Threats:
    """Taps in memory and, after :meth:`perceive`, the threat each fish feels."""

    def __init__(self, count: int, memory: float = 1.5) -> None:
        self.memory = memory
        self.taps: list[Tap] = []
        self.level = np.zeros(count)
        self.source = np.zeros((count, 3))

    def resize(self, count: int) -> None:
        old = self.level.shape[0]
        self.level = np.concatenate([self.level[:count], np.zeros(max(0, count - old))])
        self.source = np.concatenate([self.source[:count], np.zeros((max(0, count - old), 3))])

    def tap(self, time: float, point: tuple[float, float, float], strength: float) -> None:
        """Record a tap; fish feel it from the next :meth:`perceive` on."""
        self.taps.append(Tap(float(time), tuple(float(c) for c in point), float(strength)))  # type: ignore[arg-type]

    def perceive(self, time: float, positions: np.ndarray, reach: np.ndarray) -> None:
        """Recompute ``level``/``source`` from the taps in memory (drops faded ones)."""
        self.taps = [t for t in self.taps if time - t.time < 6.0 * self.memory]
        self.level[:] = 0.0
        for tap in self.taps:
            point = np.asarray(tap.point)
            dist = np.linalg.norm(positions - point, axis=1)
            r = np.maximum(reach * tap.strength, 1e-9)
            fade = np.exp(-max(0.0, time - tap.time) / self.memory)
            felt = np.where(dist < r, tap.strength * (0.6 + 0.4 * (1.0 - dist / r)) * fade, 0.0)
            stronger = felt > self.level
            self.level[stronger] = felt[stronger]
            self.source[stronger] = point

    def add(self, fish: np.ndarray, level: np.ndarray, source: np.ndarray) -> None:
        """Add threats (e.g. a chaser at ``source``) where they exceed what a fish feels."""
        fish = np.asarray(fish, dtype=np.int64)
        stronger = level > self.level[fish]
        self.level[fish[stronger]] = level[stronger]
        self.source[fish[stronger]] = source[stronger]
