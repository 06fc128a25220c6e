"""Running the simulation on a worker thread so the editor never waits for it (Qt-free).

The thread owns the source (the engine session): it runs fixed steps at the rate
the :class:`SimClock` asks for (wall time × speed), applies the user's tool actions
between steps, and after each batch of steps publishes a complete, consistent
:class:`~btstudio.render.frame.FrameInput` for the view to draw. The view only ever reads
the latest published frame, so a slow step (trees, steering, animation of many fish)
lowers the simulation's real-time ratio but never the editor's responsiveness, and the
run stays deterministic: events are applied at step boundaries and recorded with their
tick, exactly as in the synchronous mode.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from btstudio.engine.aquarium_source import AquariumSource
from btstudio.render.blas import blas_threads
from btstudio.render.frame import FrameInput
from btstudio.render.overlays import OverlaySelection
from btstudio.ui.aquarium.clock import SimClock

STEP_BUDGET_S = 0.05  # longest run of steps before a fresh frame is published
IDLE_SLEEP_S = 0.004


class SimThread:
    """The worker; ``request`` queues a call on the source (food, tap, one step)."""

    def __init__(self, source: AquariumSource, clock: SimClock) -> None:
        self.source = source
        self.clock = clock
        self.selection: OverlaySelection | None = None
        self.selected: int | None = None
        self._lock = threading.Lock()
        self._calls: list[Callable[[], None]] = []
        self._frame: FrameInput | None = None
        self._frame_serial = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="aquarium-sim", daemon=True)
        self.step_seconds = 0.0  # wall time of the last step (for the fps readout)
        self.error: BaseException | None = None

    def start(self) -> None:
        self._publish()
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)

    @property
    def running(self) -> bool:
        return self._thread.is_alive()

    def request(self, call: Callable[[], None]) -> None:
        with self._lock:
            self._calls.append(call)

    def latest(self) -> tuple[FrameInput | None, int]:
        """The newest published frame and its serial number (grows with each publish)."""
        with self._lock:
            return self._frame, self._frame_serial

    def _publish(self) -> None:
        frame = self.source.frame(self.selection, self.selected)
        with self._lock:
            self._frame = frame
            self._frame_serial += 1

    def _run(self) -> None:
        last = time.perf_counter()
        try:
            with blas_threads(1):
                while not self._stop.is_set():
                    with self._lock:
                        calls, self._calls = self._calls, []
                    for call in calls:
                        call()
                    now = time.perf_counter()
                    steps = self.clock.steps_for(now - last)
                    if self.source.paused:  # a debugger holds the run
                        steps = 0
                        self.clock.drop_backlog()
                    last = now
                    debug = self.selection is not None and bool(self.selection.enabled)
                    for _ in range(steps):
                        t0 = time.perf_counter()
                        self.source.step(debug=debug)
                        self.step_seconds = time.perf_counter() - t0
                        if time.perf_counter() - now > STEP_BUDGET_S:
                            self.clock.drop_backlog()
                            break
                    if steps or calls:
                        self._publish()
                    else:
                        time.sleep(IDLE_SLEEP_S)
        except BaseException as exc:  # noqa: BLE001 - reported by the view, never silent
            self.error = exc
