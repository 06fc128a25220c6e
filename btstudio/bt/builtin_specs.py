"""Specs of the built-in node types of FORMATS.md §2 (parameters, arity, docs).

The runtime classes are attached as each spec's ``factory`` by
:func:`btstudio.bt.register_builtins`; this module is data only (plus the safe check of
Breakpoint conditions), so the validator and the
editor read exactly what the runtime implements.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from btstudio.bt.expression import check_expression
from btstudio.registry import REQUIRED, NodeKind, NodeSpec, ParamSpec, ParamType

COMPOSITES = "Composites"
CONTROL = "Decorators/Control"
FILTERS = "Decorators/Filters"
DEBUG = "Decorators/Debug"
TESTING = "Leaves/Testing"


def _weights_match_children(
    params: Mapping[str, Any], child_count: int
) -> list[tuple[str | None, str]]:
    weights = params.get("weights")
    if weights is None:
        return []
    problems: list[tuple[str | None, str]] = []
    if len(weights) != child_count:
        problems.append(
            ("weights", f"'weights' needs one entry per child ({child_count}), got {len(weights)}")
        )
    elif sum(weights) <= 0:
        problems.append(("weights", "'weights' must not all be zero"))
    return problems


def _threshold_fits_children(
    params: Mapping[str, Any], child_count: int
) -> list[tuple[str | None, str]]:
    if params["failure_threshold"] > child_count:
        return [
            (
                "failure_threshold",
                f"'failure_threshold' ({params['failure_threshold']}) exceeds the number of "
                f"children ({child_count})",
            )
        ]
    return []


def _every_needs_reevaluate(
    params: Mapping[str, Any], child_count: int
) -> list[tuple[str | None, str]]:
    if params.get("every", 0.0) > 0 and params.get("mode") == "resume":
        return [
            (
                "every",
                f"'every' ({params['every']:g}) needs mode: reevaluate; a resume selector "
                "always resumes its running child",
            )
        ]
    return []


def _condition_is_safe(params: Mapping[str, Any], child_count: int) -> list[tuple[str | None, str]]:
    text = params.get("condition")
    if text is None:
        return []
    error = check_expression(text)
    return [("condition", error)] if error else []


BUILTIN_SPECS: tuple[NodeSpec, ...] = (
    NodeSpec(
        "PrioritySelector",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Ticks children in order until one succeeds or runs.",
        "Returns the first child's SUCCESS or RUNNING; FAILED if all fail. `reevaluate` "
        "starts at the first child every tick and aborts a previously running child that "
        "is not running again; `resume` returns straight to the running child. With "
        "`every` > 0 (reevaluate only) a full evaluation happens at most every `every` "
        "seconds while a child is RUNNING; the ticks in between resume at that child "
        "(interval re-planning: put urgent guards above such a selector).",
        (
            ParamSpec(
                "mode",
                ParamType.ENUM,
                "reevaluate: restart at the first child each tick; resume: go back to the "
                "running child",
                default="reevaluate",
                choices=("reevaluate", "resume"),
            ),
            ParamSpec(
                "every",
                ParamType.DURATION,
                "interval re-planning (reevaluate only): after a full evaluation, resume the "
                "running child for this many seconds of simulation time (0: every tick)",
                default=0.0,
            ),
        ),
        key_params=("mode",),
        check=_every_needs_reevaluate,
    ),
    NodeSpec(
        "Sequence",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Ticks children in order; fails at the first failure.",
        "RUNNING is returned at once and the next tick resumes at that child; SUCCESS when "
        "every child succeeded; FAILED at once when a child fails (then it restarts at the "
        "first child).",
    ),
    NodeSpec(
        "Loop",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "A sequence that starts over after its last child.",
        "When the last child succeeds it returns RUNNING and restarts at the first child "
        "next tick; FAILED when a child fails; with `count`, SUCCESS after that many full "
        "iterations.",
        (ParamSpec("count", ParamType.INT, "iterations before SUCCESS (none: forever)", None, 1),),
        key_params=("count",),
    ),
    NodeSpec(
        "RandomSelector",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Picks one child at random (seeded, weighted).",
        "Returns the picked child's status; while it is RUNNING it is ticked again "
        "directly, without a new pick.",
        (
            ParamSpec(
                "weights",
                ParamType.FLOAT_LIST,
                "relative chance of each child (none: equal)",
                None,
                0.0,
            ),
        ),
        key_params=("weights",),
        check=_weights_match_children,
    ),
    NodeSpec(
        "Concurrent",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Ticks every child every tick.",
        "FAILED as soon as `failure_threshold` children failed this tick (running ones are "
        "aborted); else RUNNING if any child runs; else SUCCESS. Put guard conditions first.",
        (
            ParamSpec(
                "failure_threshold",
                ParamType.INT,
                "how many failed children fail the node",
                1,
                1,
            ),
        ),
        key_params=("failure_threshold",),
        check=_threshold_fits_children,
    ),
    NodeSpec(
        "ForceStatus",
        NodeKind.DECORATOR,
        CONTROL,
        "Reports a fixed status when the child finishes.",
        "When the child returns SUCCESS or FAILED, returns `status`; RUNNING passes through.",
        (
            ParamSpec(
                "status",
                ParamType.STATUS,
                "the status to report",
                REQUIRED,
                choices=("SUCCESS", "FAILED"),
            ),
        ),
        key_params=("status",),
    ),
    NodeSpec(
        "FailAsRunning",
        NodeKind.DECORATOR,
        CONTROL,
        "Reports a failed child as RUNNING.",
        "A FAILED child is reported as RUNNING and starts again next tick.",
    ),
    NodeSpec(
        "Retry",
        NodeKind.DECORATOR,
        CONTROL,
        "Restarts a failing child up to a number of attempts.",
        "When the child fails, reports RUNNING and starts it again next tick, up to "
        "`attempts` failures in total; then FAILED. SUCCESS passes through.",
        (ParamSpec("attempts", ParamType.INT, "failures allowed in total", REQUIRED, 1),),
        key_params=("attempts",),
    ),
    NodeSpec(
        "Cooldown",
        NodeKind.DECORATOR,
        FILTERS,
        "Blocks the child for a period after it finished.",
        "After the child finishes, for `period` seconds of simulation time it returns "
        "FAILED without ticking the child.",
        (ParamSpec("period", ParamType.DURATION, "seconds of simulation time", REQUIRED),),
        key_params=("period",),
    ),
    NodeSpec(
        "Limit",
        NodeKind.DECORATOR,
        FILTERS,
        "Caps how many agents may run the child at once.",
        "Across all agents sharing the tree, at most `max_running` may have the child "
        "RUNNING; an agent beyond that gets FAILED without ticking the child.",
        (ParamSpec("max_running", ParamType.INT, "agents allowed at once", REQUIRED, 1),),
        key_params=("max_running",),
    ),
    NodeSpec(
        "Breakpoint",
        NodeKind.DECORATOR,
        DEBUG,
        "Pauses the run before the child while a debugger is attached.",
        "When reached while a debugger is attached (and `condition` holds), pauses before "
        "ticking the child; without a debugger it is transparent.",
        (
            ParamSpec("enabled", ParamType.BOOL, "whether the breakpoint is armed", True),
            ParamSpec(
                "condition",
                ParamType.EXPRESSION,
                "only pause when this holds, e.g. `agent == 3 and time > 10`",
                None,
            ),
        ),
        key_params=("enabled", "condition"),
        check=_condition_is_safe,
    ),
    NodeSpec(
        "Log",
        NodeKind.DECORATOR,
        DEBUG,
        "Writes the child's status to the run's log.",
        "Otherwise transparent: when the child returns, writes a record (node, status, "
        "level, message) for that agent - with `when: change` only when the status differs "
        "from the one the child returned the previous time this node was ticked for that "
        "agent (the first time always; aborts do not reset it), with `when: tick` every time.",
        (
            ParamSpec(
                "level",
                ParamType.ENUM,
                "log level of the records",
                "info",
                choices=("debug", "info", "warning"),
            ),
            ParamSpec("message", ParamType.STRING, "text written with each record", None),
            ParamSpec(
                "when",
                ParamType.ENUM,
                "change: only when the child's status changed for that agent; tick: every time",
                "change",
                choices=("change", "tick"),
            ),
        ),
        key_params=("level", "when"),
    ),
    NodeSpec(
        "Inverter",
        NodeKind.DECORATOR,
        CONTROL,
        "Swaps the child's SUCCESS and FAILED.",
        "SUCCESS is reported as FAILED and FAILED as SUCCESS; RUNNING and ERROR pass through.",
    ),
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
    ),
)
