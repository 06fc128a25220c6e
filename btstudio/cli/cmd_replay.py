"""``btstudio replay REC``: re-run a recording and print the report its run printed.

``REC`` is a ``.btrec`` file written by ``btstudio sim --record OUT`` (or the studio's
File > Save Recording). The session is rebuilt from the file texts stored in the
recording, the recorded user events and hot reloads are applied at their ticks, and the
report is the one ``btstudio sim`` printed when it recorded - identical except the
timing fields (``wall_s``, ``ticks_per_s``, ``us_per_fish_tick``). ``--until T`` stops
after ``T`` simulated seconds: its ``state_hash`` equals that of a fresh ``btstudio sim``
with the same inputs and ``--seconds T``. ``--json OUT`` also writes the report.

A whole replay (no ``--until``) that ends in another state than the recorded
``state_hash`` prints its report and then one line saying so, and exits 1: the file was
changed by hand, or this btstudio simulates differently from the one that recorded it.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from btstudio.cli.errors import CliError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("recording", metavar="REC", help="a recording (.btrec)")
    parser.add_argument(
        "--until", type=float, default=None, metavar="T", help="stop after T simulated seconds"
    )
    parser.add_argument("--json", metavar="OUT", default=None, help="also write the report")


def record_run(args: argparse.Namespace, session: Any) -> dict[str, Any]:
    """``btstudio sim --record OUT``: run ``session`` through a recorder and save it."""
    from btstudio.engine.replay import Recorder, read_sources
    from btstudio.engine.sim_report import run_session_report
    from btstudio.yamlio import LoadError

    try:
        sources = read_sources(args.aquarium, args.species or None, None, args.tree)
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    recorder = Recorder(session, sources)
    report = run_session_report(session, args.seconds, step=recorder.step)
    try:
        recorder.recording(seconds=args.seconds).save(args.record)
    except OSError as exc:
        raise CliError(f"btstudio sim: cannot write '{args.record}': {exc.strerror}", 1) from None
    return report


def run(args: argparse.Namespace) -> int:
    from btstudio.cli.cmd_sim import _emit
    from btstudio.engine.recording import load_recording
    from btstudio.engine.replay import Replayer, session_from_recording
    from btstudio.engine.sim_report import run_session_report
    from btstudio.yamlio import LoadError

    if args.until is not None and not 0 <= args.until < math.inf:
        raise CliError("btstudio: usage error: --until must be a finite number >= 0", 2)
    try:
        rec = load_recording(args.recording, with_snapshots=False)
        session = session_from_recording(rec, args.recording)
        replayer = Replayer(session, rec, args.recording)
    except LoadError as exc:
        raise CliError(exc.lines()[:1], 1) from None
    seconds = rec.duration if args.until is None else args.until
    report = run_session_report(session, seconds, step=replayer.step)
    code = _emit(report, args.json)
    if args.until is None and rec.state_hash is not None and report["state_hash"] != rec.state_hash:
        raise CliError(
            f"{args.recording}: the replay diverged from the recording: tick {session.tick}"
            f" ends in state {str(report['state_hash'])[:12]}, recorded {rec.state_hash[:12]}",
            1,
        )
    return code
