"""Writing tree files: one canonical, readable YAML text per tree.

Key order (fixed, so diffs stay small):

- top level: ``btstudio``, ``name``, ``description``, ``root``, ``steering``, then the
  ``x-`` keys in the order they are held;
- node: ``id``, ``type``, ``name``, ``params``, ``ui``, ``x-`` keys, then ``children``
  last, so a node's own data always sits above its subtree.

Empty optional parts (no name, no params, no ui, no children) are left out. Mappings are
written in block style with two-space indents; short lists of plain values in flow style
(``statuses: [RUNNING, SUCCESS]``); multi-line text as a literal block (``|``), long
one-line text folded (``>-``) near 90 columns. Strings that any YAML reader could take
for something else (``yes``, ``1.0``, ``null``, ``1e3``, ``0o17``) are quoted; the single
letters ``y``/``n`` stay plain (no current YAML reader takes them for booleans, and ``ui``
positions use ``x``/``y`` keys). Parameters, ``ui`` and ``steering`` keep their own key
order. Comments of a hand-written file are not kept.

Writing is deterministic, so load -> save of a saved file is byte-identical.
"""

from __future__ import annotations

import os
import re
from typing import Any

import yaml

from btstudio.doc.tree_data import FORMAT_TAG, NodeData, TreeData
from btstudio.yamlio import atomic_write_text

WIDTH = 88
FLOW_LIST_WIDTH = 72

# Plain scalars that a YAML 1.1 or 1.2 reader (PyYAML, ruamel, editors) would not read
# as text. PyYAML already quotes what *it* would misread; these cover the other readers.
_NOT_TEXT = re.compile(
    r"""(?x)
    ~ | null | Null | NULL
    | yes | Yes | YES | no | No | NO
    | true | True | TRUE | false | False | FALSE | on | On | ON | off | Off | OFF
    | [-+]? [0-9][0-9_]* (:[0-5]?[0-9])*
    | 0o[0-7_]+ | 0x[0-9a-fA-F_]+ | 0b[01_]+
    | [-+]? ( \.[0-9_]+ | [0-9][0-9_]* (\.[0-9_]*)? ) ([eE][-+]?[0-9]+)?
    | [-+]? \. (inf|Inf|INF) | \. (nan|NaN|NAN)
    """
)


class _Dumper(yaml.SafeDumper):
    """Safe dumper: no aliases, indented block sequences, our string and list styles."""

    def ignore_aliases(self, data: Any) -> bool:
        return True

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _is_plain(value: Any) -> bool:
    return (
        value is None
        or isinstance(value, bool | int | float)
        or (isinstance(value, str) and "\n" not in value)
    )


# Long one-line prose (descriptions, docs) is written folded (``>-``) at the line width:
# printable text without runs of spaces, tabs or edge spaces, so folding is lossless.
FOLD_LENGTH = 80
_FOLDABLE = re.compile(r"[^\s](?:[^\s]| (?! ))*[^\s]")

_ODD_BREAKS = ("\r", "\x85", "\u2028", "\u2029")


def _represent_str(dumper: yaml.SafeDumper, data: str) -> yaml.ScalarNode:
    tag = "tag:yaml.org,2002:str"
    odd = any(ch in data for ch in _ODD_BREAKS)
    if (
        "\n" in data
        and data.strip()
        and not odd
        and not any(line.endswith(" ") for line in data.split("\n"))
    ):
        return dumper.represent_scalar(tag, data, style="|")
    if "\n" in data or odd:
        return dumper.represent_scalar(tag, data, style='"')
    if len(data) > FOLD_LENGTH and _FOLDABLE.fullmatch(data):
        return dumper.represent_scalar(tag, data, style=">")
    if _NOT_TEXT.fullmatch(data):
        return dumper.represent_scalar(tag, data, style="'")
    return dumper.represent_scalar(tag, data)


def _represent_list(dumper: yaml.SafeDumper, data: list[Any] | tuple[Any, ...]) -> yaml.Node:
    items = list(data)
    flow = (
        bool(items)
        and all(_is_plain(v) for v in items)
        and (sum(len(str(v)) + 2 for v in items) <= FLOW_LIST_WIDTH)
    )
    if not items:
        flow = True
    return dumper.represent_sequence("tag:yaml.org,2002:seq", items, flow_style=flow)


def _represent_dict(dumper: yaml.SafeDumper, data: dict[Any, Any]) -> yaml.Node:
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=not data)


_Dumper.add_representer(str, _represent_str)
_Dumper.add_representer(list, _represent_list)
_Dumper.add_representer(tuple, _represent_list)
_Dumper.add_representer(dict, _represent_dict)


def node_to_data(node: NodeData) -> dict[str, Any]:
    """A node as plain data in the saved key order (values not yet copied)."""
    out: dict[str, Any] = {"id": node.id, "type": node.type}
    if node.name is not None:
        out["name"] = node.name
    where = f"node '{node.id}'"
    if node.params:
        out["params"] = plain_copy(node.params, f"{where} params")
    if node.ui:
        out["ui"] = plain_copy(node.ui, f"{where} ui")
    for key, value in node.extras.items():
        out[key] = plain_copy(value, f"{where} {key}")
    if node.children:
        out["children"] = [node_to_data(child) for child in node.children]
    return out


def tree_to_data(tree: TreeData) -> dict[str, Any]:
    """A tree as plain data in the saved key order."""
    out: dict[str, Any] = {"btstudio": FORMAT_TAG, "name": tree.name}
    if tree.description is not None:
        out["description"] = tree.description
    out["root"] = node_to_data(tree.root)
    if tree.steering:
        out["steering"] = tree.steering
    for key, value in tree.extras.items():
        out[key] = value
    return out


_PLAIN_HINT = "only text, numbers, booleans, null, lists and mappings can be saved"


def plain_copy(value: Any, where: str) -> Any:
    """``value`` as exactly-typed plain data (tuples become lists, ``int``/``float``/``str``
    subclasses their base type); ``ValueError`` naming ``where`` for anything else."""
    if value is None or type(value) in (bool, int, float, str):
        return value
    if isinstance(value, bool):
        return bool(value)
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value)
    if isinstance(value, str):
        return str(value)
    if isinstance(value, list | tuple):
        return [plain_copy(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, dict):
        out = {}
        for key, item in value.items():
            if not (key is None or isinstance(key, bool | int | float | str)):
                raise ValueError(
                    f"cannot save key {key!r} at {where}: keys must be text or numbers"
                )
            out[plain_copy(key, where)] = plain_copy(item, f"{where}.{key}")
        return out
    raise ValueError(f"cannot save {value!r} at {where}: {_PLAIN_HINT}")


def dump_tree(tree: TreeData) -> str:
    """The tree file text of ``tree`` (deterministic; see the module doc for the layout).

    Raises ``ValueError`` when a value is not plain data (text, number, boolean, null,
    list, mapping) and so could not be read back.
    """
    data = plain_copy(tree_to_data(tree), "the tree")
    try:
        text = yaml.dump(
            data,
            Dumper=_Dumper,
            sort_keys=False,
            default_flow_style=False,
            allow_unicode=True,
            width=WIDTH,
            indent=2,
        )
    except yaml.representer.RepresenterError as exc:
        raise ValueError(f"cannot save {exc.args[1]!r}: {_PLAIN_HINT}") from None
    return text


def save_tree(path: str | os.PathLike[str], tree: TreeData) -> None:
    """Write ``tree`` to ``path`` atomically (a crash never leaves half a file)."""
    atomic_write_text(path, dump_tree(tree))
