"""Tree files (FORMATS.md §1): the one import for loading, saving, validating and schema.

- A file's problems include those of the files its ``SubTree`` nodes name, each at its
  own place (:mod:`btstudio.doc.subtree`); :func:`load_expanded_tree` gives the run-time
  tree (SubTree nodes resolved, ids prefixed), what the engine and ``trace`` run.
- :func:`load_tree` / :func:`loads_tree` raise :class:`~btstudio.yamlio.LoadError` with
  every problem found (``file:line:col: [node 'id'] message``); files are never modified.
- :func:`read_tree` returns ``(tree or None, problems)`` for an editor that opens a file
  with problems anyway.
- :func:`dump_tree` / :func:`save_tree` write the canonical layout (see
  :mod:`btstudio.doc.tree_save`); load -> save of a saved file is byte-identical.
- :func:`validate_tree` is the in-memory validator of the editor's live panel: the same
  checks as loading, problems carry ``node_id`` and ``field``.
- :func:`tree_schema` is the JSON Schema (draft 2020-12) for a registry;
  :func:`shipped_tree_schema` the copy shipped in the package for the default registry.
"""

from __future__ import annotations

import os

from btstudio.doc.subtree import Resolved, SubtreeResolver, resolve_file, resolve_tree
from btstudio.doc.tree_data import TreeData
from btstudio.doc.tree_load import FileLocator, loads_tree, read_located_tree
from btstudio.doc.tree_save import dump_tree, save_tree, tree_to_data
from btstudio.doc.tree_schema import SCHEMA_PATH, schema_text, shipped_tree_schema, tree_schema
from btstudio.doc.tree_validate import (
    ID_PATTERN,
    condition_warnings,
    node_paths,
    valid_id,
    validate_tree,
)
from btstudio.registry import Registry
from btstudio.yamlio import LoadError, Located, Problem, load_located

__all__ = [
    "ID_PATTERN",
    "SCHEMA_PATH",
    "Resolved",
    "dump_tree",
    "load_expanded_tree",
    "load_tree",
    "loads_tree",
    "read_located_tree",
    "read_tree",
    "resolve_file",
    "resolve_tree",
    "save_tree",
    "schema_text",
    "shipped_tree_schema",
    "tree_schema",
    "tree_to_data",
    "valid_id",
    "validate_tree",
    "validate_tree_file",
]


def read_tree(
    path: str | os.PathLike[str], registry: Registry
) -> tuple[TreeData | None, list[Problem]]:
    """The tree as written (``None`` if unreadable) and every problem of the file and of
    the files it includes; for an editor that opens a file with problems anyway."""
    resolved = resolve_file(path, registry)
    return resolved.tree, resolved.problems


def load_tree(path: str | os.PathLike[str], registry: Registry) -> TreeData:
    """The tree as written (SubTree nodes are leaves); :class:`LoadError` with every
    problem of the file and of the files it includes. The files are never modified."""
    resolved = resolve_file(path, registry)
    if resolved.problems or resolved.tree is None:
        resolved.raise_problems()
    assert resolved.tree is not None
    return resolved.tree


def load_expanded_tree(path: str | os.PathLike[str], registry: Registry) -> TreeData:
    """The run-time tree of a file: SubTree nodes resolved (FORMATS.md §2.1)."""
    return resolve_file(path, registry).raise_problems()


def validate_tree_file(
    path: str | os.PathLike[str], registry: Registry, located: Located | None = None
) -> list[Problem]:
    """Every problem of the tree file at ``path`` and of the files it includes
    (``btstudio validate``'s ``tree/1``), then its warnings (severity ``warning``:
    constant conditions); ``located`` is the file already parsed, so it is not read
    again."""
    if located is None:
        try:
            located = load_located(path)
        except LoadError as exc:
            return exc.problems
    resolved = SubtreeResolver(registry, preparsed={os.fspath(path): located}).resolve_file(path)
    if resolved.tree is None:
        return resolved.problems
    locator = FileLocator(located)
    locator.paths = node_paths(resolved.tree)
    return resolved.problems + condition_warnings(resolved.tree, registry, locator)
