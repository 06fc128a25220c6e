"""Checks of a tree against the node registry: ids, types, arity, parameters, steering.

One set of checks serves both the file loader (problems located at ``file:line:col``)
and the editor's live validation panel (problems located by node id). Where a problem
is reported is decided by a :class:`Locator`, so the two can never drift apart.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable
from typing import Any

from btstudio.bt.expression import check_expression, constant_condition
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_steering import check_steering_data
from btstudio.registry import NodeSpec, ParamType, Registry
from btstudio.steering.defaults import default_profile_names
from btstudio.yamlio import KeyPath, Problem

ID_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")

#: A field of a node or of the file, as a key path relative to it: ``("params", "count")``.
Field = KeyPath


class Locator:
    """Turns (node, field) into a :class:`Problem`; this base places it by node id only.

    ``file`` is what :class:`Problem` names as its file (for in-memory trees a label such
    as ``<tree>``); line and column are 0 ("unknown"), ``node_id`` is set so the editor
    can select the node, and ``field`` (``"params.count"``) so the inspector can
    highlight the parameter.
    """

    def __init__(self, file: str = "<tree>") -> None:
        self.file = file
        self.problems: list[Problem] = []

    def position(self, node: NodeData | None, field: Field, key: bool) -> tuple[int, int]:
        return (0, 0)

    def report(self, node: NodeData | None, field: Field, message: str, key: bool = False) -> None:
        """Record one problem of ``node`` (``None``: the tree itself) at ``field``."""
        self.problems.append(self.problem(node, field, message, key))

    def problem(
        self,
        node: NodeData | None,
        field: Field,
        message: str,
        key: bool = False,
        severity: str = "error",
    ) -> Problem:
        """The located :class:`Problem` of ``node`` at ``field`` (not recorded)."""
        line, column = self.position(node, field, key)
        node_id = node.id if node is not None and valid_id(node.id) else None
        name = ".".join(str(part) for part in field) or None
        return Problem(self.file, line, column, message, node_id, name, severity)


def valid_id(node_id: object) -> bool:
    """Whether ``node_id`` is a well-formed node id (FORMATS.md §1)."""
    return isinstance(node_id, str) and ID_PATTERN.fullmatch(node_id) is not None


def id_problem(node_id: str) -> str:
    """The message for a malformed id string."""
    return (
        f"node id {node_id!r} is not valid: use letters, digits, '_', '.' or '-', "
        "starting with a letter or '_'"
    )


def known_profiles(tree: TreeData, included: Iterable[str] = ()) -> set[str]:
    """Profile names a PROFILE parameter may use: the tree's ``steering:`` section, the
    profiles of the files it includes (``included``) and the steering layer's built-in
    profiles (which tree files may override by name)."""
    names = set(default_profile_names()) | set(included)
    if isinstance(tree.steering, dict):
        names.update(name for name in tree.steering if isinstance(name, str))
    return names


def _profile_problem(value: str, known: set[str]) -> str:
    hint = difflib.get_close_matches(value, sorted(known), n=1, cutoff=0.6)
    more = f"; did you mean '{hint[0]}'?" if hint else ""
    return (
        f"steering profile '{value}' is not defined in the tree's 'steering:' section nor "
        f"built in{more}"
    )


def check_nodes(
    tree: TreeData,
    registry: Registry,
    locator: Locator,
    skip: frozenset[tuple[int, str]] | set[tuple[int, str]] = frozenset(),
    included_profiles: Iterable[str] = (),
) -> None:
    """Check every node's id, type, arity and parameters.

    ``skip`` holds ``(id(node), part)`` pairs, ``part`` one of ``id``, ``type``,
    ``params``, ``children``: parts the loader has already reported as malformed (e.g.
    missing, or not text), so they are neither checked nor reported twice.
    """
    first_seen: dict[str, NodeData] = {}
    profiles = known_profiles(tree, included_profiles)
    for node in tree.nodes():
        if (id(node), "id") not in skip:
            _check_id(node, first_seen, locator)
        if (id(node), "type") in skip:
            continue
        if not isinstance(node.type, str) or not node.type:
            locator.report(node, ("type",), "'type' must name a registered node type")
            continue
        if node.type not in registry:
            hint = registry.suggest(node.type)
            more = f"; did you mean '{hint}'?" if hint else " (not in the node registry)"
            locator.report(node, ("type",), f"unknown node type '{node.type}'{more}")
            continue
        _check_spec(
            node,
            registry,
            locator,
            profiles,
            check_arity=(id(node), "children") not in skip,
            check_params=(id(node), "params") not in skip,
        )


def _check_id(node: NodeData, first_seen: dict[str, NodeData], locator: Locator) -> None:
    if not isinstance(node.id, str):
        locator.report(node, ("id",), f"node id must be text, got {node.id!r}")
        return
    if not valid_id(node.id):
        locator.report(node, ("id",), id_problem(node.id))
        return
    first = first_seen.get(node.id)
    if first is None:
        first_seen[node.id] = node
        return
    line, column = locator.position(first, ("id",), False)
    where = f"first used at line {line}, column {column}" if line else "used by another node"
    locator.report(node, ("id",), f"duplicate node id '{node.id}'; {where}")


def _check_spec(
    node: NodeData,
    registry: Registry,
    locator: Locator,
    profiles: set[str],
    check_arity: bool = True,
    check_params: bool = True,
) -> None:
    spec = registry.get(node.type)
    count = len(node.children)
    arity = spec.children
    if check_arity and not arity.accepts(count):
        has = "none" if count == 0 else str(count)
        locator.report(
            node,
            ("children",),
            f"{spec.type_name} takes {arity.describe()}, has {has}",
            key=True,
        )
    if not check_params or not isinstance(node.params, dict):
        return
    cross = check_arity and arity.accepts(count)
    problems = _param_problems(spec, node.params, count if cross else None)
    for param, message in problems:
        if param is None:
            locator.report(node, ("params",), message)
        elif param in node.params and spec.param(param) is None:
            locator.report(node, ("params", param), message, key=True)
        else:
            locator.report(node, ("params", param), message)
    failed = {param for param, _ in problems}
    for pspec in spec.params:
        value = node.params.get(pspec.name)
        if pspec.name in failed or not isinstance(value, str) or not value.strip():
            continue
        if pspec.type is ParamType.EXPRESSION:
            error = check_expression(value)
            if error:
                locator.report(node, ("params", pspec.name), error)
        elif pspec.type is ParamType.PROFILE and value not in profiles:
            locator.report(node, ("params", pspec.name), _profile_problem(value, profiles))


def _too_big(value: object) -> bool:
    """An int no float can hold (the registry compares numbers as floats)."""
    if isinstance(value, bool) or not isinstance(value, int):
        return isinstance(value, list) and any(_too_big(v) for v in value)
    return abs(value) > 2**1023


def _param_problems(
    spec: NodeSpec, params: dict[Any, Any], count: int | None
) -> list[tuple[str | None, str]]:
    """``spec.check_params``'s problems; a check that raises is reported, never propagated."""
    huge = [(name, f"'{name}' is too large a number") for name, v in params.items() if _too_big(v)]
    if huge:
        return huge
    try:
        return spec.check_params(params, count)[1]
    except Exception as exc:  # noqa: BLE001 - a plugin's check must not crash loading
        return [
            (None, f"cannot check the parameters of {spec.type_name}: {type(exc).__name__}: {exc}")
        ]


