"""Reading tree files (FORMATS.md §1): located YAML -> :class:`TreeData` plus problems.

The structure (which keys, which kinds of value) is checked here, with positions from
the file; the registry checks (ids, types, arity, parameters) are the shared ones of
:mod:`btstudio.doc.tree_validate`, located through a file :class:`Locator`. Every
problem is collected, not just the first, and sorted by position. Nothing is written.
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Iterable
from typing import Any

from btstudio.doc.tree_data import FORMAT_TAG, NodeData, TreeData
from btstudio.doc.tree_steering import check_steering
from btstudio.doc.tree_validate import Field, Locator, check_nodes
from btstudio.registry import Registry
from btstudio.yamlio import KeyPath, LoadError, Located, Problem, load_located, loads_located

TOP_KEYS = ("btstudio", "name", "description", "root", "steering")
NODE_KEYS = ("id", "type", "name", "params", "children", "ui")


class FileLocator(Locator):
    """Places problems at the file position of the node's field (or its nearest parent)."""

    def __init__(self, located: Located) -> None:
        super().__init__(located.file)
        self.located = located
        self.paths: dict[int, KeyPath] = {}

    def position(self, node: NodeData | None, field: Field, key: bool) -> tuple[int, int]:
        base = self.paths.get(id(node), ()) if node is not None else ()
        return self.located.where((*base, *field), key=key)


def _kind(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return "nothing" if value is None else repr(value)


def _unknown_key(key: Any, allowed: tuple[str, ...], where: str) -> str:
    shown = f"'{key}'" if isinstance(key, str) else repr(key)
    hint = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6) if isinstance(key, str) else []
    more = f"; did you mean '{hint[0]}'?" if hint else ""
    return f"unknown key {shown} {where}{more} (custom keys must start with 'x-')"


class _TreeReader:
    """One pass over a located document, building nodes and reporting structure problems."""

    def __init__(
        self, located: Located, registry: Registry, included_profiles: Iterable[str] = ()
    ) -> None:
        self.located = located
        self.registry = registry
        self.included_profiles = tuple(included_profiles)
        self.loc = FileLocator(located)
        self.skip: set[tuple[int, str]] = set()

    def shown(self, path: KeyPath) -> str:
        """A value as written, with a hint when YAML read intended text as bool/null."""
        text = self.located.as_written(path)
        if path in self.located.raw:
            what = (
                "nothing (null)"
                if text in ("~", "null", "Null", "NULL", "(empty)")
                else ("a boolean")
            )
            return f"{text} (YAML reads this as {what}; put it in quotes if you meant text)"
        return text

    def read(self) -> TreeData | None:
        """The tree (``None`` when there is no usable root); problems go to ``self.loc``."""
        data = self.located.data
        if not self.header_ok(data):
            return None
        for key in data:
            if key not in TOP_KEYS and not (isinstance(key, str) and key.startswith("x-")):
                self.report_top((key,), _unknown_key(key, TOP_KEYS, "at the top level"), key=True)
        name = self.text_field(data, "name", required="the tree's name")
        description = self.text_field(data, "description")
        root: NodeData | None = None
        if "root" not in data:
            self.report_top((), "missing required key 'root' (the root node)")
        elif not isinstance(data["root"], dict):
            self.report_top(
                ("root",),
                "'root' must be a node (a mapping with 'id' and 'type'), "
                f"got {_kind(data['root'])}",
            )
        else:
            root = self.node(data["root"], ("root",))
        if "steering" in data:
            self.loc.problems.extend(check_steering(self.located, ("steering",)))
        if root is None:
            return None
        steering = data.get("steering")
        tree = TreeData(
            name=name or "",
            root=root,
            description=description,
            steering=steering if isinstance(steering, dict) else {},
            extras={k: v for k, v in data.items() if isinstance(k, str) and k.startswith("x-")},
        )
        check_nodes(tree, self.registry, self.loc, self.skip, self.included_profiles)
        return tree

    def report_top(self, field: Field, message: str, key: bool = False) -> None:
        self.loc.report(None, field, message, key=key)

    def header_ok(self, data: Any) -> bool:
        """A mapping whose format tag is ours (a missing tag is reported, not fatal)."""
        if data is None:
            self.report_top((), f"empty file; a tree file starts with 'btstudio: {FORMAT_TAG}'")
            return False
        if not isinstance(data, dict):
            self.report_top(
                (), f"expected a mapping with 'btstudio', 'name' and 'root', got {_kind(data)}"
            )
            return False
        if "btstudio" not in data:
            self.report_top(
                (), f"missing format tag 'btstudio: {FORMAT_TAG}' (the first line of a tree file)"
            )
        elif data["btstudio"] != FORMAT_TAG:
            shown = self.shown(("btstudio",))
            self.report_top(
                ("btstudio",), f"unsupported format tag {shown}; expected '{FORMAT_TAG}'"
            )
            return False
        return True

    def text_field(self, data: dict[Any, Any], key: str, required: str = "") -> str | None:
        """An optional (or, with ``required``, mandatory) top-level text field."""
        if key not in data:
            if required:
                self.report_top((), f"missing required key '{key}' ({required})")
            return None
        value = data[key]
        if value is None and not required:
            return None
        if not isinstance(value, str) or (required and not value.strip()):
            self.report_top((key,), f"'{key}' must be text, got {self.shown((key,))}")
            return None
        return value

    def node(self, value: dict[Any, Any], path: KeyPath) -> NodeData:
        """Build one node (and its subtree) from a mapping, reporting what is malformed."""
        node = NodeData(id="", type="")
        self.loc.paths[id(node)] = path
        loc = self.loc
        raw_id = value.get("id")
        if "id" not in value:
            loc.report(node, (), "node has no 'id' (every node needs a unique id)")
            self.skip.add((id(node), "id"))
        elif not isinstance(raw_id, str):
            loc.report(node, ("id",), f"node id must be text, got {self.shown((*path, 'id'))}")
            self.skip.add((id(node), "id"))
        else:
            node.id = raw_id
        raw_type = value.get("type")
        if "type" not in value:
            loc.report(node, (), "node has no 'type' (a registered node type)")
            self.skip.add((id(node), "type"))
        elif not isinstance(raw_type, str):
            loc.report(
                node,
                ("type",),
                f"'type' must be a node type name, got {self.shown((*path, 'type'))}",
            )
            self.skip.add((id(node), "type"))
        else:
            node.type = raw_type
        for key in value:
            if key not in NODE_KEYS and not (isinstance(key, str) and key.startswith("x-")):
                loc.report(node, (key,), _unknown_key(key, NODE_KEYS, "in a node"), key=True)
            elif isinstance(key, str) and key.startswith("x-"):
                node.extras[key] = value[key]
        display = value.get("name")
        if display is not None and not isinstance(display, str):
            loc.report(node, ("name",), f"'name' must be text, got {self.shown((*path, 'name'))}")
        elif display is not None:
            node.name = display
        node.params = self.mapping(node, value, "params", "a mapping of parameter: value")
        node.ui = self.mapping(node, value, "ui", "a mapping (the editor's node data)")
        node.children = self.children(node, value.get("children"), path)
        return node

    def mapping(self, node: NodeData, value: dict[Any, Any], key: str, what: str) -> dict[Any, Any]:
        found = value.get(key)
        if found is None:
            return {}
        if not isinstance(found, dict):
            self.loc.report(node, (key,), f"'{key}' must be {what}, got {_kind(found)}")
            self.skip.add((id(node), key))
            return {}
        return dict(found)

    def children(self, node: NodeData, found: Any, path: KeyPath) -> list[NodeData]:
        if found is None:
            return []
        if not isinstance(found, list):
            self.loc.report(
                node, ("children",), f"'children' must be a list of nodes, got {_kind(found)}"
            )
            self.skip.add((id(node), "children"))
            return []
        out = []
        for index, child in enumerate(found):
            if isinstance(child, dict):
                out.append(self.node(child, (*path, "children", index)))
            else:
                self.loc.report(
                    node,
                    ("children", index),
                    "each child must be a node (a "
                    f"mapping with 'id' and 'type'), got "
                    f"{_kind(child)}",
                )
                self.skip.add((id(node), "children"))
        return out


