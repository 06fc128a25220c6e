"""The gait law (tail-beat frequency and amplitude from speed) and the spring tuning.

**Frequency and amplitude from speed.** Real fish swim at a nearly constant Strouhal
number ``St = f * A / U`` of 0.2-0.4 (``A`` the peak-to-peak tail excursion), and their
tail-beat frequency grows linearly with speed while the amplitude saturates near
0.2 body lengths. With ``u = U / L`` (body lengths per second) we take the amplitude

    A(u) / L = A_max * u / (u + u_half)

(rising with speed, half of ``A_max`` at ``u_half``), and the frequency that keeps the
Strouhal number exact,

    f(u) = St * U / A = St * (u + u_half) / A_max,

which is linear in speed with a positive intercept ``St * u_half / A_max`` at rest (the
slow idle beat), as measured for real fish. ``f`` is capped at ``max_frequency`` (a
render-rate limit; above it the Strouhal number drops).

**The spring constants (the thesis's open problem).** Each spine node ``i`` (the lateral
offset ``z_i`` of joint ``i + 1``) obeys, per unit mass,

    z_i'' = k_p (z_parent - z_i) - k_c z_i - c v_i

with the head node's "parent" the left/right/off drive signal. The coupling is one-way
(a child never pushes its parent), so nothing is reflected at the tail and no standing
wave can form; what remains is to make each stage's steady response to the drive
frequency ``w = 2 pi f`` the wanted travelling wave: gain ``g`` and phase lag ``phi``
per stage. A stage's transfer function is ``H(iw) = k_p / (k_p + k_c - w^2 + i c w)``;
setting ``H = g e^{-i phi}`` and solving gives, with ``a = k_p / w^2``,

    k_p = a w^2,   k_c = w^2 (1 + a (cos(phi) / g - 1)),   c = w a sin(phi) / g.

``k_c >= 0`` needs ``a <= 1 / (1 - cos(phi) / g)``; ``coupling`` (0, 1] picks ``a`` as
that share of the maximum, which makes ``k_c = (1 - coupling) w^2``. Because all
constants scale with ``w^2`` (damping with ``w``), the equation written in the drive
phase ``theta`` (``d theta = w dt``) has constant coefficients::

    z_i'' = a (z_parent - z_i) - (1 - coupling) z_i - gamma z_i',   gamma = a sin(phi) / g

so the spine is advanced in phase time (exactly, see :mod:`.spring_spine`): re-tuning
the springs to every new frequency is exact, a speed change never sets off a transient,
and the wave keeps its shape (one travelling mode, lag ``phi`` and gain ``g`` per stage)
at every speed.

The drive itself is a three-level signal (left for 120 degrees, off for 60, right for 120,
off for 60): the 60-degree pauses remove its third harmonic, and the springs filter out
the rest (with the default tuning the fifth harmonic is about 1 % of the fundamental at
the first joint and shrinks further at every joint behind it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from btstudio.anim.spine_params import SpineParams

# Fourier amplitude of the fundamental of the left/right/off drive (pulse width 120 deg).
DRIVE_FUNDAMENTAL = 4.0 / math.pi * math.sin(math.pi / 3.0)


@dataclass(frozen=True)
class SpringTuning:
    """Phase-time spring constants of one spine (per unit mass, per rad^2 of phase)."""

    stage_gain: float  # g: amplitude ratio child / parent
    stage_lag: float  # phi: phase lag per stage, radians
    k_parent: float  # a = k_p / w^2
    k_centre: float  # k_c / w^2
    damping: float  # c / w
    drive_scale: float  # drive amplitude per metre of half tail amplitude

    @classmethod
    def from_params(cls, params: SpineParams) -> SpringTuning:
        n = params.segments
        g = params.tail_gain ** (1.0 / (n - 1))
        phi = 2.0 * math.pi * params.wave_lag / (n - 1)
        a = params.coupling / (1.0 - math.cos(phi) / g)
        return cls(
            stage_gain=g,
            stage_lag=phi,
            k_parent=a,
            k_centre=1.0 - params.coupling,
            damping=a * math.sin(phi) / g,
            drive_scale=1.0 / (g**n * DRIVE_FUNDAMENTAL),
        )

    def response(self, harmonic: float = 1.0) -> complex:
        """Steady-state complex gain of one stage at ``harmonic`` times the drive."""
        w = harmonic
        return self.k_parent / complex(self.k_parent + self.k_centre - w * w, self.damping * w)


def drive_signal(theta: np.ndarray) -> np.ndarray:
    """Left/right/off contraction signal of the head: +1, 0 or -1 by drive phase."""
    s = np.sin(theta)
    return np.where(s > 0.5, 1.0, np.where(s < -0.5, -1.0, 0.0))


def tail_amplitude(params: SpineParams, speed_bl: np.ndarray) -> np.ndarray:
    """Peak-to-peak tail excursion in body lengths at speed ``speed_bl`` (body lengths/s)."""
    u = np.maximum(speed_bl, 0.0)
    return params.tail_amplitude * u / (u + params.half_amplitude_speed)


def beat_frequency(params: SpineParams, speed_bl: np.ndarray) -> np.ndarray:
    """Tail-beat frequency in Hz at speed ``speed_bl`` (body lengths/s), capped."""
    u = np.maximum(speed_bl, 0.0)
    f = params.strouhal * (u + params.half_amplitude_speed) / params.tail_amplitude
    return np.minimum(f, params.max_frequency)


def wave_gain(params: SpineParams) -> float:
    """Gain on the lateral wave that undoes the stiffness's flattening of it.

    The stiffness scales every joint angle by ``1 - stiffness`` (:func:`.curve_bender.stiffen`)
    so that a turn bends the body less; for the small angles of the body wave the joint
    angles are linear in the lateral offsets, so the same flattening would shrink the
    wave by ``1 - stiffness`` as well (the rendered tail beat fell below the gait's
    amplitude and Strouhal number). Laying the wave on with ``1 / (1 - stiffness)``
    gives the flattened path bend plus the gait's own wave: stiffness flattens only the
    bend.
    """
    return 1.0 / (1.0 - params.stiffness)
