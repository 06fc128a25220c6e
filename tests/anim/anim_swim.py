"""Synthetic swims for the animation tests: head trajectories fed to Locomotion."""

from __future__ import annotations

import math

import numpy as np

from btstudio.anim.fins import FinParams
from btstudio.anim.locomotion import Locomotion, Pose
from btstudio.anim.spine_params import SpineParams

DT = 1.0 / 60.0


def make(
    n: int = 1, length: float | np.ndarray = 0.05, seed: int = 0, **spine: object
) -> Locomotion:
    """A Locomotion of ``n`` fish of ``length`` metres (scalar or per fish), facing +x."""
    lengths = np.broadcast_to(np.asarray(length, dtype=float), (n,)).copy()
    pos = np.zeros((n, 3))
    pos[:, 2] = np.arange(n) * 0.2
    fwd = np.tile([1.0, 0.0, 0.0], (n, 1))
    rng = np.random.default_rng(seed)
    return Locomotion(SpineParams(**spine), FinParams(), rng, lengths, pos, fwd)


class Swimmer:
    """Integrates heading and speed per fish; yields the sim-like inputs per frame."""

    def __init__(self, loco: Locomotion) -> None:
        self.loco = loco
        n = loco.n_fish
        self.pos = np.zeros((n, 3))
        self.pos[:, 2] = np.arange(n) * 0.2
        self.yaw = np.zeros(n)
        self.pitch = np.zeros(n)

    def step(
        self,
        speed: np.ndarray,
        yaw_rate: np.ndarray,
        pitch: np.ndarray | None = None,
        dt: float = DT,
    ) -> Pose:
        self.yaw = self.yaw + yaw_rate * dt
        if pitch is not None:
            self.pitch = pitch
        cp = np.cos(self.pitch)
        fwd = np.stack([cp * np.cos(self.yaw), np.sin(self.pitch), cp * np.sin(self.yaw)], axis=1)
        vel = fwd * speed[:, None]
        self.pos = self.pos + vel * dt
        return self.loco.update(self.pos, vel, fwd, dt)


def straight_swim(
    loco: Locomotion, speed_bl: float | np.ndarray, frames: int
) -> tuple[np.ndarray, np.ndarray]:
    """Swim every fish straight along +x at ``speed_bl`` body lengths/s (scalar or per fish).

    Returns lateral joint offsets (frames, fish, S+1) and drive phases (frames, fish).
    """
    sw = Swimmer(loco)
    speed = np.broadcast_to(np.asarray(speed_bl, dtype=float), (loco.n_fish,)) * loco.body_length
    lateral = np.empty((frames, loco.n_fish, loco.segments + 1))
    phase = np.empty((frames, loco.n_fish))
    for i in range(frames):
        pose = sw.step(speed, np.zeros(loco.n_fish))
        lateral[i] = pose.joints[:, :, 2] - sw.pos[:, None, 2]
        phase[i] = loco.theta
    return lateral, phase


def beat_frequency(signal: np.ndarray, dt: float = DT) -> float:
    """Frequency from upward zero crossings (linearly interpolated) of a zero-mean signal."""
    s = signal - signal.mean()
    up = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    times = (up + s[up] / (s[up] - s[up + 1])) * dt
    return float((len(times) - 1) / (times[-1] - times[0]))


def complex_amplitudes(lateral: np.ndarray, phase: np.ndarray) -> np.ndarray:
    """Per-joint complex amplitude of the component at the drive phase (lock-in)."""
    ref = np.exp(-1j * phase)
    return 2.0 * np.mean((lateral - lateral.mean(axis=0)) * ref[:, None], axis=0)


def wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + math.pi) % (2 * math.pi) - math.pi
