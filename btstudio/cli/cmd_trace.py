"""``btstudio trace TREE [--ticks N] [--dt S] [--seed K]``: a world-free dry run.

Runs the tree for one agent with no world (only built-in and Mock nodes act, other
leaves return FAILED) and prints one JSON object per tick (FORMATS.md §3). An invalid
file prints its located problems on stderr and exits 1; bad options exit 2.
"""

from __future__ import annotations

import argparse
import math
import sys

from btstudio.bt import BuildError
from btstudio.bt.trace import trace_lines
from btstudio.cli.errors import CliError
from btstudio.doc.tree_file import load_expanded_tree
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import LoadError


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", metavar="TREE", help="a tree file (trees/*.yaml)")
    parser.add_argument("--ticks", type=_non_negative_int, default=10, help="ticks to run (10)")
    parser.add_argument("--dt", type=_positive_float, default=0.1, help="seconds per tick (0.1)")
    parser.add_argument("--seed", type=_non_negative_int, default=0, help="random seed (0)")


def run(args: argparse.Namespace) -> int:
    registry = make_registry()
    try:
        tree = load_expanded_tree(args.tree, registry)
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    try:
        lines = list(trace_lines(tree.root, registry, args.ticks, args.dt, args.seed))
    except BuildError as exc:
        raise CliError([f"{args.tree}: {p}" for p in exc.problems], 1) from None
    out = sys.stdout
    for line in lines:
        out.write(line + "\n")
    out.flush()
    return 0
