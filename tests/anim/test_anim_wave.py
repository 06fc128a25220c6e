"""The BCF wave: travels head to tail, one-way, with a real fish's frequency and amplitude."""

from __future__ import annotations

import math

import numpy as np
import pytest
from anim_swim import DT, beat_frequency, complex_amplitudes, make, straight_swim, wrap

from btstudio.anim.gait import SpringTuning, drive_signal
from btstudio.anim.spine_params import SpineParams
from btstudio.anim.spring_spine import SpringSpine

CRUISE = 2.0  # body lengths per second


def _steady(
    mode: str,
    speed: float | np.ndarray = CRUISE,
    length: float | np.ndarray = 0.05,
    n: int = 1,
    **kw: object,
):
    """Steady straight swims of ``n`` fish at once: (loco, lateral, unwrapped phase)."""
    loco = make(n, length, mode=mode, **kw)
    lateral, phase = straight_swim(loco, speed, 600)
    return loco, lateral[240:], np.unwrap(phase[240:], axis=0)


@pytest.mark.parametrize("mode", ["spring", "sine"])
def test_phase_lag_grows_monotonically_head_to_tail(mode: str) -> None:
    loco, lateral, phase = _steady(mode)
    amp = complex_amplitudes(lateral[:, 0, 1:], phase[:, 0])
    lag = -np.angle(amp)
    steps = wrap(np.diff(lag))
    assert np.all(steps > 0.3), steps  # every joint lags its parent clearly
    assert np.all(steps < math.pi - 0.3), steps
    assert np.all(np.abs(amp) > 0)


def test_spring_stage_lag_matches_the_design() -> None:
    loco, lateral, phase = _steady("spring", stiffness=0.0)
    amp = complex_amplitudes(lateral[:, 0, 1:], phase[:, 0])
    steps = wrap(np.diff(-np.angle(amp)))
    np.testing.assert_allclose(steps, loco.tuning.stage_lag, atol=0.08)
    ratios = np.abs(amp[1:]) / np.abs(amp[:-1])
    np.testing.assert_allclose(ratios, loco.tuning.stage_gain, rtol=0.06)


def test_tail_disturbance_never_reaches_the_head() -> None:
    quiet = make(1, mode="spring")
    poked = make(1, mode="spring")
    from anim_swim import Swimmer

    a, b = Swimmer(quiet), Swimmer(poked)
    speed = np.array([CRUISE * 0.05])
    for i in range(400):
        if i == 100:
            poked.kick(0, poked.segments - 1, 0.01, 0.02)
        if i == 200:
            poked.kick(0, 3, 0.005)
        pa = a.step(speed, np.array([0.3]))
        pb = b.step(speed, np.array([0.3]))
        # joints 0..S-1 depend only on nodes before the tail node
        if i >= 100:
            k = 3 if i >= 200 else poked.segments - 1
            np.testing.assert_array_equal(quiet.z[0, :k], poked.z[0, :k])
            np.testing.assert_array_equal(pa.joints[0, : k + 1], pb.joints[0, : k + 1])
    assert not np.array_equal(quiet.z, poked.z)


def test_chain_coupling_is_one_way_in_the_exact_step() -> None:
    tuning = SpringTuning.from_params(SpineParams())
    spine = SpringSpine(tuning, 7)
    spine.add(np.array([0.0]))
    spine.kick(0, 6, 1.0, 1.0)
    for _ in range(50):
        spine.advance(np.array([0.4]), np.array([0.0]))
    assert np.all(spine.x[0, :6] == 0.0) and np.all(spine.x[0, 7:13] == 0.0)
    assert spine.x[0, 6] != 0.0


def test_frequency_and_amplitude_rise_with_speed() -> None:
    speeds = np.array([0.5, 1.0, 2.0, 3.0, 4.5])
    _, lateral, _ = _steady("spring", speeds, n=len(speeds))
    freqs = [beat_frequency(lateral[:, i, -1]) for i in range(len(speeds))]
    amps = [np.ptp(lateral[:, i, -1]) / 0.05 for i in range(len(speeds))]
    assert np.all(np.diff(freqs) > 0.1), freqs
    assert np.all(np.diff(amps) > 0.002), amps


