"""The studio aquarium's live figure: the real widget at 1280×720 (run under Xvfb).

``python -m btstudio.ui.aquarium.live_bench --speed 1 --overlays all --seconds 10``
prints one JSON line: frames per second presented (swapped onto the screen, as the
readout counts them) and the achieved simulation rate
(simulated seconds of the steps completed per wall second), 50 fish, the simulation on
its worker thread, overlays on the selected fish.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fish", type=int, default=50)
    parser.add_argument("--speed", type=float, default=1.0)
    parser.add_argument("--overlays", choices=("off", "all"), default="all")
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args(argv)
    from PySide6.QtCore import QEventLoop, QTimer
    from PySide6.QtWidgets import QApplication

    from btstudio.render.overlay_data import OVERLAYS
    from btstudio.ui.aquarium.panel import AquariumPanel
    from btstudio.ui.aquarium.session_source import SessionSource

    app = QApplication.instance() or QApplication(sys.argv)
    source = SessionSource.from_files(seed=1, fish_count=args.fish)
    panel = AquariumPanel(source, threaded=True)
    view = panel.view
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
    shown, ticks, t0 = view.presented, source.tick, time.perf_counter()
    run_for(args.seconds)
    wall = time.perf_counter() - t0
    shown, ticks = view.presented - shown, source.tick - ticks
    view.stop_simulation()
    result = {
        "fish": args.fish,
        "speed": args.speed,
        "overlays": args.overlays,
        "fps": shown / wall,
        "realtime": ticks * source.dt / wall,
        "readout": view.readout(),
        "error": repr(view.loop.error),
        "step_ms": view.loop.stats().step_ms,
        "geometry_ms": 1000 * view.last_split[1],
        "gl_ms": 1000 * view.last_split[2],
    }
    panel.close()
    del app
    sys.stdout.write(json.dumps(result) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
