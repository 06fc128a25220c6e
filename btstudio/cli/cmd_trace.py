"""``btstudio trace TREE [--ticks N] [--dt S] [--seed K]``: a world-free dry run.

Runs the tree for one agent with no world (only built-in and Mock nodes act, other
leaves return FAILED) and prints one JSON object per tick (FORMATS.md §3), each line as
it is made (a long trace streams; nothing is held until the end). An invalid file prints
its located problems on stderr and exits 1; options outside their documented limits
(``trace_ticks``, ``trace_dt``, ``seed`` in :mod:`btstudio.yamlio.limits`) exit 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable

from btstudio.bt import BuildError
from btstudio.bt.trace import trace_lines
from btstudio.cli.errors import CliError
from btstudio.doc.tree_file import load_expanded_tree
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import LoadError, limits


def _whole(item: limits.Limit) -> Callable[[str], int]:
    """An option type: a whole number inside the documented limit ``item``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        message = item.problem(value, "")
        if message is not None:
            raise argparse.ArgumentTypeError(message.lstrip())
        return value

    return parse


def _seconds(text: str) -> float:
    """``--dt``: a finite number of seconds inside ``trace_dt``."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    message = limits.TRACE_DT.problem(value, "")
    if message is not None:
        raise argparse.ArgumentTypeError(message.lstrip())
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", metavar="TREE", help="a tree file (trees/*.yaml)")
    parser.add_argument(
        "--ticks", type=_whole(limits.TRACE_TICKS), default=10, help="ticks to run (10)"
    )
    parser.add_argument("--dt", type=_seconds, default=0.1, help="seconds per tick (0.1)")
    parser.add_argument("--seed", type=_whole(limits.SEED), default=0, help="random seed (0)")


def run(args: argparse.Namespace) -> int:
    registry = make_registry()
    try:
        tree = load_expanded_tree(args.tree, registry)
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    lines = trace_lines(tree.root, registry, args.ticks, args.dt, args.seed)
    try:
        first = next(lines, None)  # the tree is built here: a BuildError comes first
    except BuildError as exc:
        raise CliError([f"{args.tree}: {p}" for p in exc.problems], 1) from None
    out = sys.stdout
    try:
        if first is not None:
            out.write(first + "\n")
        for line in lines:
            out.write(line + "\n")
        out.flush()
    except BrokenPipeError:  # ``btstudio trace T --ticks 1000000 | head``: the reader left
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, out.fileno())
    return 0
