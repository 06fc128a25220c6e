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

import weakref
from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import AgentState, IntArray
from btstudio.bt.composites import PrioritySelector, RandomSelector, Sequence
from btstudio.bt.context import TickContext
from btstudio.bt.decorators import Cooldown
from btstudio.bt.leaves import LeafNode
from btstudio.bt.node import Node
from btstudio.bt.quiet import ACTIVE, compile_quiet, drain, everyone
from btstudio.bt.quiet_decorators import QuietFn
from btstudio.bt.status import StatusArray
from btstudio.bt.subtree_node import SubTree

if TYPE_CHECKING:
    from btstudio.bt.tree import Tree

# the kernel's layout (btstudio.bt.compiled_kernel; repeated here so that building a
# program does not import numba)
PY, PLAIN, HOOK, SEQ, PRI, SUB, COOL, RND = 0, 1, 2, 3, 4, 5, 6, 7
W = 8
T_KIND, T_NK, T_KID0, T_ROWA, T_ROWB, T_FLAG, T_FOFF = 0, 1, 2, 3, 4, 5, 6
H, F = 12, 12
WK_SP, WK_TOP, WK_AR, WK_ST, WK_SIZE, WK_FRAMES, WK_TIME, WK_SEED, WK_UIDS = range(9)
DONE, TICK, UPDATE, ABORT, HOOK_NONE, HOOK_ALL, HOOK_SOME = 0, 1, 2, 3, 4, 5, 6
_U64 = 0xFFFF_FFFF_FFFF_FFFF


def kind_of(node: Node) -> int:
    """How the kernel treats ``node`` (exact built-in types only: a subclass may change
    the rules)."""
    kind = type(node)
    if kind is LeafNode:
        assert isinstance(node, LeafNode)
        return HOOK if node._has_start or node._has_stop or node.resets else PLAIN
    return _KINDS.get(kind, PY)


_KINDS: dict[type, int] = {
    Sequence: SEQ,
    PrioritySelector: PRI,
    SubTree: SUB,
    Cooldown: COOL,
    RandomSelector: RND,
}


