"""The studio's simulation loop: fixed steps at the chosen speed, states for the view (Qt-free).

:class:`SimLoop` owns the :class:`~btstudio.engine.aquarium_source.AquariumSource`. Each
iteration it applies the queued controls and tools (between steps, so runs stay
deterministic), runs the fixed steps that wall time × speed asks for, and publishes the
completed state (a :class:`Published` frame with its own copies of the arrays). The view
draws the newest published state at its own rate, interpolating from the one before
(:mod:`.interpolate`), so neither waits for the other. With ``start()`` the loop runs on a
worker thread (the studio); without, the view calls :meth:`iterate` from its paint.

A state is published when the view has taken the one before (:meth:`latest`), or when
that one is older than ``STALE_S``: a view drawing 20 frames per second costs 20 copies
per second, not one per batch of steps. The overlay lines of a state are built here, with
the state, for the selection it was published with (:attr:`Published.overlays`): the
view draws them and builds nothing (at ×1 the simulation thread has the time to spare;
the view's frame is what must be short).

Speeds: ×0.25 … ×16, or ``None`` = as fast as possible. The readout (:meth:`stats`) is
*measured*: simulated seconds of the steps actually completed per wall second over the
last second. When the simulation cannot keep up, the backlog beyond a quarter of a
second is dropped and counted, and ``behind`` says so — never a silent slowdown.
:meth:`skip_ahead` runs N simulated seconds as fast as possible without publishing, then
the view resumes at exactly that time.

Sharing the GIL with the view: the trees run in Python, so while a step runs the GUI
thread gets the GIL back after each of its OpenGL calls only when the step lets go of it
(a nogil kernel, or the interpreter's switch interval, 5 ms by default). A frame of ~50
GL calls could wait that long for each. So the view marks its frames
(:meth:`SimLoop.gui_frame`): the worker starts no new step while a frame is being drawn
(at most ``GUI_WAIT_S``, so a stuck GUI never stalls the run), and runs with a 1 ms
switch interval. While the simulation runs flat out it waits at most
``SATURATED_WAIT_S``: most of a frame's time goes to GL calls that run without the GIL
(llvmpipe's vertex stage, clears); at ×16 under load the worker waited ~20 % of its time
for them; with the short wait it ran ~35 % more steps (five A/B pairs, load 8-9), at the
same frame rate. The drawing itself (llvmpipe's threads, the swap) needs no GIL and
overlaps the next steps.
"""

from __future__ import annotations

import copy
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace

import numpy as np

from btstudio.engine.aquarium_source import AquariumSource
from btstudio.render.blas import blas_threads
from btstudio.render.frame import FishFrame, FishGroup, FrameInput
from btstudio.render.line_geometry import LineSet
from btstudio.render.overlays import OverlaySelection, build_overlays

PUBLISH_S = 1.0 / 60.0  # longest run of steps before a fresh state is published
MAX_LAG_S = 0.25  # wall seconds of backlog kept before it is dropped (and reported)
WINDOW_S = 1.0  # the readout's measuring window
IDLE_S = 0.004  # longest wait between two looks at the controls
SPEEDS: tuple[float | None, ...] = (0.25, 1.0, 4.0, 16.0, None)  # None: as fast as possible
GUI_WAIT_S = 0.05  # longest a step waits for the view to finish drawing a frame
SATURATED_WAIT_S = 0.004  # ... while the simulation runs flat out (the view draws less)
SWITCH_S = 0.001  # the interpreter's switch interval while the worker runs
STALE_S = 0.1  # a state not taken by the view is replaced after this long anyway

OverlayLines = tuple[LineSet, list[tuple[np.ndarray, str, tuple[float, float, float]]]]


@dataclass(frozen=True)
class Published:
    """A completed simulation state for the view."""

    frame: FrameInput
    tick: int
    wall: float  # when it was published (the loop's clock)
    interval: float  # wall seconds to interpolate into it from the previous state (0: snap)
    serial: int
    selection: OverlaySelection | None = None  # the overlays it was published with
    overlays: OverlayLines | None = None  # their lines and labels (built with the state)


