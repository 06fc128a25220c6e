"""Benchmarks of the aquarium view (records ``ui.aquarium.*``).

* ``ui.aquarium.fps.<N>.<off|all>`` — frames per second of the studio's view at 1280×720
  on this machine's OpenGL (headless EGL; the same renderer the widget uses), N fish,
  overlays off or all on for all fish, the simulation (trees, steering, animation) on its
  worker thread at real-time speed; ``.sim_updates`` = new simulation states shown per
  second, ``.realtime`` = simulated seconds per wall second.
* ``….single_thread`` — the same with simulation and drawing in one thread (the view's
  other mode): fps, the share of frame time in simulation / geometry / GL, render-only
  fps, GL ms. Baseline: the same frames with the fish drawn by one draw call per fish
  instead of one per batch.
* ``ui.aquarium.live.<x1.all|x16.off>`` — the studio's real aquarium widget at 1280×720
  under Xvfb (llvmpipe), 50 fish, the simulation on its worker thread: frames painted per
  second and the achieved simulation rate (simulated seconds of completed steps per wall
  second), at ×1 with every overlay on the selected fish and at ×16 with overlays off
  (:mod:`btstudio.ui.aquarium.live_bench`; skipped without ``xvfb-run``); ``.cpu.*``
  = where the processor went, by CPU time: the GUI thread per frame, the rasteriser's
  threads (and Qt's) per frame, the simulation thread per step.
* ``ui.aquarium.live.studio.<x1.all|x16.off>`` — the same with the session set up as the
  studio runs it: the step debugger attached and the time machine recording (what a
  designer meets; the bare records above measure the aquarium widget alone).
* ``ui.aquarium.skin_us_per_fish.<N>`` — skinning all fish in one batch vs a per-fish
  loop of the same maths (baseline).

The GL part runs in a subprocess (:mod:`btstudio.ui.aquarium.frame_bench`) because
PyOpenGL fixes its platform at first import.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator

import numpy as np

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.render.blas import blas_threads
from btstudio.render.fish_mesh import build_rest_mesh
from btstudio.render.fish_shape import PLANS
from btstudio.render.skinning import FishBatch, skin


def _frame_bench(fish: int, overlays: str, frames: int, threaded: bool) -> dict[str, float] | None:
    cmd = [
        sys.executable,
        "-m",
        "btstudio.ui.aquarium.frame_bench",
        "--fish",
        str(fish),
        "--overlays",
        overlays,
        "--frames",
        str(frames),
        "--samples",
        "0",
    ]
    if threaded:
        cmd.append("--threaded")
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    if result.returncode != 0:
        sys.stderr.write(f"ui.aquarium: frame bench failed: {result.stderr.strip()[-400:]}\n")
        return None
    return json.loads(result.stdout.strip().splitlines()[-1])


@benchmark("ui.aquarium.fps")
def bench_fps(ctx: BenchContext) -> Iterator[Record]:
    sizes = (50, 200) if ctx.quick else (50, 200, 1000)
    for fish in sizes:
        for overlays in ("off", "all"):
            frames = 4 if ctx.quick or fish >= 1000 else 10
            name = f"ui.aquarium.fps.{fish}.{overlays}"
            goal = ">= 30 fps" if fish == 50 and overlays == "all" else None
            t = _frame_bench(fish, overlays, 3 * frames, threaded=True)
            if t is not None:  # the studio's mode: simulation on its own thread
                yield Record(name, t["fps"], "fps", goal=goal)
                yield Record(f"{name}.sim_updates", t["sim_frames_per_s"], "states/s")
                yield Record(f"{name}.sim_step_ms", t["sim_step_ms"], "ms")
                yield Record(f"{name}.realtime", t["realtime_ratio"], "sim s / wall s")
            r = _frame_bench(fish, overlays, frames, threaded=False)
            if r is None:
                continue
            single = f"{name}.single_thread"
            baseline_fps = 1000.0 / (r["frame_ms"] - r["gl_ms"] + r["per_fish_gl_ms"])
            yield Record(
                single, r["fps"], "fps", "per-fish draws", baseline_fps, r["fps"] / baseline_fps
            )
            yield Record(f"{single}.render_only", r["render_fps"], "fps")
            yield Record(f"{single}.gl_ms", r["gl_ms"], "ms")
            for part in ("sim", "geometry", "gl"):
                yield Record(f"{single}.share.{part}", 100.0 * r[f"{part}_share"], "% of frame")


def _live_bench(
    speed: float, overlays: str, seconds: float, studio: bool = False
) -> dict[str, float] | None:
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        sys.stderr.write("ui.aquarium.live: no xvfb-run, skipped\n")
        return None
    cmd = [xvfb, "-a", "-s", "-screen 0 1600x1000x24", sys.executable, "-m"]
    cmd += ["btstudio.ui.aquarium.live_bench", "--speed", str(speed), "--overlays", overlays]
    cmd += ["--seconds", str(seconds), *(["--studio"] if studio else [])]
    # the real window on Xvfb: not the offscreen platform the in-process UI benches set
    env = {**os.environ, "QT_QPA_PLATFORM": "xcb"}
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    if result.returncode != 0:
        sys.stderr.write(f"ui.aquarium.live: failed: {result.stderr.strip()[-400:]}\n")
        return None
    return json.loads(result.stdout.strip().splitlines()[-1])


@benchmark("ui.aquarium.live")
def bench_live(ctx: BenchContext) -> Iterator[Record]:
    seconds = 4.0 if ctx.quick else 10.0
    runs = [
        (studio, speed, overlays, fps_goal, rate_goal)
        for studio in (False, True)
        for speed, overlays, fps_goal, rate_goal in ((1.0, "all", 30, 0.98), (16.0, "off", 20, 15))
    ]
    for studio, speed, overlays, fps_goal, rate_goal in runs:
        name = f"ui.aquarium.live.{'studio.' if studio else ''}x{speed:g}.{overlays}"
        r = _live_bench(speed, overlays, seconds, studio)
        if r is None:
            continue
        yield Record(f"{name}.fps", r["fps"], "fps", goal=f">= {fps_goal} fps")
        yield Record(f"{name}.realtime", r["realtime"], "sim s / wall s", goal=f">= {rate_goal}")
        yield Record(f"{name}.step_ms", r["step_ms"], "ms")
        yield Record(f"{name}.gl_ms", r["gl_ms"], "ms")
        yield Record(f"{name}.cpu.gui_per_frame", r["gui_cpu_ms_per_frame"], "ms")
        yield Record(f"{name}.cpu.raster_per_frame", r["raster_cpu_ms_per_frame"], "ms")
        yield Record(f"{name}.cpu.sim_per_step", r["sim_cpu_ms_per_step"], "ms")


def _joints(n: int, joints: int = 8) -> np.ndarray:
    rng = np.random.default_rng(0)
    base = rng.uniform(0.1, 0.4, (n, 1, 3))
    s = np.linspace(0, 0.04, joints)[None, :, None]
    wave = 0.004 * np.sin(np.linspace(0, 3, joints))[None, :, None] * np.array([0, 0, 1.0])
    return base - s * np.array([1.0, 0, 0]) + wave


@benchmark("ui.aquarium.skin")
def bench_skin(ctx: BenchContext) -> Iterator[Record]:
    mesh = build_rest_mesh(PLANS["tetra"])
    for n in (50, 1000) if ctx.quick else (50, 200, 1000):
        joints = _joints(n)
        batch = FishBatch([mesh], [(0, np.arange(n), joints.shape[1])])
        angles = np.zeros((n, 4))

        def batched(b: FishBatch = batch, j: np.ndarray = joints, a: np.ndarray = angles) -> None:
            b.skin([j], [None], [a])

        def per_fish(j: np.ndarray = joints, a: np.ndarray = angles) -> None:
            for i in range(len(j)):
                skin(mesh, j[i : i + 1], None, a[i : i + 1])

        with blas_threads(1):
            ours = ctx.median_seconds(batched)
            base = ctx.median_seconds(per_fish, repeats=3)
        yield Record(
            f"ui.aquarium.skin_us_per_fish.{n}",
            1e6 * ours / n,
            "us/fish",
            "per-fish loop",
            1e6 * base / n,
            base / ours,
        )
