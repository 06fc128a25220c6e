"""``btstudio test [SCENARIO|FOLDER...]``: run designers' behaviour scenarios over seeds.

Every scenario × seed is one job (``--workers K`` local processes, default the machine's
cores; ``--scheduler tcp://HOST:PORT`` a Dask cluster instead). One line per
expectation with the worst seed's value; exit 1 when any expectation fails or a run
fails, 2 on usage errors. ``--junit OUT`` writes JUnit XML; ``--record-failures DIR``
re-runs each failing seed with a recording and saves it with the failure's tick.
Without paths, the shipped scenarios (``resources/scenarios``) run.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

from btstudio.cli.errors import CliError
from btstudio.yamlio import LoadError

MAX_WORKERS = 256


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="*", metavar="SCENARIO|FOLDER", help="scenario files")
    add_run_options(parser)
    parser.add_argument("--junit", default=None, metavar="OUT", help="write JUnit XML here")
    parser.add_argument(
        "--record-failures",
        default=None,
        metavar="DIR",
        help="save a recording of every failing run in DIR",
    )


def add_run_options(parser: argparse.ArgumentParser) -> None:
    """``--seeds``, ``--workers`` and ``--scheduler`` (``btstudio test`` and ``sweep``)."""
    parser.add_argument(
        "--seeds",
        type=int,
        default=None,
        metavar="N",
        help="run seeds 0..N-1 instead of the scenarios' own",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="K",
        help="local worker processes (default: the machine's cores)",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on a Dask distributed cluster (tcp://HOST:PORT)",
    )


def check_run_options(args: argparse.Namespace) -> None:
    """Usage errors (exit 2) of the options :func:`add_run_options` adds."""
    if args.seeds is not None and not 1 <= args.seeds <= 10_000:
        raise CliError("btstudio: usage error: --seeds must be 1 .. 10000", 2)
    if args.workers is not None and not 1 <= args.workers <= MAX_WORKERS:
        raise CliError(f"btstudio: usage error: --workers must be 1 .. {MAX_WORKERS}", 2)
    if args.scheduler is not None and args.workers is not None:
        raise CliError("btstudio: usage error: give --workers or --scheduler, not both", 2)


def scenario_files(paths: list[str]) -> list[Path]:
    """The scenario files named by ``paths`` (folders: their ``*.yaml``, sorted)."""
    from btstudio.scenario.shipped import SCENARIOS_DIR

    found: list[Path] = []
    for text in paths or [str(SCENARIOS_DIR)]:
        path = Path(text)
        if path.is_dir():
            files = sorted(path.glob("*.yaml"))
            if not files:
                raise CliError(f"btstudio test: no .yaml scenario files in '{text}'", 1)
            found.extend(files)
        elif path.exists():
            found.append(path)
        else:
            raise CliError(f"btstudio test: '{text}' does not exist", 1)
    return found


def progress_bar(enabled: bool) -> Callable[[int, int], None]:
    """A progress bar on stderr, at most once a second (a line per update off a TTY)."""
    state = {"last": -1.0, "start": time.perf_counter()}

    def show(done: int, total: int) -> None:
        if not enabled:
            return
        now = time.perf_counter()
        if done < total and now - state["last"] < 1.0:
            return
        state["last"] = now
        width = 30
        filled = int(width * done / total)
        bar = "#" * filled + "-" * (width - filled)
        end = "\n" if done == total or not sys.stderr.isatty() else ""
        sys.stderr.write(f"\r[{bar}] {done}/{total} runs, {now - state['start']:.0f} s{end}")
        sys.stderr.flush()

    return show


def run(args: argparse.Namespace) -> int:
    from btstudio.scenario.suite import run_suite

    check_run_options(args)
    files = scenario_files(args.paths)
    try:
        outcome = run_suite(
            files,
            seeds=args.seeds,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=progress_bar(True),
            record_failures=args.record_failures,
        )
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    except (RuntimeError, OSError) as exc:
        raise CliError(f"btstudio test: {exc}", 1) from None
    for line in outcome.lines():
        print(line)
    if args.junit:
        from btstudio.scenario.results import write_junit

        try:
            write_junit(args.junit, outcome.groups)
        except OSError as exc:
            raise CliError(
                f"btstudio test: cannot write '{args.junit}': {exc.strerror}", 1
            ) from None
    return 0 if outcome.ok else 1
