"""Leaves: the behaviour hooks a node-type author writes, and how the tree runs them.

Write a leaf vectorised by subclassing :class:`Leaf` (``on_start``, ``update``,
``on_stop`` each receive the index array of agents concerned) or per agent by
subclassing :class:`AgentLeaf` (``start``, ``tick``, ``stop`` for one agent). ``update``
may return a :class:`Status` for all, a status array, or a boolean array (a condition:
True is SUCCESS). A leaf that raises gets ERROR for the agents that fail and the run
goes on: a failing vectorised call is retried one agent at a time to isolate them, so
write outputs after any check that may raise. Errors are collected in ``ctx.errors``.

Per-agent memory: declare ``STATE = (StateField("timer", np.float64, 0.0),)`` and use
``self.memory(ctx)["timer"][agents]``. ``on_stop`` runs when the leaf finishes
(SUCCESS/FAILED/ERROR) and when it is aborted (override ``on_abort`` to tell them
apart). One leaf instance serves every agent of the tree: keep no per-agent data on
``self``. Register a type with :func:`leaf_spec` / :func:`condition` and
:func:`register_leaf`.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Iterable, Mapping
from typing import Any, ClassVar

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.builtin import TESTING, builtin
from btstudio.bt.context import LeafError, TickContext
from btstudio.bt.node import Node
from btstudio.bt.status import (
    ERROR,
    FAILED,
    FINISHED,
    RUNNING,
    STATUS_DTYPE,
    Status,
    StatusArray,
    as_statuses,
    count_true,
    filled,
)
from btstudio.registry import NodeKind, NodeSpec, ParamSpec, ParamType, Registry


class Leaf:
    """A vectorised leaf behaviour; one instance per tree node, shared by all agents."""

    STATE: ClassVar[tuple[StateField, ...]] = ()
    SPEC: ClassVar[NodeSpec | None] = None  # set by leaf_spec / condition
    # True only for leaves whose update always returns a valid intp status array of the
    # right length (skips the normalisation; the built-in Mock)
    TRUSTED_OUTPUT: ClassVar[bool] = False

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.params = dict(params)
        self.node: LeafNode | None = None  # the runtime node wrapping this leaf
        self.setup()

    def setup(self) -> None:
        """Read ``self.params`` into attributes once, at build time."""

    def memory(self, ctx: TickContext) -> dict[str, np.ndarray]:
        """This leaf's per-agent arrays (the fields declared in ``STATE``)."""
        assert self.node is not None
        return ctx.state.fields[self.node.index]

    def on_start(self, ctx: TickContext, agents: IntArray) -> None:
        """Agents for which the leaf starts (ticked while not RUNNING)."""

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        """Statuses of ``agents`` this tick (Status, status array or boolean array)."""
        raise NotImplementedError

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        """Agents for which the leaf finished or was aborted."""

    def on_abort(self, ctx: TickContext, agents: IntArray) -> None:
        """Agents aborted while RUNNING; defaults to :meth:`on_stop`."""
        self.on_stop(ctx, agents)


class AgentLeaf(Leaf):
    """A leaf written for one agent at a time; the base class loops (and isolates errors
    per agent, so one failing fish does not re-run the others)."""

    def start(self, ctx: TickContext, agent: int) -> None:
        """Set-up when the leaf starts for ``agent``."""

    def tick(self, ctx: TickContext, agent: int) -> Status | bool:
        """The status for ``agent`` this tick (a bool means SUCCESS / FAILED)."""
        raise NotImplementedError

    def stop(self, ctx: TickContext, agent: int) -> None:
        """Clean-up when the leaf finished or was aborted for ``agent``."""

    def on_start(self, ctx: TickContext, agents: IntArray) -> None:
        for agent in agents.tolist():
            self.start(ctx, agent)

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        out = np.empty(len(agents), dtype=STATUS_DTYPE)
        for i, agent in enumerate(agents.tolist()):
            try:
                result = self.tick(ctx, agent)
                out[i] = (
                    (Status.SUCCESS if result else Status.FAILED)
                    if isinstance(result, bool)
                    else int(result)
                )
            except Exception as exc:  # noqa: BLE001 - a leaf error is a status, not a crash
                assert self.node is not None
                self.node.record_error(ctx, agent, "update", exc)
                out[i] = ERROR
        return out

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        for agent in agents.tolist():
            self.stop(ctx, agent)