def check_tree_fields(tree: TreeData, locator: Locator) -> None:
    """Checks of the tree-level fields that an in-memory tree can get wrong."""
    if not isinstance(tree.name, str) or not tree.name.strip():
        locator.report(None, ("name",), "the tree needs a 'name' (text)")
    if tree.description is not None and not isinstance(tree.description, str):
        locator.report(None, ("description",), "'description' must be text")
    for key in tree.extras:
        if not (isinstance(key, str) and key.startswith("x-")):
            locator.report(None, (key,), f"extra key {key!r} must start with 'x-'")
    for node in tree.nodes():
        if node.name is not None and not isinstance(node.name, str):
            locator.report(node, ("name",), f"'name' must be text, got {node.name!r}")
        if not isinstance(node.params, dict):
            locator.report(node, ("params",), "'params' must be a mapping of name: value")
        if not isinstance(node.ui, dict):
            locator.report(node, ("ui",), "'ui' must be a mapping (editor data)")
        for key in node.extras:
            if not (isinstance(key, str) and key.startswith("x-")):
                locator.report(node, (key,), f"extra key {key!r} must start with 'x-'")


def validate_tree(
    tree: TreeData,
    registry: Registry,
    file: str = "<tree>",
    included_profiles: Iterable[str] = (),
) -> list[Problem]:
    """Every problem of an in-memory tree, each with ``node_id`` and ``field`` set.

    Runs the same checks as loading a file (ids, types, arity, parameters and their
    cross-checks, condition expressions, steering section); line and column are 0.
    """
    locator = Locator(file)
    check_tree_fields(tree, locator)
    check_nodes(tree, registry, locator, included_profiles=included_profiles)
    locator.problems.extend(check_steering_data(tree.steering, file))
    return locator.problems


def node_paths(tree: TreeData) -> dict[int, KeyPath]:
    """Each node's key path in the tree's file (``root``, ``children``, index ...), by
    ``id(node)``: what a file locator needs to place a node's problem."""
    out: dict[int, KeyPath] = {}
    stack: list[tuple[NodeData, KeyPath]] = [(tree.root, ("root",))]
    while stack:
        node, path = stack.pop()
        out[id(node)] = path
        children = node.children if isinstance(node.children, list) else []
        stack.extend((child, (*path, "children", i)) for i, child in enumerate(children))
    return out


def condition_warnings(tree: TreeData, registry: Registry, locator: Locator) -> list[Problem]:
    """Warnings (severity ``warning``; the tree still loads): conditions that are constant,
    so a Breakpoint with ``5`` or ``True`` would fire every time, ``1 > 2`` never."""
    out: list[Problem] = []
    for node in tree.nodes():
        if not isinstance(node.type, str) or node.type not in registry:
            continue
        if not isinstance(node.params, dict):
            continue
        for pspec in registry.get(node.type).params:
            value = node.params.get(pspec.name)
            if pspec.type is not ParamType.EXPRESSION or not isinstance(value, str):
                continue
            message = constant_condition(value)
            if message is not None:
                field = ("params", pspec.name)
                out.append(locator.problem(node, field, message, severity="warning"))
    return out
