"""Tree files (FORMATS.md §1): the one import for loading, saving, validating and schema.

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

from btstudio.doc.tree_load import (
    load_tree,
    loads_tree,
    read_located_tree,
    read_tree,
    validate_tree_file,
)
from btstudio.doc.tree_save import dump_tree, save_tree, tree_to_data
from btstudio.doc.tree_schema import SCHEMA_PATH, schema_text, shipped_tree_schema, tree_schema
from btstudio.doc.tree_validate import ID_PATTERN, valid_id, validate_tree

__all__ = [
    "ID_PATTERN",
    "SCHEMA_PATH",
    "dump_tree",
    "load_tree",
    "loads_tree",
    "read_located_tree",
    "read_tree",
    "save_tree",
    "schema_text",
    "shipped_tree_schema",
    "tree_schema",
    "tree_to_data",
    "valid_id",
    "validate_tree",
    "validate_tree_file",
]
