"""Frame-rate measurement of the aquarium view's loop on headless EGL (run as a subprocess).

``python -m btstudio.ui.aquarium.frame_bench --fish N --overlays off|all`` prints one JSON
object: frames per second of the view's real loop at 1280×720 (fixed-step simulation at
real-time speed with the view's per-frame step budget, geometry, GL with ``glFinish``),
the share of frame time in simulation / geometry / GL, and the same frames drawn the naive
way (one draw call per fish) as the baseline. It runs in its own process because PyOpenGL
fixes its platform (EGL here) at first import.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import statistics
import sys
import time

from btstudio.ui.gl.platform import use_egl

use_egl()

from OpenGL import GL as gl  # noqa: E402

from btstudio.render.blas import blas_threads  # noqa: E402
from btstudio.render.camera import preset  # noqa: E402
from btstudio.render.overlay_data import OVERLAYS  # noqa: E402
from btstudio.render.overlays import OverlaySelection  # noqa: E402
from btstudio.ui.aquarium.offscreen import OffscreenRenderer  # noqa: E402
from btstudio.ui.aquarium.session_source import SessionSource  # noqa: E402
from btstudio.ui.aquarium.sim_loop import SimLoop  # noqa: E402


def _per_fish_draw(renderer: OffscreenRenderer) -> None:
    """Baseline: draw the fish batch with one glDrawElements per fish (what batching avoids)."""
    batch = renderer.builder.batch
    if batch is None:
        return
    buf = renderer.renderer.fish
    gl.glBindVertexArray(buf.vao)
    offset = 0
    for (_, fish, _, _), per in zip(batch.groups, batch.indices_per_fish, strict=True):
        for _ in range(len(fish)):
            gl.glDrawElements(gl.GL_TRIANGLES, per, gl.GL_UNSIGNED_INT, ctypes.c_void_p(4 * offset))
            offset += per
    gl.glBindVertexArray(0)


def measure(fish: int, overlays: bool, frames: int, samples: int) -> dict[str, float]:
    live = SessionSource.from_files(seed=1, fish_count=fish)
    renderer = OffscreenRenderer(1280, 720, samples)
    renderer.renderer.gradient = False  # as the view does on software OpenGL
    renderer.renderer.line_width = 1.0
    camera = preset("three_quarter", live.tank_size)
    selection = OverlaySelection(frozenset(OVERLAYS), "all") if overlays else None
    loop = SimLoop(live)
    loop.selection, loop.selected = selection, 0
    start = time.perf_counter()
    split: dict[str, list[float]] = {
        k: [] for k in ("sim", "geometry", "gl", "frame", "baseline_gl")
    }
    with blas_threads(1):
        for i in range(frames + 2):
            t0 = time.perf_counter()
            loop.iterate()  # the view's mode without a worker thread: one iteration per paint
            t1 = time.perf_counter()
            newest = loop.latest()[1]
            assert newest is not None
            frame = newest.frame
            geometry = renderer.builder.build(frame, selection)
            t2 = time.perf_counter()
            renderer.renderer.render(geometry, camera, 1280, 720, renderer.context.framebuffer.fbo)
            gl.glFinish()
            t3 = time.perf_counter()
            renderer.renderer.render(geometry, camera, 1280, 720, renderer.context.framebuffer.fbo)
            _per_fish_draw(renderer)  # same frame again plus per-fish fish draws
            gl.glFinish()
            t4 = time.perf_counter()
            if i >= 2:  # warm-up frames excluded
                split["sim"].append(t1 - t0)
                split["geometry"].append(t2 - t1)
                split["gl"].append(t3 - t2)
                split["frame"].append(t3 - t0)
                split["baseline_gl"].append(t4 - t3 - (t3 - t2))
    renderer.close()
    med = {k: statistics.median(v) for k, v in split.items()}
    total = sum(split["frame"])
    per_fish_gl = med["gl"] + max(med["baseline_gl"], 0.0)
    return {
        "fish": fish,
        "overlays": overlays,
        "fps": 1.0 / med["frame"],
        "frame_ms": 1000 * med["frame"],
        "sim_share": sum(split["sim"]) / total,
        "geometry_share": sum(split["geometry"]) / total,
        "gl_share": sum(split["gl"]) / total,
        "render_fps": 1.0 / (med["geometry"] + med["gl"]),
        # best frame: what the machine does when other processes leave it alone
        "best_fps": 1.0 / min(split["frame"]),
        "best_gl_ms": 1000 * min(split["gl"]),
        "gl_ms": 1000 * med["gl"],
        "per_fish_gl_ms": 1000 * per_fish_gl,
        "realtime_ratio": loop.steps * live.dt / max(time.perf_counter() - start, 1e-9),
    }


def measure_threaded(fish: int, overlays: bool, frames: int, samples: int) -> dict[str, float]:
    """The studio's mode: the simulation on its worker thread, frames drawn as fast as they can."""
    live = SessionSource.from_files(seed=1, fish_count=fish)
    renderer = OffscreenRenderer(1280, 720, samples)
    renderer.renderer.gradient = False
    renderer.renderer.line_width = 1.0
    camera = preset("three_quarter", live.tank_size)
    selection = OverlaySelection(frozenset(OVERLAYS), "all") if overlays else None
    sim = SimLoop(live)
    sim.selection, sim.selected = selection, 0
    sim.start()
    sim.wait_for(lambda: sim.steps > 0, timeout=600)
    start, steps0 = time.perf_counter(), sim.steps
    times, frames_seen = [], set()
    with blas_threads(1):
        for i in range(frames + 2):
            t0 = time.perf_counter()
            newest = sim.latest()[1]
            assert newest is not None
            frame, serial = newest.frame, newest.serial
            if serial not in frames_seen:  # as the view: geometry only for a new state
                geometry = renderer.builder.build(frame, selection, newest.overlays)
            frames_seen.add(serial)
            renderer.renderer.render(geometry, camera, 1280, 720, renderer.context.framebuffer.fbo)
            gl.glFinish()
            if i >= 2:
                times.append(time.perf_counter() - t0)
    sim.stop()
    renderer.close()
    if sim.error is not None:
        raise sim.error
    return {
        "fish": fish,
        "overlays": overlays,
        "fps": 1.0 / statistics.median(times),
        "sim_step_ms": sim.stats().step_ms,
        "realtime_ratio": (sim.steps - steps0) * live.dt / max(time.perf_counter() - start, 1e-9),
        "fresh_frames": len(frames_seen) / (frames + 2),
        "sim_frames_per_s": len(frames_seen)
        / max(sum(times) * (frames + 2) / max(len(times), 1), 1e-9),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fish", type=int, default=50)
    parser.add_argument("--overlays", choices=("off", "all"), default="off")
    parser.add_argument("--frames", type=int, default=12)
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--threaded", action="store_true", help="simulation on its own thread")
    args = parser.parse_args(argv)
    fn = measure_threaded if args.threaded else measure
    result = fn(args.fish, args.overlays == "all", args.frames, args.samples)
    sys.stdout.write(json.dumps(result) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