@dataclass(frozen=True)
class LoopStats:
    """The measured readout (see the module docstring)."""

    rate: float  # simulated seconds per wall second, steps actually completed
    steps: int  # steps completed since the start
    window_steps: int  # steps completed in the measuring window
    window_wall: float  # its wall seconds
    behind: bool  # the requested speed was not reached (backlog dropped)
    dropped_s: float  # simulated seconds dropped since the start
    step_ms: float  # mean wall time of one step in the window
    playing: bool
    speed: float | None
    skipping: float | None  # progress 0..1 of a skip ahead, None when not skipping

    def text(self) -> str:
        """``0.98× real time`` (+ ``falling behind ×16`` / ``paused`` / ``skipping 40 %``)."""
        if self.skipping is not None:
            return f"skipping ahead {100 * self.skipping:.0f} %"
        head = f"{self.rate:.2f}× real time"
        if not self.playing:
            return head + " · paused"
        if self.behind:
            asked = "as fast as possible" if self.speed is None else f"×{self.speed:g}"
            return head + f" · cannot keep up with {asked}"
        return head


def own_frame(frame: FrameInput) -> FrameInput:
    """A copy whose arrays the simulation will not change later (poses may be views into
    buffers the next step overwrites)."""
    groups = [
        FishGroup(
            g.species,
            g.fish.copy(),
            g.joints.copy(),
            None
            if g.frames is None
            else (g.frames[0].copy(), g.frames[1].copy(), g.frames[2].copy()),
            None if g.fin_angles is None else g.fin_angles.copy(),
        )
        for g in frame.fish.groups
    ]
    overlays = copy.deepcopy(frame.overlays) if frame.overlays is not None else None
    return replace(frame, fish=FishFrame(groups), food=frame.food.copy(), overlays=overlays)


