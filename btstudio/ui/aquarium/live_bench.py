"""The studio aquarium's live figure: the real widget at 1280×720 (run under Xvfb).

``python -m btstudio.ui.aquarium.live_bench --speed 1 --overlays all --seconds 10``
prints one JSON line: frames per second presented (swapped onto the screen, as the
readout counts them) and the achieved simulation rate
(simulated seconds of the steps completed per wall second), 50 fish, the simulation on
its worker thread, overlays on the selected fish. And where the processor went, by CPU
time (wall times on a shared machine say more about the other processes): the GUI
thread's per frame presented, the simulation thread's per step, and the rest of the
process (the software rasteriser's threads, Qt's) per frame.

``--studio`` runs the session as the studio does: with the step debugger attached (the
debugger dock's :class:`~btstudio.engine.session_debugger.SessionDebugger`, its
timelines as long as the dock keeps) and the time machine recording (the time-travel
panel's :class:`~btstudio.engine.time_machine.TimeMachine`), both set up on the
simulation thread as the studio does. The docks' own poll timers are not part of it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from btstudio.engine.session import Session
    from btstudio.engine.time_machine import TimeMachine


def attach_as_the_studio(session: Session) -> TimeMachine:
    """What the studio's docks attach to the aquarium's session: the debugger dock's
    step debugger (:mod:`btstudio.ui.debugger.dock`) and the time-travel panel's
    always-on recording (:mod:`btstudio.ui.timetravel.controller`)."""
    from btstudio.engine.session_debugger import SessionDebugger
    from btstudio.engine.time_machine import TimeMachine
    from btstudio.ui.debugger.dock import TIMELINE_TICKS

    SessionDebugger.attach(session, TIMELINE_TICKS * 5)  # as DebuggerDock attaches it
    return TimeMachine(session)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fish", type=int, default=50)
    parser.add_argument("--speed", type=float, default=1.0)
    parser.add_argument("--overlays", choices=("off", "all"), default="all")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument(
        "--studio",
        action="store_true",
        help="attach the step debugger and the time machine as the studio does",
    )
    args = parser.parse_args(argv)
    from PySide6.QtCore import QEventLoop, QTimer
    from PySide6.QtGui import QGuiApplication
    from PySide6.QtWidgets import QApplication

    from btstudio.render.overlay_data import OVERLAYS
    from btstudio.ui.aquarium.panel import AquariumPanel
    from btstudio.ui.aquarium.session_source import SessionSource

    app = QApplication.instance() or QApplication(sys.argv)
    source = SessionSource.from_files(seed=1, fish_count=args.fish)
    panel = AquariumPanel(source, threaded=True)
    view = panel.view
    if not hasattr(view, "presented"):  # the offscreen image view: no frames to count
        sys.stderr.write(
            f"live_bench: needs the OpenGL window (a display, e.g. xvfb-run), got the"
            f" {type(view).__name__} of platform '{QGuiApplication.platformName()}'\n"
        )
        return 1
    machines: list[TimeMachine] = []  # the studio's time machine, once attached
    if args.studio:
        view.run_on_source(lambda: machines.append(attach_as_the_studio(source.session)))
    view.setFixedSize(1280, 720)
    view.select(0)
    if args.overlays == "all":
        for name in OVERLAYS:
            view.set_overlay(name, True)
    view.set_speed(args.speed)
    panel.show()

    def run_for(seconds: float) -> None:
        loop = QEventLoop()
        QTimer.singleShot(int(seconds * 1000), loop.quit)
        loop.exec()

    run_for(3.0)  # warm-up: compile caches, first frames
    sys.stderr.write("measuring\n")  # profilers attach from here (py-spy --pid)
    sys.stderr.flush()
    worker = view.loop._thread
    sim_clock = time.pthread_getcpuclockid(worker.ident) if worker and worker.ident else None

    def sim_cpu() -> float:
        return time.clock_gettime(sim_clock) if sim_clock is not None else 0.0

    shown, ticks, t0 = view.presented, source.tick, time.perf_counter()
    cpu0, gui0, sim0 = time.process_time(), time.thread_time(), sim_cpu()
    run_for(args.seconds)
    wall = time.perf_counter() - t0
    cpu, gui, sim = time.process_time() - cpu0, time.thread_time() - gui0, sim_cpu() - sim0
    shown, ticks = view.presented - shown, source.tick - ticks
    view.stop_simulation()
    result = {
        "fish": args.fish,
        "speed": args.speed,
        "overlays": args.overlays,
        "studio": args.studio,
        "debugger": source.session.debugger is not None,
        "snapshots": len(machines[0].branch.snapshots) if machines else 0,
        "fps": shown / wall,
        "realtime": ticks * source.dt / wall,
        "readout": view.readout(),
        "error": repr(view.loop.error),
        "step_ms": view.loop.stats().step_ms,
        "geometry_ms": 1000 * view.last_split[1],
        "gl_ms": 1000 * view.last_split[2],
        "gui_cpu_ms_per_frame": 1000 * gui / max(shown, 1),
        "sim_cpu_ms_per_step": 1000 * sim / max(ticks, 1),
        "raster_cpu_ms_per_frame": 1000 * (cpu - gui - sim) / max(shown, 1),
        "cpu_per_wall_s": cpu / wall,
    }
    panel.close()
    del app
    sys.stdout.write(json.dumps(result) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