class LeafNode(Node):
    """The runtime node around a :class:`Leaf`: its hooks, with errors isolated per agent."""

    def __init__(self, node_id: str, type_name: str, leaf: Leaf, name: str | None = None):
        self.leaf = leaf
        self.STATE = leaf.STATE  # type: ignore[misc]  # per-instance: the leaf's fields
        super().__init__(node_id, type_name, leaf.params, (), name)
        leaf.node = self
        kind = type(leaf)
        # skip hooks a leaf does not override (the common case for conditions)
        self._has_start = kind.on_start is not Leaf.on_start
        self._has_stop = kind.on_stop is not Leaf.on_stop
        self.uses_starting = self._has_start  # run() reads ``starting`` for on_start only

    def record_error(self, ctx: TickContext, agent: int, hook: str, exc: BaseException) -> None:
        """Keep an isolated exception for the UI / log (message and innermost frame)."""
        frame = traceback.extract_tb(exc.__traceback__)[-1:] if exc.__traceback__ else []
        where = f" ({frame[0].filename}:{frame[0].lineno})" if frame else ""
        message = f"{type(exc).__name__}: {exc}{where}"
        ctx.errors.append(LeafError(ctx.tick, self.id, int(agent), hook, message))

    def _guarded(self, ctx: TickContext, hook: str, agents: IntArray) -> np.ndarray:
        """Run hook ``on_start``/``on_stop``/``on_abort``; mask of agents that raised."""
        fn: Callable[[TickContext, IntArray], None] = getattr(self.leaf, hook)
        failed = np.zeros(len(agents), dtype=bool)
        try:
            fn(ctx, agents)
        except Exception:  # noqa: BLE001
            for i in range(len(agents)):
                try:
                    fn(ctx, agents[i : i + 1])
                except Exception as exc:  # noqa: BLE001
                    self.record_error(ctx, int(agents[i]), hook, exc)
                    failed[i] = True
        return failed

    def _statuses(self, ctx: TickContext, agents: IntArray) -> StatusArray:
        leaf = self.leaf
        try:
            result = leaf.update(ctx, agents)
            if leaf.TRUSTED_OUTPUT:
                return result
            return as_statuses(result, len(agents))
        except Exception:  # noqa: BLE001
            out = np.empty(len(agents), dtype=STATUS_DTYPE)
            for i in range(len(agents)):
                try:
                    out[i] = as_statuses(leaf.update(ctx, agents[i : i + 1]), 1)[0]
                except Exception as exc:  # noqa: BLE001
                    self.record_error(ctx, int(agents[i]), "update", exc)
                    out[i] = ERROR
            return out

    plain = True

    def run(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
        """The leaf's hooks for ``agents`` (the bookkeeping is :meth:`Node.tick`'s):
        ``on_start`` for the starting ones (an agent whose start raised gets ERROR),
        ``update``, then ``on_stop`` for those that finished."""
        if starting is not None and self._has_start:
            fresh = agents if len(agents) == 1 else agents[starting]
            broken = self._guarded(ctx, "on_start", fresh)
            if count_true(broken):
                ok = np.ones(len(agents), dtype=bool)
                ok[np.flatnonzero(starting)[broken]] = False
                statuses = filled(len(agents), ERROR)
                if count_true(ok):
                    statuses[ok] = self._statuses(ctx, agents[ok])
            else:
                statuses = self._statuses(ctx, agents)
        else:
            statuses = self._statuses(ctx, agents)
        if self._has_stop:
            if len(agents) == 1:
                if statuses[0] != RUNNING:
                    self._guarded(ctx, "on_stop", agents)
            else:
                finished = FINISHED[statuses]
                if count_true(finished):
                    self._guarded(ctx, "on_stop", agents[finished])
        return statuses

    def on_abort(self, ctx: TickContext, agents: IntArray) -> None:
        self._guarded(ctx, "on_abort", agents)


@builtin(
    NodeSpec(
        "Mock",
        NodeKind.ACTION,
        TESTING,
        "Returns scripted statuses (for dry runs and tests).",
        "Returns `statuses[i]`, where i counts the ticks since this leaf last started "
        "(`by: run`) or since the run began (`by: tick`); after the list it keeps "
        "returning the last entry.",
        (
            ParamSpec("statuses", ParamType.STATUS_LIST, "the statuses to return in turn"),
            ParamSpec(
                "by",
                ParamType.ENUM,
                "count ticks since this leaf started (run) or since the run began (tick)",
                "run",
                choices=("run", "tick"),
            ),
        ),
        key_params=("statuses", "by"),
        extra={"world_free": True},
    )
)
class Mock(Leaf):
    """``statuses[i]``: i counts ticks since this leaf started (``by: run``) or since the
    agent's run began (``by: tick``); the last entry repeats."""

    STATE = (StateField("count", np.intp, 0),)
    TRUSTED_OUTPUT = True

    def setup(self) -> None:
        self.sequence = np.array(
            [int(Status.parse(s)) for s in self.params["statuses"]], dtype=STATUS_DTYPE
        )
        self.by_tick = self.params.get("by", "run") == "tick"
        self.last = len(self.sequence) - 1
        # counter -> next counter, saturating at the last entry (no ufunc per tick)
        self.advance = np.minimum(np.arange(len(self.sequence)) + 1, self.last)

        # read-only one-agent answers, so a single agent costs no array allocation
        self.single = [np.array([v], dtype=STATUS_DTYPE) for v in self.sequence]
        for answer in self.single:
            answer.flags.writeable = False

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        if self.by_tick:
            ticks = ctx.state.ticks[agents]
            if len(agents) == 1:
                return self.single[min(int(ticks[0]) - 1, self.last)]
            return self.sequence[np.minimum(ticks - 1, self.last)]
        count = ctx.state.fields[self.node.index]["count"]  # type: ignore[union-attr]
        if len(agents) == 1:
            agent = agents[0]
            j = int(count[agent])
            count[agent] = self.advance[j]
            return self.single[j]
        i = count[agents]
        count[agents] = self.advance[i]
        return self.sequence[i]


class Unavailable(Leaf):
    """Stands in for a leaf that needs a world when there is none (``btstudio trace``)."""

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        return FAILED


def leaf_spec(
    type_name: str,
    kind: NodeKind,
    category: str,
    doc: str,
    description: str = "",
    params: Iterable[ParamSpec] = (),
    *,
    key_params: Iterable[str] = (),
    world_free: bool = False,
    **extra: Any,
) -> Callable[[type[Leaf]], type[Leaf]]:
    """Class decorator: attach the registry spec of a leaf type (``cls.SPEC``).

    ``world_free`` marks leaves that act without a world (they run in ``trace``).
    """

    def attach(cls: type[Leaf]) -> type[Leaf]:
        cls.SPEC = NodeSpec(
            type_name,
            kind,
            category,
            doc,
            description,
            tuple(params),
            factory=cls,
            key_params=tuple(key_params),
            extra={"world_free": world_free, **extra},
        )
        return cls

    return attach


ConditionFn = Callable[[TickContext, IntArray, dict[str, Any]], Any]


def condition(
    type_name: str,
    category: str,
    doc: str,
    params: Iterable[ParamSpec] = (),
    **kwargs: Any,
) -> Callable[[ConditionFn], type[Leaf]]:
    """Turn ``fn(ctx, agents, params) -> bool array`` into a condition leaf type.

    Example: ``return ctx.world.hunger[agents] > params["threshold"]``.
    """

    def make(fn: ConditionFn) -> type[Leaf]:
        def update(self: Leaf, ctx: TickContext, agents: IntArray) -> Any:
            return fn(ctx, agents, self.params)

        cls = type(type_name, (Leaf,), {"update": update, "__doc__": fn.__doc__ or doc})
        return leaf_spec(
            type_name, NodeKind.CONDITION, category, doc, fn.__doc__ or "", params, **kwargs
        )(cls)

    return make


def register_leaf(
    registry: Registry, leaf: type[Leaf] | NodeSpec, replace: bool = False
) -> NodeSpec:
    """Register a leaf type made with :func:`leaf_spec` / :func:`condition`."""
    spec = leaf if isinstance(leaf, NodeSpec) else leaf.SPEC
    if spec is None:
        raise ValueError(f"{leaf!r} has no SPEC: decorate it with leaf_spec(...)")
    return registry.register(spec, replace=replace)
