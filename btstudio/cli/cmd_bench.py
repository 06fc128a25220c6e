"""``btstudio bench``: the benchmark suite (see :mod:`btstudio.bench.harness`)."""

from __future__ import annotations

import argparse

from btstudio.bench.harness import run_suite


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--only", metavar="PATTERN", help="run benchmarks whose name matches")
    parser.add_argument("--quick", action="store_true", help="short runs (fewer repeats, sizes)")
    parser.add_argument("--json", metavar="FILE", help="also write the records as JSON")


def run(args: argparse.Namespace) -> int:
    return run_suite(only=args.only, quick=args.quick, json_path=args.json)
