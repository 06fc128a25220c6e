"""A species' spine: bones, gait law, spring tuning, curve bending and blend settings.

Keys of the ``spine:`` section of a species file (all optional; defaults in brackets)::

    spine:
      segments: 7              # bones in the spine, 5..10 [7]
      bones: [...]             # bone lengths as fractions of body length, head first;
                               #   `segments` positive numbers, normalised to sum 1
                               #   [a profile with a longer head bone]
      mode: spring             # lateral wave model: spring (spring/mass chain, default),
                               #   sine (travelling-sine reference), path (no wave)
      strouhal: 0.3            # tail-beat Strouhal number f*A/U, 0.05..1 [0.3]
      tail_amplitude: 0.25     # peak-to-peak tail excursion approached at high speed,
                               #   body lengths, (0, 0.6] [0.25]
      half_amplitude_speed: 1  # speed (body lengths/s) at which the tail amplitude is
                               #   half of tail_amplitude, > 0 [1.0]
      max_frequency: 12        # upper limit of the tail-beat frequency, Hz [12]
      wave_lag: 0.75           # phase lag from the first to the last joint, cycles [0.75]
      tail_gain: 6             # lateral amplitude of the last joint / the first, >= 1 [6]
      coupling: 0.8            # share of the parent spring in each segment's restoring
                               #   stiffness; the rest is the centring spring, (0, 1] [0.8]
      blend: 100               # percent of the lateral wave laid onto the path [100]
      turn_blend_start: 20     # path bend over the body (degrees) where the blend starts
                               #   to drop [20]
      turn_blend_end: 90       # bend at which the blend reached its minimum [90]
      turn_blend_min: 25       # the minimum, percent of `blend` [25]
      stiffness: 0.15          # fraction by which the path's bend over the body is
                               #   flattened (the body wave keeps the gait's amplitude:
                               #   it is laid on with 1 / (1 - stiffness)), 0..0.95
      smoothing: true          # smooth the travelled path with a cubic B-spline [true]
      speed_smoothing: 0.15    # time constant (s) of the speed the gait follows [0.15]

Speeds are in body lengths per second so one species file fits fish of any size.
How the spring constants follow from these numbers is explained in
:mod:`btstudio.anim.gait`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from btstudio.yamlio import KeyPath, Located, Problem, Section

MODES = ("spring", "sine", "path")
MIN_SEGMENTS = 5
MAX_SEGMENTS = 10


def default_bones(segments: int) -> tuple[float, ...]:
    """A plausible bone profile: a long head bone, then slowly shortening bones."""
    weights = [1.6] + [1.0 - 0.25 * i / max(segments - 2, 1) for i in range(segments - 1)]
    total = sum(weights)
    return tuple(w / total for w in weights)


@dataclass(frozen=True)
class SpineParams:
    """Everything about a species' spine that does not change from frame to frame."""

    segments: int = 7
    bones: tuple[float, ...] = field(default_factory=lambda: default_bones(7))
    mode: str = "spring"
    strouhal: float = 0.3
    tail_amplitude: float = 0.25
    half_amplitude_speed: float = 1.0
    max_frequency: float = 12.0
    wave_lag: float = 0.75
    tail_gain: float = 6.0
    coupling: float = 0.8
    blend: float = 100.0
    turn_blend_start: float = 20.0
    turn_blend_end: float = 90.0
    turn_blend_min: float = 25.0
    stiffness: float = 0.15
    smoothing: bool = True
    speed_smoothing: float = 0.15

    def __post_init__(self) -> None:
        if not MIN_SEGMENTS <= self.segments <= MAX_SEGMENTS:
            raise ValueError(f"segments must be {MIN_SEGMENTS}..{MAX_SEGMENTS}")
        if len(self.bones) != self.segments or min(self.bones) <= 0:
            raise ValueError("bones must be `segments` positive fractions")
        total = float(sum(self.bones))
        if abs(total - 1.0) > 1e-12:
            object.__setattr__(self, "bones", tuple(b / total for b in self.bones))
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}")
        if self.wave_lag <= 0 or self.wave_lag >= (self.segments - 1) / 2:
            raise ValueError("wave_lag must be in (0, (segments - 1) / 2) cycles")
        if self.tail_gain < 1 or not 0 < self.coupling <= 1:
            raise ValueError("tail_gain must be >= 1 and coupling in (0, 1]")
        if self.turn_blend_end <= self.turn_blend_start:
            raise ValueError("turn_blend_end must exceed turn_blend_start")

    @property
    def bone_array(self) -> np.ndarray:
        """Bone lengths as fractions of body length, shape (segments,)."""
        return np.asarray(self.bones, dtype=float)

    @classmethod
    def from_mapping(cls, located: Located, path: KeyPath) -> tuple[SpineParams, list[Problem]]:
        """Parse the ``spine:`` mapping at ``path``; bad values are reported and defaulted."""
        names = [f.name for f in fields(cls)]
        r = Section(located, path, names)
        d = cls()
        segments = r.integer("segments", d.segments, MIN_SEGMENTS, MAX_SEGMENTS)
        bones = r.numbers("bones", default_bones(segments), lo=0.0, lo_open=True)
        if len(bones) != segments:
            r.fail(
                (*r.path, "bones"),
                f"'{_dot(r.path)}.bones' must have {segments} numbers"
                f" (one per segment), got {len(bones)}",
            )
            bones = default_bones(segments)
        wave_lag = r.number("wave_lag", d.wave_lag, 0.0, None, lo_open=True)
        if wave_lag >= (segments - 1) / 2:
            r.fail(
                (*r.path, "wave_lag"),
                f"'{_dot(r.path)}.wave_lag' must be below"
                f" {(segments - 1) / 2:g} cycles for {segments} segments, got {wave_lag:g}",
            )
            wave_lag = min(d.wave_lag, (segments - 1) / 2 * 0.5)
        start = r.number("turn_blend_start", d.turn_blend_start, 0.0, 180.0)
        end = r.number("turn_blend_end", d.turn_blend_end, 0.0, 180.0)
        if end <= start:
            r.fail(
                (*r.path, "turn_blend_end"),
                f"'{_dot(r.path)}.turn_blend_end' must exceed"
                f" turn_blend_start ({start:g}), got {end:g}",
            )
            start, end = d.turn_blend_start, d.turn_blend_end
        params = cls(
            segments=segments,
            bones=bones,
            mode=r.choice("mode", d.mode, MODES),
            strouhal=r.number("strouhal", d.strouhal, 0.05, 1.0),
            tail_amplitude=r.number("tail_amplitude", d.tail_amplitude, 0.0, 0.6, lo_open=True),
            half_amplitude_speed=r.number(
                "half_amplitude_speed", d.half_amplitude_speed, 0.0, 100.0, lo_open=True
            ),
            max_frequency=r.number("max_frequency", d.max_frequency, 0.0, 60.0, lo_open=True),
            wave_lag=wave_lag,
            tail_gain=r.number("tail_gain", d.tail_gain, 1.0, 100.0),
            coupling=r.number("coupling", d.coupling, 0.0, 1.0, lo_open=True),
            blend=r.number("blend", d.blend, 0.0, 100.0),
            turn_blend_start=start,
            turn_blend_end=end,
            turn_blend_min=r.number("turn_blend_min", d.turn_blend_min, 0.0, 100.0),
            stiffness=r.number("stiffness", d.stiffness, 0.0, 0.95),
            smoothing=r.boolean("smoothing", d.smoothing),
            speed_smoothing=r.number("speed_smoothing", d.speed_smoothing, 0.0, 10.0),
        )
        return params, r.problems

    def to_mapping(self) -> dict[str, Any]:
        """Plain data for the ``spine:`` section; ``from_mapping`` reads it back equal."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = [float(b) for b in value] if f.name == "bones" else value
        return out


def _dot(path: KeyPath) -> str:
    return ".".join(str(p) for p in path)
