"""The spring/mass BCF spine: lateral offsets of every joint behind the snout.

State per fish: ``x = [z, v]`` of shape (fish, 2 S) - the lateral offsets (metres) of
joints 1..S and their rates of change per radian of drive phase. The head node is
pulled by the left/right/off drive; every other node only by its parent (one-way, so a
disturbance never travels back toward the head) and by its damped centring spring.

The equation is linear with constant coefficients in drive-phase time (see
:mod:`btstudio.anim.gait`), and the drive is constant between its switching points,
which lie on multiples of 30 degrees. So the spine is advanced on a fixed phase lattice
of ``LATTICE`` steps per cycle aligned with those points, each step *exactly*
(zero-order-hold discretisation: ``x <- Phi x + Gamma u`` with ``Phi = exp(A h)``):
no integration error, unconditionally stable at any frequency, and the wave has exactly
the designed per-stage gain and lag. Between lattice points the state is interpolated
linearly by the fractional phase, so the output moves smoothly every frame.
"""

from __future__ import annotations

import math

import numpy as np

from btstudio.anim.gait import SpringTuning, drive_signal

LATTICE = 24  # phase steps per drive cycle; a multiple of 12 (drive switches every 30 deg)


def _transition(tuning: SpringTuning, segments: int, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact one-step matrices (Phi, Gamma) of the chain for phase step ``h``."""
    from scipy.linalg import expm  # here, not at the top: tree validation never needs it

    s = segments
    a = np.zeros((2 * s + 1, 2 * s + 1))
    a[:s, s : 2 * s] = np.eye(s)
    a[s : 2 * s, :s] = -(tuning.k_parent + tuning.k_centre) * np.eye(s)
    a[s : 2 * s, :s] += tuning.k_parent * np.eye(s, k=-1)
    a[s : 2 * s, s : 2 * s] = -tuning.damping * np.eye(s)
    a[s, 2 * s] = tuning.k_parent  # the drive pulls the head node
    full = expm(a * h)
    phi = full[: 2 * s, : 2 * s].copy()
    gamma = full[: 2 * s, 2 * s].copy()
    # One-way coupling is structural: no node ever depends on a node behind it.
    node = np.concatenate([np.arange(s), np.arange(s)])
    phi[node[:, None] < node[None, :]] = 0.0
    return phi, gamma


class SpringSpine:
    """Vectorised spring chains for the fish of one spine layout."""

    def __init__(self, tuning: SpringTuning, segments: int) -> None:
        self.tuning = tuning
        self.segments = segments
        self.step_phase = 2.0 * math.pi / LATTICE
        phi, gamma = _transition(tuning, segments, self.step_phase)
        self._phi_t = phi.T.copy()
        self._gamma = gamma
        mid = (np.arange(LATTICE) + 0.5) * self.step_phase
        self._levels = drive_signal(mid)
        # k steps at once: x <- Phi^k x + drive * G[lattice, k] (G sums the drive's inputs)
        size = 2 * segments
        self._powers_t = np.empty((LATTICE + 1, size, size))
        self._inputs = np.zeros((LATTICE, LATTICE + 1, size))
        power = np.eye(size)
        for k in range(LATTICE + 1):
            self._powers_t[k] = power.T
            power = phi @ power
        for start in range(LATTICE):
            acc = np.zeros(size)
            for k in range(1, LATTICE + 1):
                acc = phi @ acc + gamma * self._levels[(start + k - 1) % LATTICE]
                self._inputs[start, k] = acc
        self.x = np.zeros((0, 2 * segments))
        self.lattice = np.zeros(0, dtype=np.int64)
        self.frac = np.zeros(0)
        self.z = np.zeros((0, segments))

    def add(self, phases: np.ndarray) -> None:
        """Append fish at rest whose drive starts at ``phases`` (radians)."""
        steps = np.mod(phases, 2 * math.pi) / self.step_phase
        n = steps.shape[0]
        self.x = np.concatenate([self.x, np.zeros((n, 2 * self.segments))])
        self.lattice = np.concatenate([self.lattice, np.floor(steps).astype(np.int64) % LATTICE])
        self.frac = np.concatenate([self.frac, steps - np.floor(steps)])
        self.z = np.concatenate([self.z, np.zeros((n, self.segments))])

    def remove(self, keep: np.ndarray) -> None:
        """Keep only the fish where boolean ``keep`` is true."""
        self.x, self.lattice = self.x[keep], self.lattice[keep]
        self.frac, self.z = self.frac[keep], self.z[keep]

    def rest(self, idx: np.ndarray) -> None:
        """Put fish ``idx`` at rest (no offset, no motion)."""
        self.x[idx] = 0.0
        self.z[idx] = 0.0

    @property
    def phase(self) -> np.ndarray:
        """Current drive phase per fish, radians in [0, 2 pi)."""
        return (self.lattice + self.frac) * self.step_phase

    def advance(self, dtheta: np.ndarray, drive_amp: np.ndarray) -> np.ndarray:
        """Advance by ``dtheta`` radians of phase with drive amplitude ``drive_amp`` (m).

        Fish that cross the same number ``k`` of lattice points share one product with
        the precomputed ``Phi^k`` (a handful of distinct ``k`` per frame), so the cost
        does not grow with the frequency. Returns (and keeps in :attr:`z`) the lateral
        offsets (fish, S) at the new phase.
        """
        if self.x.shape[0] == 0:
            return self.z
        total = self.frac + dtheta / self.step_phase
        steps = np.floor(total).astype(np.int64)
        self.frac = total - steps
        while steps.any():
            k_all = np.minimum(steps, LATTICE)
            for k in np.unique(k_all[k_all > 0]):
                group = np.nonzero(k_all == k)[0]
                lat = self.lattice[group]
                self.x[group] = (
                    self.x[group] @ self._powers_t[k]
                    + drive_amp[group, None] * self._inputs[lat, k]
                )
                self.lattice[group] = (lat + k) % LATTICE
            steps = steps - k_all
        ahead = (
            self.x @ self._phi_t
            + (drive_amp * self._levels[self.lattice])[:, None] * (self._gamma[None, :])
        )
        s = self.segments
        self.z = self.x[:, :s] + self.frac[:, None] * (ahead[:, :s] - self.x[:, :s])
        return self.z

    def kick(self, fish: int, node: int, offset: float, velocity: float = 0.0) -> None:
        """Displace one node (for tests and the debugger's 'poke the tail')."""
        self.x[fish, node] += offset
        self.x[fish, self.segments + node] += velocity
        self.z[fish, node] += offset