@pytest.mark.parametrize("mode", ["spring", "sine"])
def test_strouhal_and_tail_amplitude_at_cruising_speed(mode: str) -> None:
    lengths = np.array([0.02, 0.05, 0.12])
    _, lateral, _ = _steady(mode, CRUISE, lengths, n=3)
    for i, length in enumerate(lengths):
        f = beat_frequency(lateral[:, i, -1])
        a = float(np.ptp(lateral[:, i, -1]))
        u = CRUISE * length
        assert 0.1 <= a / length <= 0.3, a / length
        assert 0.2 <= f * a / u <= 0.4, f * a / u


def test_tuning_solves_the_stage_response() -> None:
    for lag, gain, coupling in [(0.75, 6.0, 0.8), (0.5, 3.0, 1.0), (1.2, 10.0, 0.3)]:
        p = SpineParams(wave_lag=lag, tail_gain=gain, coupling=coupling)
        t = SpringTuning.from_params(p)
        h = t.response(1.0)
        assert abs(abs(h) - gain ** (1 / 6)) < 1e-12
        assert abs(-np.angle(h) - 2 * math.pi * lag / 6) < 1e-12
        assert t.k_centre >= 0 and t.damping > 0
        # the drive's harmonics are filtered: its 5th (20 % of the fundamental) is damped
        limit = 0.012 if (lag, gain, coupling) == (0.75, 6.0, 0.8) else 0.05
        assert abs(t.response(5.0)) * 0.2 / abs(h) < limit


def test_drive_is_left_right_off() -> None:
    theta = np.linspace(0, 2 * math.pi, 13)[:-1] + 0.01
    np.testing.assert_array_equal(drive_signal(theta), [0, 1, 1, 1, 1, 0, 0, -1, -1, -1, -1, 0])


def _is_single_travelling_mode(lateral: np.ndarray, phase: np.ndarray) -> bool:
    """One travelling wave: no amplitude dip inside the body, lag rising, sine-shaped."""
    amp = complex_amplitudes(lateral, phase)
    mag = np.abs(amp)
    if np.any(mag < 0.05 * mag.max()):
        return False
    if np.any(mag[1:-1] < 0.9 * np.minimum(mag[:-2], mag[2:])):
        return False
    steps = wrap(np.diff(-np.angle(amp)))
    if np.any(steps <= 0.1):
        return False
    fitted = np.real(amp[None, :] * np.exp(1j * phase)[:, None])
    resid = lateral - lateral.mean(axis=0) - fitted
    explained = 1 - np.var(resid, axis=0) / np.var(lateral, axis=0)
    return bool(np.all(explained > 0.95))


def test_detector_flags_a_standing_wave() -> None:
    phase = np.arange(600) * 0.3
    j = np.arange(7)
    standing = np.cos(math.pi * j / 6)[None, :] * np.sin(phase)[:, None]
    travelling = ((1 + j) * 0.01)[None, :] * np.sin(phase[:, None] - 0.8 * j[None, :])
    assert not _is_single_travelling_mode(standing, phase)
    assert _is_single_travelling_mode(travelling, phase)


def test_no_standing_wave_over_a_sweep_of_speeds() -> None:
    speeds = np.array([0.0, 0.25, 0.75, 1.5, 3.0, 6.0, 12.0, 25.0])
    loco = make(len(speeds), 0.05, mode="spring")
    from anim_swim import Swimmer

    sw = Swimmer(loco)
    zs, ph = [], []
    for i in range(640):
        sw.step(speeds * 0.05, np.zeros(len(speeds)))
        if i >= 240:
            zs.append(loco.z.copy())
            ph.append(loco.theta.copy())
    z, p = np.array(zs), np.unwrap(np.array(ph), axis=0)
    assert np.abs(z[:, 0]).max() < 1e-9  # at rest there is no wave at all
    for i in range(1, len(speeds)):
        assert _is_single_travelling_mode(z[:, i], p[:, i]), speeds[i]


def test_speed_ramp_keeps_one_travelling_mode() -> None:
    loco = make(1, 0.05, mode="spring")
    from anim_swim import Swimmer

    sw = Swimmer(loco)
    zs, ph = [], []
    for i in range(840):
        u = 0.5 + 4.0 * i / 1200  # steady acceleration, frequency rising all the time
        sw.step(np.array([u * 0.05]), np.zeros(1))
        if i >= 600:
            zs.append(loco.z[0].copy())
            ph.append(loco.theta[0])
    z = np.array(zs)
    z = z / np.linspace(1, 1.1, len(z))[:, None]  # amplitude rises slightly over the window
    assert _is_single_travelling_mode(z, np.unwrap(np.array(ph)))
    assert DT > 0
