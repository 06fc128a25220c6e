"""The animation entry point: every fish's spine, path and fins, one compiled pass per frame.

One :class:`Locomotion` serves a whole population, any mix of species: fish are padded
to the largest segment count, their species settings become rows of per-fish parameter
arrays, and one kernel call (:func:`.kernels.update_frame`) animates them all::

    loco = Locomotion(spine, fins, rng, lengths, positions, forwards)  # first species
    rows = loco.add_fish(lengths2, positions2, forwards2, spine=spine2, fins=fins2)
    pose = loco.update(positions, velocities, forwards, dt)   # arrays (fish, 3)
    pose.rows(rows[0], rows[-1] + 1, spine2.segments)          # one species' views

Per fish and frame:

1. the speed (smoothed) sets the tail-beat frequency and amplitude (:mod:`.gait`);
2. the lateral wave advances - spring/mass chain (default), travelling-sine reference,
   or none (``path`` mode) - per fish (:meth:`Locomotion.set_mode`);
3. the head's path gets new support points and is smoothed;
4. the wave, blended by a percentage that drops in tight turns, is laid onto the path
   and the curve bender places the joints, then the stiffness flattens the joint angles;
5. segment frames and fin angles follow.

Positions are the snout (joint 0); metres and seconds, y up unless ``up`` is given.
The algorithm is the one of the numpy reference (:mod:`.reference`, the tests' oracle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from btstudio.anim import kernels as k
from btstudio.anim import path_kernels as pk
from btstudio.anim.fins import FinAngles, FinParams
from btstudio.anim.gait import SpringTuning
from btstudio.anim.layout import SpineLayout, parameter_row
from btstudio.anim.path_smoothing import subdivide
from btstudio.anim.pose import LocomotionDebug, Pose
from btstudio.anim.spine_params import MODES, SpineParams
from btstudio.anim.spring_spine import LATTICE

__all__ = ["FishBlock", "Locomotion", "LocomotionDebug", "Pose"]

WORLD_UP = np.array([0.0, 1.0, 0.0])


# per-fish state: name -> (dtype, trailing shape kind); "S" = segments, "2S", "S+1", "cap"
_FISH_ARRAYS: dict[str, tuple[type, str]] = {
    "layout": (np.int64, ""),
    "segs": (np.int64, ""),
    "body_length": (np.float64, ""),
    "bones": (np.float64, "S"),
    "params": (np.float64, "P"),
    "mode": (np.int64, ""),
    "speed": (np.float64, ""),
    "blend": (np.float64, ""),
    "turn": (np.float64, ""),
    "x": (np.float64, "2S"),
    "lattice": (np.int64, ""),
    "frac": (np.float64, ""),
    "z": (np.float64, "S"),
    "ring": (np.float64, "cap"),
    "newest": (np.int64, ""),
    "count": (np.int64, ""),
    "capacity": (np.int64, ""),
    "spacing": (np.float64, ""),
    "pect": (np.float64, ""),
    "dors": (np.float64, ""),
    "beat": (np.float64, "beat"),
}


class Locomotion:
    """Animation state of a population (any mix of spine layouts), one kernel per frame."""

    def __init__(
        self,
        spine: SpineParams,
        fins: FinParams,
        rng: np.random.Generator,
        body_lengths: np.ndarray | None = None,
        positions: np.ndarray | None = None,
        forwards: np.ndarray | None = None,
    ) -> None:
        self.spine = spine
        self.fin_params = fins
        self.rng = rng
        self.layouts: list[SpineLayout] = []
        self.s_max = 0
        self.cap_max = 0
        self._state: dict[str, np.ndarray] = {}
        self._tables: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._world_up = np.zeros((0, 3))
        self._last: dict[str, Any] = {}
        self._layout(spine)
        if body_lengths is not None:
            n = len(body_lengths)
            pos = np.zeros((n, 3)) if positions is None else positions
            fwd = np.tile([1.0, 0.0, 0.0], (n, 1)) if forwards is None else forwards
            self.add_fish(body_lengths, pos, fwd)

    # -- layout -----------------------------------------------------------------------

    def _layout(self, spine: SpineParams) -> int:
        """Index of ``spine``'s layout, adding (and re-padding to) it if new."""
        for i, known in enumerate(self.layouts):
            if known.spine == spine:
                return i
        lay = SpineLayout.of(spine)
        self.layouts.append(lay)
        s_max = max(self.s_max, spine.segments)
        cap_max = max(self.cap_max, lay.capacity)
        if self._state:
            self._repad(s_max, cap_max)
        else:
            self._state = {
                name: np.zeros((0, *self._trail(kind, s_max, cap_max)), dtype)
                for name, (dtype, kind) in _FISH_ARRAYS.items()
            }
        self.s_max, self.cap_max = s_max, cap_max
        self._tables = None
        return len(self.layouts) - 1

    @staticmethod
    def _trail(kind: str, s: int, cap: int) -> tuple[int, ...]:
        return {
            "": (),
            "S": (s,),
            "2S": (2 * s,),
            "P": (k.N_PARAMS,),
            "cap": (cap, 3),
            "beat": (5,),
        }[kind]

    def _repad(self, s_max: int, cap_max: int) -> None:
        for name, (_, kind) in _FISH_ARRAYS.items():
            old = self._state[name]
            shape = (old.shape[0], *self._trail(kind, s_max, cap_max))
            if shape != old.shape:
                new = np.zeros(shape, old.dtype)
                new[tuple(slice(0, d) for d in old.shape)] = old
                self._state[name] = new

    def _build_tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-layout windows, powers of the exact step and their drive inputs, padded."""
        n_lay, s, size = len(self.layouts), self.s_max, 2 * self.s_max
        windows = np.zeros((n_lay, s, 2), np.int64)
        powers = np.zeros((n_lay, LATTICE + 1, size, size))
        inputs = np.zeros((n_lay, LATTICE, LATTICE + 1, size))
        for i, lay in enumerate(self.layouts):
            m = 2 * lay.spine.segments
            windows[i, : lay.spine.segments] = lay.windows
            powers[i, :, :m, :m] = lay.spring._powers_t.transpose(0, 2, 1)
            inputs[i, :, :, :m] = lay.spring._inputs
        return windows, powers, inputs

    # -- population ---------------------------------------------------------------------

    def __getattr__(self, name: str) -> np.ndarray:
        state = self.__dict__.get("_state")
        if state is not None and name in state:
            return state[name]
        raise AttributeError(name)

    @property
    def n_fish(self) -> int:
        return int(self._state["segs"].shape[0])

    @property
    def segments(self) -> int:
        """Width of the pose: the largest segment count of the population."""
        return self.s_max

    @property
    def tuning(self) -> SpringTuning:
        """Spring tuning of the first species."""
        return self.layouts[0].tuning

    @property
    def theta(self) -> np.ndarray:
        """Drive phase per fish (radians): the tail-beat clock every wave model uses."""
        return (self._state["lattice"] + self._state["frac"]) * (2.0 * math.pi / LATTICE)

    def add_fish(
        self,
        body_lengths: np.ndarray,
        positions: np.ndarray,
        forwards: np.ndarray,
        spine: SpineParams | None = None,
        fins: FinParams | None = None,
    ) -> np.ndarray:
        """Append fish (of ``spine``/``fins``, default the first species') lying straight
        behind ``positions`` along ``-forwards``; returns their indices."""
        spine = self.spine if spine is None else spine
        fins = self.fin_params if fins is None else fins
        li = self._layout(spine)
        lay = self.layouts[li]
        lengths = np.asarray(body_lengths, dtype=float).reshape(-1)
        n = lengths.shape[0]
        pos = np.asarray(positions, dtype=float).reshape(n, 3)
        fwd = np.asarray(forwards, dtype=float).reshape(n, 3)
        fwd = fwd / np.linalg.norm(fwd, axis=1, keepdims=True)
        start = self.n_fish
        new: dict[str, np.ndarray] = {
            name: np.zeros((n, *self._trail(kind, self.s_max, self.cap_max)), dtype)
            for name, (dtype, kind) in _FISH_ARRAYS.items()
        }
        seg = spine.segments
        new["layout"][:] = li
        new["segs"][:] = seg
        new["body_length"][:] = lengths
        new["bones"][:, :seg] = lengths[:, None] * spine.bone_array[None]
        new["params"][:] = parameter_row(spine, fins, lay.tuning)[None]
        new["mode"][:] = MODES.index(spine.mode)
        new["blend"][:] = spine.blend / 100.0
        steps = np.mod(self.rng.uniform(0.0, 2 * math.pi, n), 2 * math.pi) / (
            2.0 * math.pi / LATTICE
        )
        new["lattice"][:] = np.floor(steps).astype(np.int64) % LATTICE
        new["frac"][:] = steps - np.floor(steps)
        new["capacity"][:] = lay.capacity
        new["spacing"][:] = lay.spacing_frac * lengths
        fin_phase = self.rng.uniform(0.0, 2 * math.pi, n)
        new["pect"][:] = fin_phase
        new["dors"][:] = fin_phase * 0.5
        new["beat"][:] = [np.inf, -np.inf, np.nan, np.nan, np.nan]  # nothing drawn yet
        for name in _FISH_ARRAYS:
            self._state[name] = np.concatenate([self._state[name], new[name]])
        self._last = {}
        idx = np.arange(start, start + n)
        self._reseed(idx, pos, fwd)
        return idx

    def _reseed(self, idx: np.ndarray, heads: np.ndarray, forwards: np.ndarray) -> None:
        """Straight "virtual past" behind ``heads``: slot s lies (cap - s) spacings back."""
        st = self._state
        for row, i in enumerate(idx.tolist()):
            cap = int(st["capacity"][i])
            back = (cap - np.arange(cap))[:, None].astype(float)
            st["ring"][i, :cap] = heads[row] - forwards[row] * back * st["spacing"][i]
            st["newest"][i] = cap - 1
            st["count"][i] = cap

    def remove_fish(self, indices: np.ndarray) -> None:
        """Delete fish ``indices``; later fish move down, keeping their order."""
        keep = np.ones(self.n_fish, dtype=bool)
        keep[np.asarray(indices, dtype=np.int64)] = False
        for name in _FISH_ARRAYS:
            self._state[name] = self._state[name][keep]
        self._last = {}

    def reset(self, indices: np.ndarray, positions: np.ndarray, forwards: np.ndarray) -> None:
        """Teleport fish: straight body behind ``positions``, spine at rest."""
        idx = np.asarray(indices, dtype=np.int64).reshape(-1)
        fwd = np.asarray(forwards, dtype=float).reshape(len(idx), 3)
        fwd = fwd / np.linalg.norm(fwd, axis=1, keepdims=True)
        self._reseed(idx, np.asarray(positions, dtype=float).reshape(len(idx), 3), fwd)
        self._state["x"][idx] = 0.0
        self._state["z"][idx] = 0.0

    def set_mode(self, indices: np.ndarray | slice, mode: str) -> None:
        """Choose the lateral wave model (``spring``, ``sine`` or ``path``) of fish."""
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        self._state["mode"][indices] = MODES.index(mode)

    def kick(self, fish: int, node: int, offset: float, velocity: float = 0.0) -> None:
        """Displace one spine node (for tests and the debugger's 'poke the tail')."""
        st = self._state
        s = int(st["segs"][fish])
        st["x"][fish, node] += offset
        st["x"][fish, s + node] += velocity
        st["z"][fish, node] += offset

    # -- the frame ----------------------------------------------------------------------

    def update(
        self,
        positions: np.ndarray,
        velocities: np.ndarray,
        forwards: np.ndarray,
        dt: float,
        up: np.ndarray | None = None,
        display: np.ndarray | None = None,
    ) -> Pose:
        """Advance every fish by ``dt`` seconds and return its pose; ``display`` (0..1 per
        fish) spreads the fins of displaying fish (:func:`~btstudio.anim.fins.spread_fins`,
        applied in the kernel to the fish whose ``display`` is above 0)."""
        n = self.n_fish
        if n == 0:
            return self._empty_pose()
        if self._tables is None:
            self._tables = self._build_tables()
        windows, powers, inputs = self._tables
        pos = np.ascontiguousarray(positions, dtype=np.float64).reshape(n, 3)
        vel = np.ascontiguousarray(velocities, dtype=np.float64).reshape(n, 3)
        fwd = np.ascontiguousarray(forwards, dtype=np.float64).reshape(n, 3)
        if up is None:
            if self._world_up.shape[0] != n:
                self._world_up = np.tile(WORLD_UP, (n, 1))
            ups = self._world_up
        else:
            ups = np.ascontiguousarray(np.broadcast_to(np.asarray(up, dtype=np.float64), (n, 3)))
        if display is None:
            shown = np.zeros(n)
        else:
            shown = np.ascontiguousarray(display, dtype=np.float64).reshape(n)
        s, st = self.s_max, self._state
        joints = np.empty((n, s + 1, 3))
        seg_fwd, seg_side, seg_up = (np.empty((n, s, 3)) for _ in range(3))
        fins = np.empty((n, 5))
        freq, amplitude = np.empty(n), np.empty(n)
        centre = np.empty((n, s + 1, 3))
        offsets = np.zeros((n, s))
        raw_count = np.empty(n, np.int64)
        k.update_frame(
            pos, vel, fwd, ups, up is None, float(dt),
            st["layout"], st["segs"], st["body_length"], st["bones"], st["params"], st["mode"],
            windows, powers, inputs,
            st["speed"], st["blend"], st["turn"], st["x"], st["lattice"], st["frac"], st["z"],
            st["ring"], st["newest"], st["count"], st["capacity"], st["spacing"],
            st["pect"], st["dors"],
            joints, seg_fwd, seg_side, seg_up, fins, freq, amplitude,
            centre, offsets, raw_count, st["beat"], shown,
        )  # fmt: skip
        self._last = {
            "head": pos.copy(),
            "raw_count": raw_count,
            "centre": centre,
            "offsets": offsets,
            "joints": joints,
            "freq": freq,
        }
        fin_angles = FinAngles(fins[:, 0], fins[:, 1], fins[:, 2], fins[:, 3], fins[:, 4])
        beat = st["beat"]
        return Pose(
            joints,
            seg_fwd,
            seg_side,
            seg_up,
            fin_angles,
            freq,
            amplitude,
            st["blend"].copy(),
            beat[:, 3].copy(),
            beat[:, 4].copy(),
        )

    def _empty_pose(self) -> Pose:
        s = self.s_max
        none = np.zeros(0)
        fins = FinAngles(none, none.copy(), none.copy(), none.copy(), none.copy())
        frame = np.zeros((0, s, 3))
        return Pose(
            np.zeros((0, s + 1, 3)),
            frame,
            frame.copy(),
            frame.copy(),
            fins,
            none.copy(),
            none.copy(),
            none.copy(),
            none.copy(),
            none.copy(),
        )

    def debug(self, fish: int) -> LocomotionDebug:
        """Overlay data of fish ``fish`` from the last :meth:`update`."""
        if not self._last:
            raise RuntimeError("debug() needs an update() first")
        last, st = self._last, self._state
        if not 0 <= fish < self.n_fish:
            raise IndexError(fish)
        s = int(st["segs"][fish])
        rc = int(last["raw_count"][fish])
        raw = np.empty((self.cap_max + 1, 3))
        pk.logical_path(
            st["ring"],
            fish,
            int(st["newest"][fish]),
            rc - 1,
            int(st["capacity"][fish]),
            last["head"],
            raw,
        )
        support = raw[:rc].copy()
        if st["params"][fish, k.P_SMOOTHING] > 0.5:
            out = np.empty((3, 1, 2 * rc - 1))
            subdivide(support.T[:, None, :], np.array([rc]), out)
            path = out[:, 0].T.copy()
        else:
            path = support.copy()
        return LocomotionDebug(
            support_points=support,
            support_count=rc,
            path=path,
            sphere_centres=last["centre"][fish, :s].copy(),
            sphere_radii=st["bones"][fish, :s].copy(),
            lateral_offsets=last["offsets"][fish, :s].copy(),
            joints=last["joints"][fish, : s + 1].copy(),
            blend=float(st["blend"][fish]),
            frequency=float(last["freq"][fish]),
            mode=MODES[int(st["mode"][fish])],
        )


@dataclass
class FishBlock:
    """One species' contiguous rows ``start:stop`` of a population :class:`Locomotion`."""

    loco: Locomotion
    start: int
    stop: int
    segments: int

    @property
    def n_fish(self) -> int:
        return self.stop - self.start

    def pose(self, pose: Pose) -> Pose | None:
        """This block's part of a population pose (views), None when it has no fish."""
        return pose.rows(self.start, self.stop, self.segments) if self.n_fish else None

    def debug(self, fish: int) -> LocomotionDebug:
        """Overlay data of the block's fish ``fish`` (local index) from the last update."""
        if not 0 <= fish < self.n_fish:
            raise IndexError(fish)
        return self.loco.debug(self.start + fish)
