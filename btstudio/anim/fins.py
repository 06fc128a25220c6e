"""MPF fin motion: pectoral, dorsal and caudal fin angles as speed-driven oscillators.

Thesis §4.2: parameterised keyframe-like oscillations whose amplitude and rate follow
the fish's speed. Each value below is a pair ``[at rest, at cruise]``, blended linearly
by ``speed / cruise_speed`` (clamped to 0..1), so a near-still fish keeps the rest values:
the slow pectoral *hover* that holds it in place. Keys of the ``fins:`` section::

    fins:
      cruise_speed: 2.0           # body lengths/s where the cruise values apply [2.0]
      pectoral_angle: [50, 15]    # mean opening from the body, degrees (spread / tucked)
      pectoral_amplitude: [20, 8] # oscillation amplitude, degrees
      pectoral_rate: [1.2, 3.0]   # oscillation rate, Hz (rest value = hover rate)
      pectoral_phase: 180         # phase of the right fin after the left, degrees
      dorsal_angle: [60, 40]      # erection of the dorsal fin, degrees
      dorsal_amplitude: [4, 10]   # sideways flutter, degrees
      dorsal_rate: [0.8, 2.5]     # Hz
      caudal_amplitude: [5, 25]   # flex of the caudal fin against the last bone, degrees
      caudal_lag: 90              # phase lag of the flex behind the tail's sway, degrees

Angles are returned in radians: pectoral = opening (0 = folded against the body),
dorsal_raise = erection (0 = folded down), dorsal = sideways flutter and caudal = flex,
both positive toward the fish's right. The caudal flex rides on the tail beat's phase
(it has no rate of its own) so fin and tail never drift apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from btstudio.yamlio import KeyPath, Located, Problem, Section

Pair = tuple[float, float]


@dataclass(frozen=True)
class FinParams:
    """A species' fin oscillation settings (see the module docstring for the keys)."""

    cruise_speed: float = 2.0
    pectoral_angle: Pair = (50.0, 15.0)
    pectoral_amplitude: Pair = (20.0, 8.0)
    pectoral_rate: Pair = (1.2, 3.0)
    pectoral_phase: float = 180.0
    dorsal_angle: Pair = (60.0, 40.0)
    dorsal_amplitude: Pair = (4.0, 10.0)
    dorsal_rate: Pair = (0.8, 2.5)
    caudal_amplitude: Pair = (5.0, 25.0)
    caudal_lag: float = 90.0

    @classmethod
    def from_mapping(cls, located: Located, path: KeyPath) -> tuple[FinParams, list[Problem]]:
        """Parse the ``fins:`` mapping at ``path``; bad values are reported and defaulted."""
        r = Section(located, path, [f.name for f in fields(cls)])
        d = cls()

        def pair(key: str, lo: float, hi: float) -> Pair:
            v = r.numbers(key, getattr(d, key), lo=lo, hi=hi, length=2)
            return (v[0], v[1])

        params = cls(
            cruise_speed=r.number("cruise_speed", d.cruise_speed, 0.0, 100.0, lo_open=True),
            pectoral_angle=pair("pectoral_angle", 0.0, 120.0),
            pectoral_amplitude=pair("pectoral_amplitude", 0.0, 90.0),
            pectoral_rate=pair("pectoral_rate", 0.0, 30.0),
            pectoral_phase=r.number("pectoral_phase", d.pectoral_phase, -360.0, 360.0),
            dorsal_angle=pair("dorsal_angle", 0.0, 120.0),
            dorsal_amplitude=pair("dorsal_amplitude", 0.0, 90.0),
            dorsal_rate=pair("dorsal_rate", 0.0, 30.0),
            caudal_amplitude=pair("caudal_amplitude", 0.0, 90.0),
            caudal_lag=r.number("caudal_lag", d.caudal_lag, -360.0, 360.0),
        )
        return params, r.problems

    def to_mapping(self) -> dict[str, Any]:
        """Plain data for the ``fins:`` section; ``from_mapping`` reads it back equal."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = list(value) if isinstance(value, tuple) else value
        return out


@dataclass
class FinAngles:
    """Fin angles per fish, radians, each of shape (fish,)."""

    pectoral_left: np.ndarray
    pectoral_right: np.ndarray
    dorsal_raise: np.ndarray
    dorsal: np.ndarray
    caudal: np.ndarray


def _lerp(pair: Pair, s: np.ndarray) -> np.ndarray:
    return pair[0] + (pair[1] - pair[0]) * s


class FinOscillators:
    """Per-fish pectoral and dorsal phases; angles from speed and the tail-beat phase."""

    def __init__(self, params: FinParams) -> None:
        self.params = params
        self.pectoral_phase = np.zeros(0)
        self.dorsal_phase = np.zeros(0)

    def add(self, phases: np.ndarray) -> None:
        """Append fish whose oscillators start at ``phases`` (radians)."""
        self.pectoral_phase = np.concatenate([self.pectoral_phase, phases])
        self.dorsal_phase = np.concatenate([self.dorsal_phase, phases * 0.5])

    def remove(self, keep: np.ndarray) -> None:
        self.pectoral_phase = self.pectoral_phase[keep]
        self.dorsal_phase = self.dorsal_phase[keep]

    def update(self, speed_bl: np.ndarray, tail_phase: np.ndarray, dt: float) -> FinAngles:
        """Advance the oscillators by ``dt`` at speeds ``speed_bl`` (body lengths/s).

        ``tail_phase`` is the phase of the tail's lateral sway (radians, per fish).
        """
        p = self.params
        s = np.clip(speed_bl / p.cruise_speed, 0.0, 1.0)
        rad = math.pi / 180.0
        turn = 2 * math.pi
        self.pectoral_phase = (self.pectoral_phase + turn * _lerp(p.pectoral_rate, s) * dt) % turn
        self.dorsal_phase = (self.dorsal_phase + turn * _lerp(p.dorsal_rate, s) * dt) % turn
        pect_mean = _lerp(p.pectoral_angle, s) * rad
        pect_amp = _lerp(p.pectoral_amplitude, s) * rad
        left = pect_mean + pect_amp * np.sin(self.pectoral_phase)
        right = pect_mean + pect_amp * np.sin(self.pectoral_phase + p.pectoral_phase * rad)
        dorsal = _lerp(p.dorsal_amplitude, s) * rad * np.sin(self.dorsal_phase)
        caudal = _lerp(p.caudal_amplitude, s) * rad * np.sin(tail_phase - p.caudal_lag * rad)
        return FinAngles(
            pectoral_left=np.maximum(left, 0.0),
            pectoral_right=np.maximum(right, 0.0),
            dorsal_raise=_lerp(p.dorsal_angle, s) * rad,
            dorsal=dorsal,
            caudal=caudal,
        )


DISPLAY_PECTORAL = math.radians(75.0)  # pectorals held wide open in a display
DISPLAY_DORSAL = math.radians(85.0)  # dorsal fin fully erected
DISPLAY_DAMPING = 0.7  # share of the fins' beat stilled at full display


def spread_fins(angles: FinAngles, display: np.ndarray) -> FinAngles:
    """The display posture blended in by ``display`` per fish (0 = as swum, 1 = full):
    pectorals held wide open with their beat stilled, dorsal fin erected, the dorsal
    flutter stilled - the "spread fins" of a cichlid's lateral display."""
    d = np.clip(np.asarray(display, dtype=float), 0.0, 1.0)
    keep = 1.0 - DISPLAY_DAMPING * d

    def toward(value: np.ndarray, target: float) -> np.ndarray:
        return target + (value - target) * (1.0 - d)

    return FinAngles(
        pectoral_left=toward(angles.pectoral_left * keep, DISPLAY_PECTORAL),
        pectoral_right=toward(angles.pectoral_right * keep, DISPLAY_PECTORAL),
        dorsal_raise=toward(angles.dorsal_raise, DISPLAY_DORSAL),
        dorsal=angles.dorsal * keep,
        caudal=angles.caudal,
    )
