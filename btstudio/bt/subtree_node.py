"""The runtime of ``SubTree`` (FORMATS.md §2.1): a leaf in the file, a decorator at run time.

The doc layer resolves each ``SubTree`` node's file and gives the node the referenced
file's root as its only child (ids prefixed ``<subtree id>/``); at run time the node is
visited first, returns its child's status and is aborted with it, exactly like a
transparent decorator. A ``SubTree`` node that reaches :meth:`Tree.build` without its
child was not resolved, and building it fails with a message that says so.
"""

from __future__ import annotations

import numpy as np

from btstudio.bt.agent_state import IntArray
from btstudio.bt.builtin import builtin
from btstudio.bt.context import TickContext
from btstudio.bt.decorators import Decorator
from btstudio.bt.node import Node, TickGen
from btstudio.registry import Arity, NodeKind, NodeSpec, ParamSpec, ParamType

#: How many children a resolved SubTree node has at run time (its file: none).
RUNTIME_ARITY = Arity(1, 1)

SUBTREE_SPEC = NodeSpec(
    "SubTree",
    NodeKind.ACTION,
    "Subtrees",
    "Runs the root of another tree file in its place.",
    "A leaf in the file, the referenced file's root at run time: it returns that root's "
    "status and is aborted with it. `file` is relative to the folder of the file that "
    "holds the node, with `/` separators. Inner nodes are known as `<this id>/<their id>`; "
    "every SubTree node is its own instance; the referenced file's steering profiles are "
    "available to the including tree (one name defined differently in two files is an "
    "error), and so is a cycle of files including each other.",
    (
        ParamSpec(
            "file",
            ParamType.STRING,
            "the tree file to run, relative to this file's folder (e.g. common/flee.yaml)",
        ),
    ),
    key_params=("file",),
    extra={"runtime_arity": RUNTIME_ARITY, "world_free": True},
)


@builtin(SUBTREE_SPEC)
class SubTree(Decorator):
    """The resolved SubTree node: transparent, its only child the referenced root."""

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        return (yield from self.child.tick(ctx, agents))

    def tick(self, ctx: TickContext, agents: IntArray) -> TickGen:
        """:meth:`Node.tick` without its starting logic (the node keeps no state and
        ignores ``starting``): the child's tick, then :meth:`Node.book`. While someone
        listens, the full :meth:`Node.tick` (its events)."""
        if ctx.listening:
            return (yield from Node.tick(self, ctx, agents))
        statuses = yield from self.child.tick(ctx, agents)
        self.book(ctx, agents, statuses)
        return statuses


def is_subtree(node: Node) -> bool:
    """Whether ``node`` is a resolved SubTree node."""
    return isinstance(node, SubTree)