class Program:
    """A tree's tables for the kernel and the Python ends of its requests (immutable,
    shared by every runner of the tree)."""

    def __init__(self, nodes: list[Node]) -> None:
        size = len(nodes)
        kinds = [kind_of(node) for node in nodes]
        self.compiled_root = bool(size) and kinds[0] >= SEQ
        kids_total = sum(len(node.children) for node in nodes)
        tab = np.zeros(size * W + kids_total, dtype=np.intp)
        floats: list[float] = []
        # the Python ends of the requests, by node: TICK quiet closures, UPDATE leaf
        # updates, HOOK_* leaf nodes
        self.fns: list[Any] = [None] * size
        self.packed: list[tuple[int, str, int, int]] = []  # node, field, 0 ints/1 floats, row
        rows = [0, 0]
        kid = size * W
        for node, kind in zip(nodes, kinds, strict=True):
            b = node.index * W
            tab[b + T_KIND] = kind
            tab[b + T_NK] = len(node.children)
            tab[b + T_KID0] = kid
            tab[b + T_FOFF] = len(tab) + len(floats)
            for child in node.children:
                tab[kid] = child.index
                kid += 1
            if kind == SEQ:
                tab[b + T_ROWA] = self._pack(node.index, "current", 0, rows)
            elif kind == PRI:
                assert isinstance(node, PrioritySelector)
                tab[b + T_ROWA] = self._pack(node.index, "running_child", 0, rows)
                tab[b + T_ROWB] = self._pack(node.index, "planned_at", 1, rows)
                tab[b + T_FLAG] = node.resume
                floats.append(node.every)
            elif kind == COOL:
                assert isinstance(node, Cooldown)
                tab[b + T_ROWA] = self._pack(node.index, "ready_at", 1, rows)
                floats.append(node.period)
            elif kind == RND:
                assert isinstance(node, RandomSelector)
                tab[b + T_ROWA] = self._pack(node.index, "pick", 0, rows)
                tab[b + T_ROWB] = self._pack(node.index, "draws", 0, rows)
                floats.extend(node.cumulative.tolist())
            elif kind == HOOK:
                tab[b + T_FLAG] = node.resets or node.uses_starting
            if kind >= SEQ:  # the Python ends of its children
                for child in node.children:
                    child_kind = kinds[child.index]
                    if child_kind == PLAIN:
                        assert isinstance(child, LeafNode)
                        self.fns[child.index] = child._statuses
                    elif child_kind == HOOK:
                        self.fns[child.index] = child
                    elif child_kind == PY:
                        self.fns[child.index] = compile_quiet(child)
        # the float parameters after the table, as bits (the kernel views it as float64)
        tab = np.concatenate([tab, np.array(floats, dtype=np.float64).view(np.intp)])
        tab.flags.writeable = False
        self.tab = tab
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
        self.times = self.work.view(np.float64)  # the header's time slot
        self.uids = np.zeros(0, dtype=np.uint64)  # the state's uids: a row of ``ints``
        self.ar = self.st = 0

    def _ready(self) -> None:
        """Pack the fields again if a dict lost its view or the population changed."""
        state = self.state
        if state.count == self.count and state.uids is self.uids:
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
        ints = np.zeros((program.rows[0] + 1, count), dtype=np.intp)  # + the uids' bits
        floats = np.zeros((program.rows[1], count), dtype=np.float64)
        checks = []
        for index, name, which, row in program.packed:
            target = ints if which == 0 else floats
            fields = state.fields[index]
            target[row] = fields[name]
            view = target[row]
            fields[name] = view
            checks.append((index, name, view))
        uid_row = program.rows[0]
        ints[uid_row] = state.uids.view(np.intp)
        state.uids = self.uids = ints[uid_row].view(np.uint64)
        self.ints, self.floats, self.checks, self.count = ints, floats, checks, count
        # per frame level: 5 private lists and one child's agents (<= count each), plus
        # the agents of every entry (the root's and those re-entering below Python nodes)
        size = (program.depth + 1) * 7 * max(count, 1)
        frames = program.depth + 1
        work = np.zeros(H + frames * F + 2 * size, dtype=np.intp)
        self.ar, self.st = H + frames * F, H + frames * F + size
        work[WK_AR], work[WK_ST], work[WK_SIZE], work[WK_FRAMES] = self.ar, self.st, size, frames
        work[WK_UIDS] = uid_row
        self.work, self.times = work, work.view(np.float64)

    def tick(self, ctx: TickContext, agents: IntArray) -> StatusArray:
        """The root's tick for ``agents`` (the runner's quiet tick)."""
        self._ready()
        work = self.work
        work[WK_SP] = work[WK_TOP] = 0  # (a tick that raised left its frames behind)
        self.times[WK_TIME] = ctx.time
        seed = ctx.seed & _U64
        work[WK_SEED] = seed - (1 << 64) if seed >> 63 else seed  # the uint64's bits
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
        step, program, state = self.step, self.program, self.state
        tab, ints, floats, fns = program.tab, self.ints, self.floats, program.fns
        running, node_status = state.running, ctx.node_status
        request, c, o, m = step(tab, ints, floats, running, node_status, work, node, n)
        while request != DONE:
            sub = work[ar + o : ar + o + m]
            if DONE < request <= UPDATE:
                work[st + o : st + o + m] = fns[c](ctx, sub)
            elif request == HOOK_NONE:
                work[st + o : st + o + m] = fns[c].run(ctx, sub, None)
            elif request == ABORT:
                drain(program.nodes[c].abort(ctx, sub))
            elif HOOK_ALL <= request <= HOOK_SOME:
                leaf = fns[c]
                if request == HOOK_ALL:
                    starting = everyone(m)
                    fresh = sub
                else:
                    starting = work[ar + o + m : ar + o + 2 * m] != 0
                    fresh = sub[starting]
                if leaf.resets:
                    state.reset_on_start(c, fresh)
                work[st + o : st + o + m] = leaf.run(ctx, sub, starting)
            else:
                raise RuntimeError("the compiled tick's buffers are too small")
            request, c, o, m = step(tab, ints, floats, running, node_status, work, -1, 0)
        return work[st + o : st + o + m].copy()


# each state's interpreter, beside the state rather than on its runner: snapshots walk
# runners, and buffers are no state (a restore that replaces the fields repacks them)
_INTERPRETERS: weakref.WeakKeyDictionary[AgentState, Interpreter] = weakref.WeakKeyDictionary()


def interpreter(tree: Tree, state: AgentState) -> Interpreter:
    """The interpreter of ``state`` (a runner's agents of ``tree``), made at its first
    compiled tick."""
    found = _INTERPRETERS.get(state)
    if found is None or found.program is not tree.program():
        found = _INTERPRETERS[state] = Interpreter(tree.program(), state)
    return found
