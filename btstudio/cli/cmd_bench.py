"""``btstudio bench``: the benchmark suite (see :mod:`btstudio.bench.harness`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from btstudio.bench.harness import run_suite
from btstudio.cli.errors import CliError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--only", metavar="PATTERN", help="run benchmarks whose name matches")
    parser.add_argument("--quick", action="store_true", help="short runs (fewer repeats, sizes)")
    parser.add_argument("--json", metavar="FILE", help="also write the records as JSON")


def run(args: argparse.Namespace) -> int:
    if args.json:  # refuse an unwritable target now, not after minutes of benchmarks
        target = Path(args.json)
        if target.is_dir() or not target.parent.is_dir():
            what = "is a folder" if target.is_dir() else "its folder does not exist"
            raise CliError(f"btstudio bench: cannot write '{args.json}': {what}", 1)
    return run_suite(only=args.only, quick=args.quick, json_path=args.json)