class SimLoop:
    """Fixed-rate stepping of a source with measured speed (see the module docstring)."""

    def __init__(
        self, source: AquariumSource, clock: Callable[[], float] = time.perf_counter
    ) -> None:
        self.source = source
        self.clock = clock
        self.selection: OverlaySelection | None = None  # overlays of the published frames
        self.selected: int | None = None
        self.playing = True
        self.speed: float | None = 1.0
        self.error: BaseException | None = None
        self.steps = 0
        self.dropped_s = 0.0
        self._lock = threading.RLock()  # wait_for predicates may read latest()
        self._changed = threading.Condition(self._lock)
        self._calls: list[Callable[[], object]] = []
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._gui_idle = threading.Event()  # cleared while the view draws a frame
        self._gui_idle.set()
        self._switch: float | None = None  # the switch interval before start()
        self.gui_waits = 0  # steps that waited for a frame (tests count them)
        self._debt = 0.0  # simulated seconds owed to the requested speed
        self._last: float | None = None
        self._samples: deque[tuple[float, int, float]] = deque()  # (wall, steps, step wall)
        self._step_wall = 0.0
        self._behind_until = -1.0
        self._skip: tuple[int, int] | None = None  # (first tick, target tick)
        self._prev: Published | None = None
        self._latest: Published | None = None
        self._taken = True  # the view has read the latest state (so publish the next)
        self._serial = 0
        self.publishes = 0  # states published (tests count them)
        self._publish(0.0)

    # -- thread -------------------------------------------------------------------------
    def start(self) -> None:
        """Run the loop on its own thread from now on."""
        if self._thread is None:
            self._switch = sys.getswitchinterval()
            sys.setswitchinterval(min(self._switch, SWITCH_S))
            self._thread = threading.Thread(target=self._run, name="aquarium-sim", daemon=True)
            self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._wake.set()
        self._gui_idle.set()
        if self._thread is not None and self._thread.is_alive():
            self._thread.join(timeout=10.0)
        if self._switch is not None:
            sys.setswitchinterval(self._switch)
            self._switch = None

    @contextmanager
    def gui_frame(self) -> Iterator[None]:
        """Mark the view drawing a frame: the worker starts no step until it is done."""
        self._gui_idle.clear()
        try:
            yield
        finally:
            self._gui_idle.set()

    @property
    def saturated(self) -> bool:
        """Whether the simulation runs flat out: as fast as possible, or behind the speed
        asked for (the view then draws fewer frames, to leave it the processor)."""
        return self.playing and (self.speed is None or self.clock() < self._behind_until)

    @property
    def threaded(self) -> bool:
        return self._thread is not None

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def _run(self) -> None:
        try:
            with blas_threads(1):
                while not self._stop.is_set():
                    wait = self.iterate()
                    if wait > 0:
                        self._wake.wait(wait)
                        self._wake.clear()
        except BaseException as exc:  # noqa: BLE001 - reported by the view, never silent
            self.error = exc

    # -- controls (any thread) ------------------------------------------------------------
    def request(self, call: Callable[[], object]) -> None:
        """Run ``call`` on the source between two steps (now, without a thread)."""
        with self._lock:
            self._calls.append(call)
        self._wake.set()
        if not self.threaded:
            self.flush()

    def set_playing(self, on: bool) -> None:
        self.request(lambda: self._set_playing(on))

    def set_speed(self, speed: float | None) -> None:
        self.request(lambda: self._set_speed(speed))

    def step_once(self) -> None:
        """One step (meant for while paused); the view snaps to it."""
        self.request(self._step_once)

    def skip_ahead(self, seconds: float) -> None:
        """Run ``seconds`` of simulated time as fast as possible, then resume the view."""
        self.request(lambda: self._start_skip(seconds))

    def set_time_of_day(self, hour: float) -> None:
        self.request(lambda: self.source.set_time_of_day(hour))

    def republish(self) -> None:
        """Publish the current state again (e.g. with other overlays)."""
        self.request(lambda: None)

    # -- what the view reads (any thread) ------------------------------------------------
    def latest(self) -> tuple[Published | None, Published | None]:
        """(the state before, the newest state); marks the newest one taken."""
        with self._lock:
            self._taken = True
            return self._prev, self._latest

    @property
    def serial(self) -> int:
        """The newest published state's serial (a peek: it does not mark it taken)."""
        return self._serial

    def wait_for(self, predicate: Callable[[], bool], timeout: float = 10.0) -> bool:
        """Block the caller until ``predicate()`` holds after a publish (tests, tools)."""
        deadline = time.monotonic() + timeout
        with self._changed:
            while not predicate():
                left = deadline - time.monotonic()
                if left <= 0 or not self._changed.wait(left):
                    return predicate()
        return True

    def stats(self) -> LoopStats:
        with self._lock:
            samples = list(self._samples)
            skip = self._skip
        now = samples[-1][0] if samples else 0.0
        dt = self.source.dt
        if len(samples) >= 2:
            wall = samples[-1][0] - samples[0][0]
            steps = samples[-1][1] - samples[0][1]
            spent = sum(s[2] for s in samples[1:])
        else:
            wall, steps, spent = 0.0, 0, 0.0
        rate = steps * dt / wall if wall > 0 else 0.0
        progress = None
        if skip is not None:
            first, target = skip
            progress = (self.source.tick - first) / max(target - first, 1)
        return LoopStats(
            rate=rate,
            steps=self.steps,
            window_steps=steps,
            window_wall=wall,
            behind=self.playing and now < self._behind_until,
            dropped_s=self.dropped_s,
            step_ms=1000.0 * spent / steps if steps else 0.0,
            playing=self.playing,
            speed=self.speed,
            skipping=progress,
        )

    # -- one iteration (the worker's thread, or the view's without one) --------------------
    def flush(self) -> None:
        """Apply the queued calls now and publish (no steps are due here); without a
        worker thread this is what a control does at once."""
        if self._apply_calls():
            self._publish(0.0)

    def _apply_calls(self) -> bool:
        with self._lock:
            calls, self._calls = self._calls, []
        for call in calls:
            call()
        return bool(calls)

    def iterate(self) -> float:
        """Apply queued calls, run the due steps, publish; returns how long to wait."""
        snap = self._apply_calls()
        if self._skip is not None:
            self._run_skip()
            return 0.0
        now = self.clock()
        wall = 0.0 if self._last is None else max(0.0, now - self._last)
        self._last = now
        dt = self.source.dt
        ran = 0
        if self.playing and not self.source.paused:
            if self.speed is None:  # as fast as possible: one publish interval of steps
                ran = self._steps_until(now + PUBLISH_S, None)
            else:
                self._debt += wall * self.speed
                lag = max(MAX_LAG_S * self.speed, 2 * dt)
                if self._debt > lag:  # cannot keep up: drop the backlog, and say so
                    self.dropped_s += self._debt - lag
                    self._debt = lag
                    self._behind_until = now + WINDOW_S
                due = int(self._debt / dt + 1e-9)
                ran = self._steps_until(now + PUBLISH_S, due)
                self._debt -= ran * dt
        else:
            self._debt = 0.0
        if snap or (ran and self._wanted()):
            self._publish(0.0 if snap and not ran else self.clock() - self._published_at())
        self._sample()
        if self.playing and self.speed is not None and not ran:
            return min(IDLE_S, max(0.0, (dt - self._debt) / self.speed))
        return 0.0 if ran else IDLE_S

    def _steps_until(self, deadline: float, due: int | None) -> int:
        debug = self.selection is not None and bool(self.selection.enabled)
        ran = 0
        worker = self._thread is not None and threading.current_thread() is self._thread
        while due is None or ran < due:
            if worker and not self._gui_idle.is_set():  # the view is drawing: let it
                self.gui_waits += 1
                self._gui_idle.wait(SATURATED_WAIT_S if self.saturated else GUI_WAIT_S)
            t0 = self.clock()
            self.source.step(debug=debug)
            t1 = self.clock()
            ran += 1
            self.steps += 1
            self._step_wall += t1 - t0
            if t1 >= deadline or self.source.paused:
                if due is not None and ran < due:  # steps owed but no time left this frame
                    self._behind_until = max(self._behind_until, t1 + WINDOW_S)
                break
        return ran

    def _sample(self) -> None:
        now = self.clock()
        with self._lock:
            self._samples.append((now, self.steps, self._step_wall))
            self._step_wall = 0.0
            while len(self._samples) > 2 and now - self._samples[1][0] >= WINDOW_S:
                self._samples.popleft()

    def _published_at(self) -> float:
        return self._latest.wall if self._latest is not None else self.clock()

    def _wanted(self) -> bool:
        """Whether a new state is worth publishing: the view took the last one, or it is stale."""
        with self._lock:
            return self._taken or self.clock() - self._published_at() >= STALE_S

    def _publish(self, interval: float) -> None:
        selection = self.selection
        frame = own_frame(self.source.frame(selection, self.selected))
        overlays = None
        if selection is not None and selection.enabled:
            if self._thread is not None and threading.current_thread() is self._thread:
                self._gui_idle.wait(GUI_WAIT_S)  # as a step: not while the view draws
            overlays = build_overlays(frame, selection)
        published = Published(
            frame,
            self.source.tick,
            self.clock(),
            min(interval, MAX_LAG_S),
            self._serial + 1,
            selection,
            overlays,
        )
        with self._changed:
            self._serial += 1
            self.publishes += 1
            self._prev, self._latest = self._latest, published
            self._taken = False
            self._changed.notify_all()

    # -- controls, applied between steps -----------------------------------------------------
    def _set_playing(self, on: bool) -> None:
        self.playing = bool(on)
        self._debt = 0.0

    def _set_speed(self, speed: float | None) -> None:
        self.speed = None if speed is None else float(np.clip(speed, 0.05, 64.0))
        self._debt = 0.0
        self._behind_until = -1.0
        with self._lock:
            self._samples.clear()  # measure the new speed afresh

    def _step_once(self) -> None:
        if not self.source.paused:
            debug = self.selection is not None and bool(self.selection.enabled)
            self.source.step(debug=debug)
            self.steps += 1

    def _start_skip(self, seconds: float) -> None:
        ticks = int(round(max(0.0, float(seconds)) / self.source.dt))
        self._skip = (self.source.tick, self.source.tick + ticks)

    def _run_skip(self) -> None:
        """Steps towards the skip target for a while (controls stay responsive)."""
        assert self._skip is not None
        target = self._skip[1]
        deadline = self.clock() + 0.1
        while self.source.tick < target and not self.source.paused:
            self.source.step(debug=False)
            self.steps += 1
            if self.clock() >= deadline or self._stop.is_set():
                with self._changed:
                    self._changed.notify_all()  # progress for the readout
                return
        self._skip = None
        self._debt = 0.0
        self._last = self.clock()
        with self._lock:
            self._samples.clear()  # the skip is not the view's speed
        self._publish(0.0)


__all__ = ["SPEEDS", "LoopStats", "OverlayLines", "Published", "SimLoop", "own_frame"]
