"""Resolving ``SubTree`` nodes (FORMATS.md §2.1): one tree file used inside another.

A tree as written keeps each ``SubTree`` node a leaf; :class:`Resolved` adds what the
files it names contribute: every problem (the including file's own, the referenced
files' at their own place, and one at each ``SubTree`` node whose file is missing,
unreadable, invalid, absolute or part of a cycle), the expanded run-time tree (each
``SubTree`` node gets the referenced root as its only child, ids prefixed
``<subtree id>/``; nested ``a/b/c``), the steering profiles merged from every file, and
the files included at any depth (hot reload follows them).

Open documents of included files may stand in for the files on disk (``overrides``), so
an edit in the studio reaches every tree that includes it before it is saved. Nothing
here writes a file.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_load import read_located_tree
from btstudio.doc.tree_validate import validate_tree
from btstudio.registry import Registry
from btstudio.yamlio import KeyPath, LoadError, Located, Problem, load_located

SUBTREE = "SubTree"

#: The files being resolved, outermost first: (file_key, name as shown) pairs.
Chain = tuple[tuple[str, str], ...]
#: Parsed files by path: ((mtime_ns, size), parsed file).
ParseCache = dict[str, tuple[tuple[int, int], Located]]


def file_key(path: str | os.PathLike[str]) -> str:
    """The identity of a file (absolute, symlinks resolved): what cycles and overrides
    compare, and what :attr:`Resolved.files` lists."""
    return os.path.realpath(os.fspath(path))


def subtree_nodes(tree: TreeData) -> list[NodeData]:
    """The ``SubTree`` nodes of a tree as written (its own, not its subtrees')."""
    return [n for n in tree.nodes() if n.type == SUBTREE]


def referenced_path(including: str, file: str) -> str:
    """The path of ``file`` (as written in a SubTree node) seen from the file ``including``."""
    return os.path.normpath(os.path.join(os.path.dirname(including), file))


def prefixed(root: NodeData, prefix: str) -> NodeData:
    """A copy of ``root``'s subtree with every id written ``<prefix>/<id>``."""
    copy = root.clone()
    for node in copy.walk():
        node.id = f"{prefix}/{node.id}"
    return copy


@dataclass
class Resolved:
    """A tree with its SubTree references resolved (see the module docstring).

    ``tree`` is the file as written (``None`` if unreadable); ``expanded`` the run-time
    tree, ``None`` whenever there is any problem; ``subtrees`` maps each SubTree node id
    of ``tree`` to its resolved, prefixed root (absent when that reference is broken) and
    ``broken`` to the problems located at that node; ``files`` holds :func:`file_key` of
    every file included at any depth.
    """

    tree: TreeData | None
    expanded: TreeData | None
    problems: list[Problem]
    files: tuple[str, ...] = ()
    subtrees: dict[str, NodeData] = field(default_factory=dict)
    broken: dict[str, list[Problem]] = field(default_factory=dict)

    def raise_problems(self) -> TreeData:
        """The expanded tree, or :class:`LoadError` with every problem."""
        if self.problems or self.expanded is None:
            name = self.tree.source if self.tree is not None and self.tree.source else "<tree>"
            raise LoadError(self.problems or [Problem(name, 1, 1, "not a tree file")])
        return self.expanded


@dataclass
class _Result:
    """One file's resolution, as its includer needs it."""

    tree: TreeData | None
    root: NodeData | None  # expanded root (None if this file or an include is broken)
    problems: list[Problem]
    steering: dict[str, tuple[Any, str]]  # profile -> (definition, file defining it)
    files: list[str]
    subtrees: dict[str, NodeData] = field(default_factory=dict)
    broken: dict[str, list[Problem]] = field(default_factory=dict)


def _raw_positions(located: Located) -> dict[str, tuple[int, int]]:
    """Node id -> position of its ``params.file`` (else of the node) in the file."""
    out: dict[str, tuple[int, int]] = {}

    def visit(value: Any, path: KeyPath) -> None:
        if not isinstance(value, dict):
            return
        node_id = value.get("id")
        if isinstance(node_id, str) and node_id not in out:
            params = value.get("params")
            where = (*path, "params", "file") if isinstance(params, dict) else path
            out[node_id] = located.where(where)
        children = value.get("children")
        if isinstance(children, list):
            for index, child in enumerate(children):
                visit(child, (*path, "children", index))

    data = located.data
    if isinstance(data, dict):
        visit(data.get("root"), ("root",))
    return out


class SubtreeResolver:
    """Resolves trees and tree files against the files on disk and open documents.

    ``overrides`` maps paths of included files to the in-memory trees that stand for
    them (the studio's open, possibly unsaved, documents). ``cache`` (a dict the caller
    keeps, e.g. an editor tab revalidating after every edit) holds parsed files by path,
    reused while their size and modification time are unchanged. ``preparsed`` holds
    files the caller has already read (``validate`` reads each file once).
    """

    def __init__(
        self,
        registry: Registry,
        overrides: Mapping[str, TreeData] | None = None,
        cache: ParseCache | None = None,
        preparsed: Mapping[str, Located] | None = None,
    ) -> None:
        self.registry = registry
        self.overrides = {file_key(p): t for p, t in (overrides or {}).items()}
        self.cache = cache
        self.preparsed = dict(preparsed or {})

    def _parse(self, name: str) -> Located:
        """The parsed file ``name`` (from the cache while it is unchanged on disk)."""
        if name in self.preparsed:
            return self.preparsed[name]
        if self.cache is None:
            return load_located(name)
        try:
            info = os.stat(name)
        except OSError:
            return load_located(name)  # reports why, located
        stamp = (info.st_mtime_ns, info.st_size)
        found = self.cache.get(name)
        if found is not None and found[0] == stamp:
            return found[1]
        located = load_located(name)
        self.cache[name] = (stamp, located)
        return located

    # -- entry points ---------------------------------------------------------------

    def resolve_file(self, path: str | os.PathLike[str]) -> Resolved:
        """A tree file and everything it includes."""
        name = os.fspath(path)
        try:
            result = self._file(name, ())
        except LoadError as exc:
            return Resolved(None, None, exc.problems)
        return self._finish(result)

    def resolve_tree(self, tree: TreeData) -> Resolved:
        """An in-memory tree (its ``source`` locates its SubTree files), e.g. an open
        document: its own problems by node id, its includes' at their place."""
        name = tree.source or "<tree>"
        chain: Chain = ((file_key(tree.source), name),) if tree.source else ()

        def check(profiles: tuple[str, ...]) -> list[Problem]:
            return self._check(tree, name, profiles)

        return self._finish(self._resolve(tree, name, {}, chain, check))

    # -- internals ------------------------------------------------------------------

    def _finish(self, result: _Result) -> Resolved:
        problems = _unique(result.problems)
        expanded: TreeData | None = None
        if not problems and result.tree is not None and result.root is not None:
            expanded = TreeData(
                name=result.tree.name,
                root=result.root,
                description=result.tree.description,
                steering={name: value for name, (value, _) in result.steering.items()},
                extras=dict(result.tree.extras),
                source=result.tree.source,
            )
        return Resolved(
            result.tree,
            expanded,
            problems,
            tuple(dict.fromkeys(result.files)),
            result.subtrees,
            result.broken,
        )

    def _check(self, tree: TreeData, name: str, profiles: tuple[str, ...]) -> list[Problem]:
        return validate_tree(tree, self.registry, name, included_profiles=profiles)

    def _file(self, name: str, chain: Chain) -> _Result:
        """Resolve the file ``name`` (raises :class:`LoadError` if it cannot be parsed)."""
        key = file_key(name)
        override = self.overrides.get(key)
        if override is not None:
            tree = override.clone()
            tree.source = name

            def check_memory(profiles: tuple[str, ...]) -> list[Problem]:
                return self._check(tree, name, profiles)

            return self._resolve(tree, name, {}, (*chain, (key, name)), check_memory)
        located = self._parse(name)
        first, problems = read_located_tree(located, self.registry)
        if first is None:
            return _Result(None, None, problems, {}, [])
        first.source = name

        def check_file(profiles: tuple[str, ...]) -> list[Problem]:
            return read_located_tree(located, self.registry, profiles)[1]

        return self._resolve(
            first, name, _raw_positions(located), (*chain, (key, name)), check_file
        )

    def _resolve(
        self,
        tree: TreeData,
        name: str,
        positions: dict[str, tuple[int, int]],
        chain: Chain,
        check: Callable[[tuple[str, ...]], list[Problem]],
    ) -> _Result:
        """Resolve every SubTree node of ``tree`` (the file ``name``, reached through
        ``chain`` of file keys, itself last), then check the tree itself."""
        problems: list[Problem] = []
        steering: dict[str, tuple[Any, str]] = {
            p: (v, name) for p, v in tree.steering.items() if isinstance(p, str)
        }
        files: list[str] = []
        subtrees: dict[str, NodeData] = {}
        broken: dict[str, list[Problem]] = {}
        for node in subtree_nodes(tree):
            file = node.params.get("file") if isinstance(node.params, dict) else None
            if not isinstance(file, str):
                continue  # the parameter check reports it
            line, column = positions.get(node.id, (0, 0))

            def at(
                message: str, node: NodeData = node, line: int = line, column: int = column
            ) -> Problem:
                return Problem(name, line, column, message, node.id, "params.file")

            child, found = self._reference(tree, name, file, chain, at)
            problems.extend(found)
            mine = [p for p in found if p.node_id == node.id and p.file == name]
            if child is None:
                broken[node.id] = mine or found[:1]
                continue
            files.extend(child.files)
            for profile, (value, origin) in child.steering.items():
                known = steering.get(profile)
                if known is None:
                    steering[profile] = (value, origin)
                elif known[0] != value:
                    clash = at(
                        f"steering profile '{profile}' is defined differently in "
                        f"{known[1]} and {origin}"
                    )
                    problems.append(clash)
                    mine.append(clash)
            if child.root is None:
                broken[node.id] = mine or [at(f"subtree file '{file}' is invalid")]
                continue
            if mine:
                broken[node.id] = mine
            subtrees[node.id] = prefixed(child.root, node.id)
        own = check(tuple(p for p in steering if p not in tree.steering))
        problems = own + problems
        root: NodeData | None = None
        if not problems:
            root = tree.root.clone()
            for node in root.walk():
                if node.type == SUBTREE and node.id in subtrees:
                    node.children = [subtrees[node.id].clone()]
        return _Result(tree, root, problems, steering, files, subtrees, broken)

    def _reference(
        self, tree: TreeData, name: str, file: str, chain: Chain, at: Callable[[str], Problem]
    ) -> tuple[_Result | None, list[Problem]]:
        """The resolution of one SubTree reference, or None and the problems at the node."""
        if not file.strip():
            return None, [at("'file' must name a tree file, e.g. common/flee.yaml")]
        if os.path.isabs(file) or file.startswith(("/", "\\")) or file[1:3] in (":/", ":\\"):
            return None, [
                at(
                    f"subtree file '{file}' is an absolute path; write it relative to this "
                    "file's folder"
                )
            ]
        if "\\" in file:
            return None, [at(f"subtree file '{file}' must use '/' as the folder separator")]
        if tree.source is None and name == "<tree>":
            return None, [
                at(
                    f"subtree file '{file}' cannot be found: this tree has not been saved "
                    "to a file yet"
                )
            ]
        target = referenced_path(name, file)
        key = file_key(target)
        keys = [k for k, _ in chain]
        if key in keys:
            names = [shown for _, shown in chain[keys.index(key) :]]
            return None, [at("subtree cycle: " + " -> ".join([*names, target]))]
        if key not in self.overrides and not os.path.exists(target):
            return None, [at(f"subtree file '{file}' not found (looked for {target})")]
        try:
            child = self._file(target, chain)
        except LoadError as exc:
            own = [p for p in exc.problems if p.line == 0]
            if own and len(own) == len(exc.problems):
                reason = own[0].message.removeprefix("cannot read file: ")
                return None, [at(f"cannot read subtree file '{file}': {reason}")]
            return None, [*exc.problems, at(_invalid(file, exc.problems))]
        child.files.insert(0, key)
        if child.tree is None or (child.root is None and child.problems):
            return (child if child.tree is not None else None), [
                *child.problems,
                at(_invalid(file, child.problems)),
            ]
        return child, list(child.problems)


def _invalid(file: str, problems: list[Problem]) -> str:
    if not problems:
        return f"subtree file '{file}' is invalid"
    more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
    return f"subtree file '{file}' is invalid: {problems[0]}{more}"


def _unique(problems: list[Problem]) -> list[Problem]:
    """Problems once each (a file included twice reports its problems once)."""
    return list(dict.fromkeys(problems))


def resolve_document(
    tree: TreeData,
    registry: Registry,
    path: str | os.PathLike[str] | None,
    label: str,
    cache: ParseCache | None = None,
) -> Resolved:
    """An open document's problems and subtrees: ``tree`` as if saved at ``path``
    (``label`` names it in problems when it has no SubTree node to resolve)."""
    if not subtree_nodes(tree):
        return Resolved(tree, None, validate_tree(tree, registry, label))
    source = dataclasses.replace(tree, source=os.fspath(path) if path else None)
    return SubtreeResolver(registry, cache=cache).resolve_tree(source)


def resolve_file(
    path: str | os.PathLike[str],
    registry: Registry,
    overrides: Mapping[str, TreeData] | None = None,
) -> Resolved:
    """A tree file with its SubTree references resolved (see :class:`Resolved`)."""
    return SubtreeResolver(registry, overrides).resolve_file(path)


def resolve_tree(
    tree: TreeData, registry: Registry, overrides: Mapping[str, TreeData] | None = None
) -> Resolved:
    """An in-memory tree with its SubTree references resolved against ``tree.source``."""
    return SubtreeResolver(registry, overrides).resolve_tree(tree)
