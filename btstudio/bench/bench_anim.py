"""``anim`` benchmarks: one animation frame for 50, 500 and 5,000 fish of 7 segments.

The baseline is the same algorithm written as a plain per-fish Python loop over floats
(:class:`ScalarLocomotion`: spring/mass spine on the same phase lattice, support points,
B-spline smoothing, offset sphere intersection, stiffness, frames and fins), run in the
same process on the same swim. ``tests/anim`` checks that it gives the same joints as
the compiled :class:`~btstudio.anim.locomotion.Locomotion` and the numpy reference
(:class:`~btstudio.anim.reference.ReferenceLocomotion`, the previous vectorised version,
timed as ``anim.update.numpy.*``), so the ratios compare like with like. The baseline is
timed on at most ``BASELINE_FISH`` fish (its cost per fish does not depend on the count).
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from btstudio.anim.fins import FinParams
from btstudio.anim.locomotion import Locomotion
from btstudio.anim.reference import ReferenceLocomotion
from btstudio.anim.spine_params import SpineParams
from btstudio.bench.harness import BenchContext, Record, benchmark

try:  # involuntary context switches: Unix only
    import resource
except ImportError:  # pragma: no cover - Windows
    resource = None  # type: ignore[assignment]

BASELINE_FISH = 100
DT = 1.0 / 60.0
Vec = list[float]


def _sub(a: Vec, b: Vec) -> Vec:
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: Vec, b: Vec) -> Vec:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _unit(v: Vec, fallback: Vec) -> Vec:
    n = math.sqrt(_dot(v, v))
    return [v[0] / n, v[1] / n, v[2] / n] if n > 1e-12 else list(fallback)


class ScalarLocomotion:
    """The per-fish Python-loop version of :class:`Locomotion` (spring mode, no Qt)."""

    def __init__(self, loco: ReferenceLocomotion) -> None:
        """Copy the state of ``loco`` (just built, before any update)."""
        self.p = loco.spine
        self.fp = loco.fin_params
        self.windows = list(loco.windows)
        spring = loco.spring
        self.phi = spring._phi_t.T.tolist()
        self.gamma = spring._gamma.tolist()
        self.levels = spring._levels.tolist()
        self.h0 = spring.step_phase
        self.lattice_n = len(self.levels)
        self.drive_scale = loco.tuning.drive_scale
        self.stage_lag = loco.tuning.stage_lag
        self.fish = []
        for i in range(loco.n_fish):
            ring = loco.paths
            self.fish.append(
                {
                    "L": float(loco.body_length[i]),
                    "bones": loco.bones[i].tolist(),
                    "x": spring.x[i].tolist(),
                    "lat": int(spring.lattice[i]),
                    "frac": float(spring.frac[i]),
                    "speed": 0.0,
                    "blend": float(loco.blend[i]),
                    "turn": 0.0,
                    "ring": ring.ring[i].tolist(),
                    "newest": int(ring.newest[i]),
                    "count": int(ring.count[i]),
                    "spacing": float(ring.spacing[i]),
                    "pect": float(loco.fins.pectoral_phase[i]),
                    "dors": float(loco.fins.dorsal_phase[i]),
                }
            )

    def update(self, pos: np.ndarray, vel: np.ndarray, fwd: np.ndarray, dt: float) -> list:
        """Advance every fish, one after the other; returns the joints per fish."""
        return [
            self._one(f, pos[i].tolist(), vel[i].tolist(), fwd[i].tolist(), dt)
            for i, f in enumerate(self.fish)
        ]

    def _one(self, f: dict, pos: Vec, vel: Vec, fwd: Vec, dt: float) -> list[Vec]:
        p = self.p
        up = [0.0, 1.0, 0.0]
        alpha = 1.0 - math.exp(-dt / p.speed_smoothing)
        f["speed"] += alpha * (math.sqrt(_dot(vel, vel)) - f["speed"])
        u = f["speed"] / f["L"]
        freq = min(p.strouhal * (u + p.half_amplitude_speed) / p.tail_amplitude, p.max_frequency)
        half = 0.5 * p.tail_amplitude * u / (u + p.half_amplitude_speed) * f["L"]
        z = self._spring(f, 2 * math.pi * freq * dt, half * self.drive_scale)
        span = p.turn_blend_end - p.turn_blend_start
        drop = min(max((math.degrees(f["turn"]) - p.turn_blend_start) / span, 0.0), 1.0)
        target = p.blend / 100.0 * (1.0 - drop * (1.0 - p.turn_blend_min / 100.0))
        f["blend"] += (1.0 - math.exp(-dt / 0.25)) * (target - f["blend"])
        offsets = [zi * (f["blend"] * (1.0 / (1.0 - p.stiffness))) for zi in z]
        path = self._push_and_path(f, pos)
        if p.smoothing:
            path = self._subdivide(path)
        tangents, sides = self._frames(path, fwd, up)
        joints, tail_section = self._bend(f, path, sides, offsets, fwd)
        f["turn"] = math.acos(min(max(_dot(tangents[0], tangents[tail_section]), -1.0), 1.0))
        raw_tail = tail_section // 2 if p.smoothing else tail_section
        f["count"] = min(max(raw_tail + 2 + 4 - 1, 1), f["count"])
        joints = self._stiffen(joints, f["bones"])
        for j in range(len(joints) - 1):  # segment frames, as the renderer gets them
            fw = _unit(_sub(joints[j], joints[j + 1]), [1.0, 0.0, 0.0])
            side = _unit(_cross(fw, up), [0.0, 0.0, 1.0])
            _cross(side, fw)
        self._fins(f, u, self.phase(f) - len(z) * self.stage_lag, dt)
        return joints

    def phase(self, f: dict) -> float:
        return (f["lat"] + f["frac"]) * self.h0

    def _spring(self, f: dict, dtheta: float, drive: float) -> Vec:
        total = f["frac"] + dtheta / self.h0
        steps = math.floor(total)
        f["frac"] = total - steps
        for _ in range(steps):
            f["x"] = self._step(f["x"], drive * self.levels[f["lat"]])
            f["lat"] = (f["lat"] + 1) % self.lattice_n
        ahead = self._step(f["x"], drive * self.levels[f["lat"]])
        s = len(f["bones"])
        return [f["x"][i] + f["frac"] * (ahead[i] - f["x"][i]) for i in range(s)]

    def _step(self, x: Vec, u: float) -> Vec:
        return [
            sum(r[c] * x[c] for c in range(len(x))) + g * u
            for r, g in zip(self.phi, self.gamma, strict=True)
        ]

    def _push_and_path(self, f: dict, head: Vec) -> list[Vec]:
        ring, cap = f["ring"], len(f["ring"])
        last = ring[f["newest"]]
        delta = _sub(head, last)
        dist = math.sqrt(_dot(delta, delta))
        wanted = math.floor(dist / f["spacing"])
        inserts = min(wanted, cap)
        for m in range(1, inserts + 1):
            t = (m + wanted - inserts) * f["spacing"] / dist
            ring[(f["newest"] + m) % cap] = [last[i] + t * delta[i] for i in range(3)]
        f["newest"] = (f["newest"] + inserts) % cap
        f["count"] = min(f["count"] + inserts, cap)
        return [head] + [ring[(f["newest"] - k) % cap] for k in range(f["count"])]

    @staticmethod
    def _subdivide(path: list[Vec]) -> list[Vec]:
        out = [path[0]]
        for k in range(len(path) - 1):
            a, b = path[k], path[k + 1]
            out.append([0.5 * (a[i] + b[i]) for i in range(3)])
            if k + 2 < len(path):
                c = path[k + 2]
                out.append([0.125 * (a[i] + c[i]) + 0.75 * b[i] for i in range(3)])
        out.append(path[-1])
        return out

    @staticmethod
    def _frames(path: list[Vec], fwd: Vec, up: Vec) -> tuple[list[Vec], list[Vec]]:
        n = len(path)
        tangents, sides = [], []
        for k in range(n):
            a = path[k - 1] if k > 0 else path[0]
            b = path[k + 1] if k + 1 < n else path[k]
            if k == n - 1:
                a = path[k - 1]
            t = _unit(_sub(a, b), fwd)
            tangents.append(t)
            sides.append(_unit(_cross(t, up), _unit(_cross(t, [1.0, 0, 0]), [0, 0, 1.0])))
        return tangents, sides

    def _bend(
        self, f: dict, path: list[Vec], sides: list[Vec], offsets: Vec, fwd: Vec
    ) -> tuple[list[Vec], int]:
        joints = [path[0]]
        direction = [-fwd[0], -fwd[1], -fwd[2]]
        last = len(path) - 1
        k = 0
        for j, length in enumerate(f["bones"]):
            c, z = joints[j], offsets[j]
            skip, w = self.windows[j]
            start = k + skip
            rel = []
            for s in range(w + 1):
                v = min(start + s, last)
                q, n = path[v], sides[v]
                rel.append([q[i] + z * n[i] - c[i] for i in range(3)])
            e = next((s for s in range(w) if _dot(rel[s + 1], rel[s + 1]) >= length * length), None)
            exhausted = e is None and start + w > last
            e = w - 1 if e is None else e
            a, seg = rel[e], _sub(rel[e + 1], rel[e])
            qa, qb = _dot(seg, seg), _dot(a, seg)
            disc = qb * qb - qa * (_dot(a, a) - length * length)
            t = (math.sqrt(max(disc, 0.0)) - qb) / max(qa, 1e-12) if qa > 1e-12 else 1.0
            t = min(max(t, 0.0), 1.0)
            if not exhausted:
                direction = _unit([a[i] + t * seg[i] for i in range(3)], direction)
                k = min(start + e, max(last - 1, 0))
            joints.append([c[i] + length * direction[i] for i in range(3)])
        return joints, k

    def _stiffen(self, joints: list[Vec], bones: Vec) -> list[Vec]:
        keep = 1.0 - self.p.stiffness
        dirs = [
            [(joints[j + 1][i] - joints[j][i]) / bones[j] for i in range(3)]
            for j in range(len(bones))
        ]
        out = [joints[0], joints[1]]
        parent = dirs[0]
        for j in range(1, len(bones)):
            a, b = dirs[j - 1], dirs[j]
            cos = min(max(_dot(a, b), -1.0), 1.0)
            perp = [b[i] - cos * a[i] for i in range(3)]
            angle = math.atan2(math.sqrt(_dot(perp, perp)), cos) * keep
            d = _dot(perp, parent)
            e = [perp[i] - d * parent[i] for i in range(3)]
            ne = max(math.sqrt(_dot(e, e)), 1e-12)
            new = [math.cos(angle) * parent[i] + math.sin(angle) * e[i] / ne for i in range(3)]
            nn = math.sqrt(_dot(new, new))
            parent = [v / nn for v in new]
            out.append([out[-1][i] + bones[j] * parent[i] for i in range(3)])
        return out

    def _fins(self, f: dict, u: float, tail_phase: float, dt: float) -> Vec:
        fp, s = self.fp, min(max(u / self.fp.cruise_speed, 0.0), 1.0)

        def lerp(pair: tuple[float, float]) -> float:
            return pair[0] + (pair[1] - pair[0]) * s

        f["pect"] = (f["pect"] + 2 * math.pi * lerp(fp.pectoral_rate) * dt) % (2 * math.pi)
        f["dors"] = (f["dors"] + 2 * math.pi * lerp(fp.dorsal_rate) * dt) % (2 * math.pi)
        rad = math.pi / 180
        mean, amp = lerp(fp.pectoral_angle) * rad, lerp(fp.pectoral_amplitude) * rad
        return [
            max(mean + amp * math.sin(f["pect"]), 0.0),
            max(mean + amp * math.sin(f["pect"] + fp.pectoral_phase * rad), 0.0),
            lerp(fp.dorsal_amplitude) * rad * math.sin(f["dors"]),
            lerp(fp.caudal_amplitude) * rad * math.sin(tail_phase - fp.caudal_lag * rad),
        ]


class SwimInputs:
    """Per-frame sim-like inputs: fish cruising on circles of varied radius and speed."""

    def __init__(self, n: int, seed: int = 0) -> None:
        rng = np.random.default_rng(seed)
        self.length = rng.uniform(0.02, 0.12, n)
        self.speed = rng.uniform(0.5, 4.0, n) * self.length
        self.yaw_rate = rng.normal(0.0, 1.5, n)
        self.yaw = rng.uniform(0, 2 * math.pi, n)
        self.pos = rng.uniform(-0.5, 0.5, (n, 3))

    def forward(self) -> np.ndarray:
        return np.stack([np.cos(self.yaw), np.zeros_like(self.yaw), np.sin(self.yaw)], axis=1)

    def step(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        self.yaw = self.yaw + self.yaw_rate * DT
        fwd = self.forward()
        vel = fwd * self.speed[:, None]
        self.pos = self.pos + vel * DT
        return self.pos, vel, fwd


def make_pair(
    n: int, seed: int = 0, smoothing: bool = True, reference: bool = False
) -> tuple[Any, SwimInputs]:
    """A Locomotion (or the numpy reference) of ``n`` default 7-segment fish and its swim."""
    swim = SwimInputs(n, seed)
    cls = ReferenceLocomotion if reference else Locomotion
    loco = cls(
        SpineParams(smoothing=smoothing),
        FinParams(),
        np.random.default_rng(seed),
        swim.length,
        swim.pos,
        swim.forward(),
    )
    return loco, swim


def _settled(n: int, smoothing: bool, reference: bool = False) -> tuple[Any, SwimInputs]:
    loco, swim = make_pair(n, smoothing=smoothing, reference=reference)
    for _ in range(30):  # settle the gait and the paths
        loco.update(*swim.step(), DT)
    return loco, swim


@dataclass
class FrameTimes:
    """Wall and CPU seconds per frame (medians over the repeats, from the same samples)
    and the share of the wall time the process spent on a CPU (all repeats together)."""

    wall: float
    cpu: float
    on_cpu: float
    preempted: int  # involuntary context switches during the timed frames


def _preemptions() -> int:
    """Involuntary context switches of this process so far (0 where unknown)."""
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_nivcsw) if resource else 0


def frame_times(loco: Any, swim: SwimInputs, repeats: int, number: int) -> FrameTimes:
    """Time ``number`` frames, ``repeats`` times: only ``loco.update``. The swim's inputs
    for a repeat are made before its clock starts (they are numpy work of the bench, not
    of the animation). Each repeat reads the wall and the CPU clock together, so the two
    figures describe the same frames; a wall figure above the CPU figure is time the
    process waited for a CPU (other processes on the machine, or the host), which
    ``on_cpu`` and ``preempted`` show."""
    loco.update(*swim.step(), DT)  # warm-up
    walls, cpus = [], []
    before = _preemptions()
    for _ in range(repeats):
        inputs = [swim.step() for _ in range(number)]
        wall, cpu = time.perf_counter(), time.process_time()
        for pos, vel, fwd in inputs:
            loco.update(pos, vel, fwd, DT)
        cpus.append((time.process_time() - cpu) / number)
        walls.append((time.perf_counter() - wall) / number)
    preempted = _preemptions() - before
    return FrameTimes(
        statistics.median(walls),
        statistics.median(cpus),
        sum(cpus) / max(sum(walls), 1e-12),
        int(preempted),
    )


@benchmark("anim.update")
def bench_update(ctx: BenchContext) -> Iterator[Record]:
    """µs per fish of one animation frame, compiled vs the per-fish Python loop.

    Default species settings (spline smoothing on); ``anim.update.unsmoothed`` repeats
    500 fish with smoothing off (half the path vertices); ``anim.update.numpy`` is the
    previous vectorised numpy version on the same swim, with the compiled one as ratio.
    Only the frame is timed, not the making of its inputs (:func:`frame_times`). At 500
    fish the ``.cpu`` figure is the CPU time of the same frames as the wall figure, and
    ``.on_cpu`` the share of their wall time the process ran: where it is well below
    100 % the machine was busy and the wall figure counts the wait.
    """
    cases = [(50, True), (500, True), (5000, True), (500, False)]
    repeats = 5 if ctx.quick else 9
    for n, smoothing in cases:
        loco, swim = _settled(n, smoothing)
        ours = frame_times(loco, swim, repeats, 10 if ctx.quick else 30)
        m = min(n, BASELINE_FISH // (4 if ctx.quick else 1))
        base_loco, base_swim = make_pair(m, smoothing=smoothing, reference=True)
        scalar = ScalarLocomotion(base_loco)
        for _ in range(5):
            scalar.update(*base_swim.step(), DT)
        base = frame_times(scalar, base_swim, 3 if ctx.quick else 5, 1).wall
        us, base_us = ours.wall / n * 1e6, base / m * 1e6
        name = f"anim.update.{n}_fish" if smoothing else f"anim.update.unsmoothed.{n}_fish"
        yield Record(
            name,
            us,
            "us/fish",
            baseline="python loop",
            baseline_value=base_us,
            ratio=base_us / us,
            goal="<= 3 us/fish" if n == 500 else None,
        )
        if n == 500:
            yield Record(f"{name}.cpu", ours.cpu / n * 1e6, "us/fish")
            yield Record(
                f"{name}.on_cpu",
                100.0 * ours.on_cpu,
                f"% of wall ({ours.preempted} preemptions)",
            )
        if smoothing and n in (50, 500):
            ref_loco, ref_swim = _settled(n, smoothing, reference=True)
            ref = frame_times(ref_loco, ref_swim, ctx.repeats, 3 if ctx.quick else 10).wall
            yield Record(
                f"anim.update.numpy.{n}_fish",
                ref / n * 1e6,
                "us/fish",
                baseline="compiled",
                baseline_value=us,
                ratio=us / (ref / n * 1e6),
            )


@benchmark("anim.skin")
def bench_skin(ctx: BenchContext) -> Iterator[Record]:
    """µs per fish of CPU skinning (tetra mesh, high detail, fins moving): the compiled
    kernel of ``FishBatch.skin`` vs the previous numpy matrix form (``spine_stack`` +
    ``skin_into``, one BLAS product per group, one BLAS thread) on the same poses."""
    from btstudio.render.blas import blas_threads
    from btstudio.render.fish_mesh import build_rest_mesh
    from btstudio.render.fish_shape import PLANS
    from btstudio.render.skinning import FishBatch, SkinMatrices, skin_into, spine_stack

    mesh = build_rest_mesh(PLANS["tetra"])
    for n in (50, 500):
        loco, swim = _settled(n, True)
        pose = loco.update(*swim.step(), DT)
        f = pose.fins
        angles = np.stack([f.pectoral_left, f.pectoral_right, f.dorsal, f.caudal], axis=1)
        frames = (pose.forward, pose.side, pose.up)
        batch = FishBatch([mesh], [(0, np.arange(n), pose.joints.shape[1])])
        mats = SkinMatrices.build(mesh, pose.joints.shape[1])
        out_pos = np.empty((mesh.vertex_count, n * 3), np.float32)
        out_norm = np.empty_like(out_pos)

        def kernel(
            b: FishBatch = batch,
            j: np.ndarray = pose.joints,
            fr: tuple[np.ndarray, np.ndarray, np.ndarray] = frames,
            a: np.ndarray = angles,
        ) -> None:
            b.skin([j], [fr], [a])

        def matrix_form(
            j: np.ndarray = pose.joints,
            fr: tuple[np.ndarray, np.ndarray, np.ndarray] = frames,
            a: np.ndarray = angles,
            m: SkinMatrices = mats,
            out: tuple[np.ndarray, np.ndarray] = (out_pos, out_norm),
        ) -> None:
            x_pos, x_norm = spine_stack(j, fr)
            skin_into(m, x_pos, x_norm, a, out[0], out[1])

        with blas_threads(1):
            ours = ctx.median_seconds(kernel, number=3 if ctx.quick else 10)
            base = ctx.median_seconds(matrix_form, number=3 if ctx.quick else 10)
        yield Record(
            f"anim.skin.{n}_fish",
            ours / n * 1e6,
            "us/fish",
            baseline="numpy matrix form",
            baseline_value=base / n * 1e6,
            ratio=base / ours,
        )
