"""Time-travel benchmarks: rewind, recording overhead, replay speed, recording memory.

* ``engine.replay.rewind_10s.50`` - a :class:`~btstudio.engine.time_machine.TimeMachine`
  seek 10 s back from the head of a 20 s live run at 50 fish (community aquarium,
  animation on): restore the nearest snapshot, re-simulate to the tick - the worst
  case, 29 steps after a snapshot. Baseline: the same seek with a snapshot only at tick 0
  (re-simulating from the start).
* ``engine.replay.record_overhead.50`` - the live step with the time machine recording
  (snapshots, history) against the same step without; the value is the extra share.
* ``engine.replay.replay_60s`` - ``btstudio replay`` of a 60 s recording at 50 fish
  (headless, no animation) against ``btstudio sim`` of the same run.
* ``engine.replay.memory_per_min.50`` and ``engine.replay.memory_10min.50`` - what the
  live recording holds after one minute at 50 fish with animation (snapshots + history),
  and ten times that: what ten minutes would take without a bound (it grows linearly;
  past the machine's budget, 192 MB by default, the oldest snapshots go).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Iterator

from btstudio.bench.bench_fish import bench_session
from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.engine.replay import Recorder, Replayer, read_sources, session_from_recording
from btstudio.engine.session import Session
from btstudio.engine.sim_report import run_session_report
from btstudio.engine.time_machine import TimeMachine


def _live(
    fish: int, seconds: float, every: int = 30, extra: int = 0
) -> tuple[Session, TimeMachine]:
    session = bench_session(fish, settle=0)
    machine = TimeMachine(session, every=every)
    for _ in range(int(round(seconds / session.world.dt)) + extra):
        session.step(debug=True)
    return session, machine


@benchmark("engine.replay.rewind")
def bench_rewind(ctx: BenchContext) -> Iterator[Record]:
    # the worst case: the tick 10 s back is the last one before a snapshot
    session, machine = _live(50, 12.0 if ctx.quick else 20.0, extra=29)
    head = machine.branch.head
    back = int(round(10.0 / session.world.dt))

    def rewind_only() -> float:
        machine.seek(head)
        start = time.perf_counter()
        machine.seek(head - back)
        return time.perf_counter() - start

    samples = sorted(rewind_only() for _ in range(ctx.repeats))
    ours = samples[len(samples) // 2]
    kept = dict(machine.branch.snapshots)
    machine.branch.snapshots = {0: kept[0]}
    base_samples = sorted(rewind_only() for _ in range(3))
    machine.branch.snapshots = kept
    base = base_samples[len(base_samples) // 2]
    yield Record(
        "engine.replay.rewind_10s.50",
        ours,
        "s",
        "re-simulate from tick 0",
        base,
        base / ours,
        goal="<= 0.5 s",
    )


@benchmark("engine.replay.record_overhead")
def bench_record_overhead(ctx: BenchContext) -> Iterator[Record]:
    steps = 60 if ctx.quick else 120
    plain = bench_session(50)
    recorded = bench_session(50)
    machine = TimeMachine(recorded, every=30)

    def block(session: Session) -> float:
        start = time.perf_counter()
        for _ in range(steps):
            session.step(debug=True)
        return (time.perf_counter() - start) / steps

    block(plain)
    block(recorded)
    ours_s, base_s = [], []
    for _ in range(ctx.repeats):  # interleaved: both see the same machine load
        base_s.append(block(plain))
        ours_s.append(block(recorded))
    machine.close()
    base, ours = statistics.median(base_s), statistics.median(ours_s)
    yield Record(
        "engine.replay.record_overhead.50",
        (ours / base - 1.0) * 100.0,
        "% of a step",
        "step without recording (ms)",
        base * 1e3,
        base / ours,
        goal="<= 5 %",
    )


@benchmark("engine.replay.replay")
def bench_replay(ctx: BenchContext) -> Iterator[Record]:
    seconds = 10.0 if ctx.quick else 60.0
    recording_session = Session.from_files(fish_count=50)
    recorder = Recorder(recording_session, read_sources())
    run_session_report(recording_session, seconds, step=recorder.step)
    rec = recorder.recording(seconds)

    def sim() -> None:
        run_session_report(Session.from_files(fish_count=50), seconds)

    def replay() -> None:
        session = session_from_recording(rec)
        run_session_report(session, seconds, step=Replayer(session, rec).step)

    repeats = 3
    base = ctx.median_seconds(sim, repeats=repeats)
    ours = ctx.median_seconds(replay, repeats=repeats)
    yield Record(
        f"engine.replay.replay_{int(seconds)}s",
        ours,
        "s",
        "btstudio sim of the same run",
        base,
        base / ours,
        goal=">= 1x (as fast as sim)",
    )


@benchmark("engine.replay.memory")
def bench_memory(ctx: BenchContext) -> Iterator[Record]:
    seconds = 20.0 if ctx.quick else 60.0
    _session, machine = _live(50, seconds)
    per_minute = machine.nbytes / (seconds / 60.0) / 2**20
    yield Record("engine.replay.memory_per_min.50", per_minute, "MB/min")
    yield Record(
        "engine.replay.memory_10min.50",
        per_minute * 10.0,
        "MB (unbounded)",
        goal="the ring keeps <= 192 MB: the oldest minutes go",
    )
