"""The compiled tick: the composites' bookkeeping in one numba kernel, Python for the rest.

While nobody listens, a tick of a tree whose inner nodes are Sequences, PrioritySelectors
and resolved SubTrees is mostly bookkeeping: which agents reach which child, which stop
there, the RUNNING rows, the fields ``current``, ``running_child`` and ``planned_at``.
:func:`btstudio.bt.compiled_kernel.step` walks those three node types over the tree's
preorder tables (:class:`Program`, one per tree) with an explicit stack in buffers of
the runner's own (:class:`Interpreter`, one per :class:`AgentState`: a simulation thread
and the GUI thread tick different trees at once), and returns to Python only with a
request: tick a node's quiet closure (every node type it does not compile - decorators,
RandomSelector, Loop, Concurrent, plug-ins - with their children), call a plain leaf's
``update`` (a leaf without start or stop hooks: the kernel writes its rows), or abort a
child left running. A compiled node below a Python one enters the kernel again from its
quiet closure (``quiet.ACTIVE``), on top of the suspended walk.

The composites' fields are rows of two packed arrays (``intp`` and ``float64``) that
the per-node dicts of :attr:`AgentState.fields` hold as views, so the closures, the
snapshots and the kernel see the same numbers; whenever a dict no longer holds its view
(agents added or removed, a snapshot restored) the arrays are packed afresh.
The rules are those of :mod:`btstudio.bt.quiet`; ``tests/bt/test_bt_quiet.py`` ticks
the same populations through the generator tick, the quiet closures and this.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from btstudio.bt.agent_state import AgentState, IntArray
from btstudio.bt.composites import PrioritySelector, Sequence
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import LeafNode
from btstudio.bt.node import Node
from btstudio.bt.quiet import ACTIVE, compile_quiet, drain
from btstudio.bt.quiet_decorators import QuietFn
from btstudio.bt.status import StatusArray
from btstudio.bt.subtree_node import SubTree

# the kernel's layout (btstudio.bt.compiled_kernel; repeated here so that building a
# program does not import numba)
PY, PLAIN, SEQ, PRI, SUB = 0, 1, 2, 3, 4
W = 8
T_KIND, T_NK, T_KID0, T_ROWA, T_ROWB, T_RESUME = 0, 1, 2, 3, 4, 5
H, F = 8, 12
WK_SP, WK_TOP, WK_AR, WK_ST, WK_SIZE, WK_FRAMES = 0, 1, 2, 3, 4, 5
DONE, TICK, UPDATE, ABORT = 0, 1, 2, 3

UpdateFn = Callable[[TickContext, IntArray], StatusArray]


def kind_of(node: Node) -> int:
    """How the kernel treats ``node`` (exact built-in types only: a subclass may change
    the rules)."""
    kind = type(node)
    if kind is Sequence:
        return SEQ
    if kind is PrioritySelector:
        return PRI
    if kind is SubTree:
        return SUB
    if kind is LeafNode:
        assert isinstance(node, LeafNode)
        if not (node._has_start or node._has_stop or node.resets):
            return PLAIN
    return PY


class Program:
    """A tree's tables for the kernel and the Python ends of its requests (immutable,
    shared by every runner of the tree)."""

    def __init__(self, nodes: list[Node]) -> None:
        size = len(nodes)
        kinds = [kind_of(node) for node in nodes]
        self.compiled_root = bool(size) and kinds[0] >= SEQ
        kids_total = sum(len(node.children) for node in nodes)
        tab = np.zeros(size * W + kids_total, dtype=np.intp)
        every = np.zeros(size, dtype=np.float64)
        self.fns: list[Any] = [None] * size  # TICK: quiet closures; UPDATE: leaf updates
        self.packed: list[tuple[int, str, int, int]] = []  # node, field, 0 ints/1 floats, row
        rows = [0, 0]
        kid = size * W
        for node, kind in zip(nodes, kinds, strict=True):
            b = node.index * W
            tab[b + T_KIND] = kind
            tab[b + T_NK] = len(node.children)
            tab[b + T_KID0] = kid
            for child in node.children:
                tab[kid] = child.index
                kid += 1
            if kind == SEQ:
                tab[b + T_ROWA] = self._pack(node.index, "current", 0, rows)
            elif kind == PRI:
                assert isinstance(node, PrioritySelector)
                tab[b + T_ROWA] = self._pack(node.index, "running_child", 0, rows)
                tab[b + T_ROWB] = self._pack(node.index, "planned_at", 1, rows)
                tab[b + T_RESUME] = node.resume
                every[node.index] = node.every
            if kind >= SEQ:  # the Python ends of its children
                for child, child_kind in ((c, kinds[c.index]) for c in node.children):
                    if child_kind == PLAIN:
                        assert isinstance(child, LeafNode)
                        self.fns[child.index] = child._statuses
                    elif child_kind == PY:
                        self.fns[child.index] = compile_quiet(child)
        tab.flags.writeable = False
        every.flags.writeable = False
        self.tab, self.every = tab, every
        self.nodes = nodes
        self.rows = (rows[0], rows[1])
        self.depth = max((_depth(node) for node in nodes), default=0) + 1
        self.root_fn: QuietFn | None = (
            compile_quiet(nodes[0]) if size and not self.compiled_root else None
        )

    def _pack(self, index: int, name: str, which: int, rows: list[int]) -> int:
        row = rows[which]
        rows[which] += 1
        self.packed.append((index, name, which, row))
        return row


def _depth(node: Node) -> int:
    depth, parent = 0, node.parent
    while parent is not None:
        depth, parent = depth + 1, parent.parent
    return depth


class Interpreter:
    """One runner's buffers for the kernel: the packed fields and the work buffer
    (stack frames, agent lists, statuses)."""

    def __init__(self, program: Program, state: AgentState) -> None:
        from btstudio.bt.compiled_kernel import step

        self.step = step
        self.program = program
        self.state = state
        self.count = -1
        self.checks: list[tuple[int, str, np.ndarray]] = []
        self.ints = np.zeros((0, 0), dtype=np.intp)
        self.floats = np.zeros((0, 0), dtype=np.float64)
        self.work = np.zeros(0, dtype=np.intp)
        self.ar = self.st = 0

    def _ready(self) -> None:
        """Pack the fields again if a dict lost its view or the population changed."""
        state = self.state
        if state.count == self.count:
            fields = state.fields
            for index, name, view in self.checks:
                if fields[index][name] is not view:
                    break
            else:
                return
        self._repack()

    def _repack(self) -> None:
        state, program = self.state, self.program
        count = state.count
        ints = np.zeros((program.rows[0], count), dtype=np.intp)
        floats = np.zeros((program.rows[1], count), dtype=np.float64)
        checks = []
        for index, name, which, row in program.packed:
            target = ints if which == 0 else floats
            fields = state.fields[index]
            target[row] = fields[name]
            view = target[row]
            fields[name] = view
            checks.append((index, name, view))
        self.ints, self.floats, self.checks, self.count = ints, floats, checks, count
        # per frame level: 5 private lists and one child's agents (<= count each), plus
        # the agents of every entry (the root's and those re-entering below Python nodes)
        size = (program.depth + 1) * 7 * max(count, 1)
        frames = program.depth + 1
        work = np.zeros(H + frames * F + 2 * size, dtype=np.intp)
        self.ar, self.st = H + frames * F, H + frames * F + size
        work[WK_AR], work[WK_ST], work[WK_SIZE], work[WK_FRAMES] = self.ar, self.st, size, frames
        self.work = work

    def tick(self, ctx: TickContext, agents: IntArray) -> StatusArray:
        """The root's tick for ``agents`` (the runner's quiet tick)."""
        self._ready()
        work = self.work
        work[WK_SP] = work[WK_TOP] = 0  # (a tick that raised left its frames behind)
        previous = getattr(ACTIVE, "interp", None)
        ACTIVE.interp = self
        try:
            if self.program.root_fn is not None:
                return self.program.root_fn(ctx, agents)
            return self.run(ctx, 0, agents)
        finally:
            ACTIVE.interp = previous

    def run(self, ctx: TickContext, node: int, agents: IntArray) -> StatusArray:
        """Tick the compiled node ``node`` for ``agents`` in the kernel, answering its
        requests; on top of a suspended walk when entered from a Python node."""
        work, ar, st = self.work, self.ar, self.st
        top = int(work[WK_TOP])
        n = len(agents)
        if top + n > work[WK_SIZE]:
            raise RuntimeError("the compiled tick's buffers are too small")
        work[ar + top : ar + top + n] = agents
        step, program = self.step, self.program
        tab, every, ints, floats = program.tab, program.every, self.ints, self.floats
        fns = program.fns
        running, node_status, time = self.state.running, ctx.node_status, ctx.time
        request, c, o, m = step(tab, every, ints, floats, running, node_status, work, time, node, n)
        while request != DONE:
            sub = work[ar + o : ar + o + m]
            if request == TICK or request == UPDATE:
                work[st + o : st + o + m] = fns[c](ctx, sub)
            elif request == ABORT:
                drain(program.nodes[c].abort(ctx, sub))
            else:
                raise RuntimeError("the compiled tick's buffers are too small")
            request, c, o, m = step(
                tab, every, ints, floats, running, node_status, work, time, -1, 0
            )
        return work[st + o : st + o + m].copy()