def read_located_tree(
    located: Located, registry: Registry, included_profiles: Iterable[str] = ()
) -> tuple[TreeData | None, list[Problem]]:
    """Every problem of a parsed tree file, and the tree (``None`` if too broken to build).

    For the editor: a file with problems can still be opened and shown. Only this file
    is checked; ``included_profiles`` are the steering profile names its ``SubTree``
    files provide (see :mod:`btstudio.doc.subtree`, which checks those files).
    """
    reader = _TreeReader(located, registry, included_profiles)
    tree = reader.read()
    problems = sorted(reader.loc.problems, key=lambda p: (p.line, p.column))
    return tree, problems


def read_tree(
    path: str | os.PathLike[str], registry: Registry
) -> tuple[TreeData | None, list[Problem]]:
    """Like :func:`load_tree` but returns ``(tree or None, problems)`` instead of raising."""
    try:
        located = load_located(path)
    except LoadError as exc:
        return None, exc.problems
    return read_located_tree(located, registry)


def loads_tree(source: str | bytes, registry: Registry, name: str = "<string>") -> TreeData:
    """Parse tree-file text; raise :class:`LoadError` holding every problem found."""
    tree, problems = read_located_tree(loads_located(source, name), registry)
    if problems or tree is None:
        raise LoadError(problems or [Problem(name, 1, 1, "not a tree file")])
    return tree


def load_tree(path: str | os.PathLike[str], registry: Registry) -> TreeData:
    """Load a tree file; raise :class:`LoadError` holding every problem found.

    Problems read ``file:line:col: [node 'id'] message``; the file is never modified.
    """
    tree, problems = read_located_tree(load_located(path), registry)
    if problems or tree is None:
        raise LoadError(problems or [Problem(os.fspath(path), 1, 1, "not a tree file")])
    return tree


def validate_tree_file(path: str | os.PathLike[str], registry: Registry) -> list[Problem]:
    """Every problem of the tree file at ``path`` (``btstudio validate``'s ``tree/1``)."""
    return read_tree(path, registry)[1]
