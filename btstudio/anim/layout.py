"""What a species' spine and fins fix for every fish of it, laid out for the kernels.

:class:`SpineLayout` holds one spine's exact-step spring tables, bender windows and
support-point capacity; :func:`parameter_row` turns spine and fin settings into the
per-fish parameter vector of :mod:`.kernels` (columns ``P_*``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from btstudio.anim import kernels as k
from btstudio.anim.fins import FinParams
from btstudio.anim.gait import SpringTuning, wave_gain
from btstudio.anim.spine_params import SpineParams
from btstudio.anim.spring_spine import SpringSpine


@dataclass
class SpineLayout:
    """What one species' spine fixes for every fish of it: tables and bender windows."""

    spine: SpineParams
    tuning: SpringTuning
    spring: SpringSpine  # only its exact-step tables are used
    capacity: int  # support points per fish
    spacing_frac: float  # support point spacing, body lengths
    windows: np.ndarray  # (S, 2) per bone: vertices skipped, sections searched

    @classmethod
    def of(cls, spine: SpineParams) -> SpineLayout:
        tuning = SpringTuning.from_params(spine)
        fractions = spine.bone_array
        spacing = 0.5 * float(fractions.min())
        eff = spacing / (2.0 if spine.smoothing else 1.0)
        # Path vertices searched per bone: skip those within 0.7 bone lengths of arc (they
        # are inside its sphere), reach 1.3 bone lengths (the arc of a bone bent round a
        # turn of radius ~0.6 bone lengths; tighter turns fall back to the last window
        # section, lengths still exact).
        windows = []
        for f in fractions:
            skip = max(0, int(math.floor(0.7 * float(f) / eff)) - 1)
            windows.append((skip, int(math.ceil(1.3 * float(f) / eff)) + 2 - skip))
        return cls(
            spine,
            tuning,
            SpringSpine(tuning, spine.segments),
            int(math.ceil(1.7 / spacing)) + 8,
            spacing,
            np.asarray(windows, dtype=np.int64),
        )


def parameter_row(spine: SpineParams, fins: FinParams, tuning: SpringTuning) -> np.ndarray:
    """The per-fish parameter vector of :mod:`.kernels` (columns ``P_*``)."""
    row = np.zeros(k.N_PARAMS)
    row[k.P_STROUHAL] = spine.strouhal
    row[k.P_TAIL_AMPLITUDE] = spine.tail_amplitude
    row[k.P_HALF_SPEED] = spine.half_amplitude_speed
    row[k.P_MAX_FREQUENCY] = spine.max_frequency
    row[k.P_BLEND] = spine.blend
    row[k.P_TURN_START] = spine.turn_blend_start
    row[k.P_TURN_END] = spine.turn_blend_end
    row[k.P_TURN_MIN] = spine.turn_blend_min
    row[k.P_STIFFNESS] = spine.stiffness
    row[k.P_SMOOTHING] = 1.0 if spine.smoothing else 0.0
    row[k.P_SPEED_SMOOTHING] = spine.speed_smoothing
    row[k.P_STAGE_LAG] = tuning.stage_lag
    row[k.P_DRIVE_SCALE] = tuning.drive_scale
    row[k.P_TAIL_GAIN] = spine.tail_gain
    row[k.P_WAVE_GAIN] = wave_gain(spine)
    row[k.P_CRUISE] = fins.cruise_speed
    for col, pair in (
        (k.P_PECT_ANGLE, fins.pectoral_angle),
        (k.P_PECT_AMPLITUDE, fins.pectoral_amplitude),
        (k.P_PECT_RATE, fins.pectoral_rate),
        (k.P_DORSAL_ANGLE, fins.dorsal_angle),
        (k.P_DORSAL_AMPLITUDE, fins.dorsal_amplitude),
        (k.P_DORSAL_RATE, fins.dorsal_rate),
        (k.P_CAUDAL_AMPLITUDE, fins.caudal_amplitude),
    ):
        row[col], row[col + 1] = pair
    row[k.P_PECT_PHASE] = fins.pectoral_phase
    row[k.P_CAUDAL_LAG] = fins.caudal_lag
    return row
