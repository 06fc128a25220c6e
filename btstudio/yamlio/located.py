"""Load YAML into plain Python data while remembering where every value came from.

Only plain data is accepted: mappings, sequences, strings, numbers, booleans and null.
Aliases and anchors, explicit tags (``!!python/...`` or any other), duplicate keys,
nesting deeper than :data:`MAX_DEPTH`, files over :data:`MAX_BYTES` and invalid UTF-8 are
refused with a located :class:`~btstudio.yamlio.problem.Problem`. Nothing in a file can
make us construct an object or run code: scalars are built by PyYAML's *safe*
constructor, everything else by this module.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import yaml

from btstudio.yamlio.problem import LoadError, Problem

MAX_DEPTH = 64
MAX_BYTES = 4 * 1024 * 1024
MAX_EVENTS = 500_000

Path = tuple[str | int, ...]

_PLAIN_SCALAR_TAGS = {
    "tag:yaml.org,2002:null",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:str",
}
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"


@dataclass
class Located:
    """Plain data loaded from a file plus the source position of every value and key.

    ``marks[path]`` is the 1-based ``(line, column)`` of the value at ``path`` (a tuple
    of mapping keys and sequence indices); ``key_marks[path]`` the position of the key
    that holds it. :meth:`where` falls back to the nearest enclosing value.
    """

    data: Any
    file: str
    marks: dict[Path, tuple[int, int]] = field(default_factory=dict)
    key_marks: dict[Path, tuple[int, int]] = field(default_factory=dict)

    def where(self, path: Path, key: bool = False) -> tuple[int, int]:
        """Source position of ``path`` (of its key when ``key``), else of its parent."""
        probe = tuple(path)
        if key and probe in self.key_marks:
            return self.key_marks[probe]
        while True:
            if probe in self.marks:
                return self.marks[probe]
            if not probe:
                return (1, 1)
            probe = probe[:-1]

    def problem(
        self, path: Path, message: str, node_id: str | None = None, key: bool = False
    ) -> Problem:
        """A :class:`Problem` located at ``path`` in this file."""
        line, column = self.where(path, key=key)
        return Problem(self.file, line, column, message, node_id)

    def sub(self, path: Path) -> Located:
        """A view of the value at ``path`` whose marks are relative to it."""
        n = len(path)
        value: Any = self.data
        for step in path:
            value = value[step]
        marks = {p[n:]: m for p, m in self.marks.items() if p[:n] == tuple(path)}
        keys = {p[n:]: m for p, m in self.key_marks.items() if p[:n] == tuple(path)}
        return Located(value, self.file, marks, keys)


def _tag(tag: str) -> str:
    return tag.replace("tag:yaml.org,2002:", "!!")


def _mark(mark: yaml.Mark | None) -> tuple[int, int]:
    if mark is None:
        return (1, 1)
    return (mark.line + 1, mark.column + 1)


def load_located(path: str | os.PathLike[str], display_name: str | None = None) -> Located:
    """Read and safely parse the YAML file at ``path``; raise :class:`LoadError` if bad."""
    name = display_name or os.fspath(path)
    try:
        size = os.path.getsize(path)
        if size > MAX_BYTES:
            raise LoadError(
                [Problem(name, 0, 0, f"file is {size} bytes; at most {MAX_BYTES} are accepted")]
            )
        with open(path, "rb") as handle:
            raw = handle.read(MAX_BYTES + 1)
    except OSError as exc:
        raise LoadError([Problem(name, 0, 0, f"cannot read file: {exc.strerror}")]) from None
    return loads_located(raw, name)


def _decode(raw: bytes, name: str) -> str:
    if len(raw) > MAX_BYTES:
        raise LoadError([Problem(name, 0, 0, f"input over {MAX_BYTES} bytes is not accepted")])
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        column = len(before) - (before.rfind(b"\n") + 1) + 1
        bad = raw[exc.start]
        raise LoadError(
            [Problem(name, line, column, f"invalid UTF-8 byte 0x{bad:02x}; files must be UTF-8")]
        ) from None
    return text.removeprefix("\ufeff")


def _check_events(text: str, name: str) -> None:
    """Refuse aliases, anchors, over-deep nesting and huge inputs before composing."""
    depth = 0
    count = 0
    documents = 0
    for event in yaml.parse(text, Loader=yaml.SafeLoader):
        count += 1
        if count > MAX_EVENTS:
            line, col = _mark(event.start_mark)
            raise LoadError([Problem(name, line, col, "file has too many YAML nodes")])
        if isinstance(event, yaml.AliasEvent):
            line, col = _mark(event.start_mark)
            raise LoadError(
                [Problem(name, line, col, f"YAML alias '*{event.anchor}' is not allowed")]
            )
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            line, col = _mark(event.start_mark)
            raise LoadError(
                [Problem(name, line, col, f"YAML anchor '&{anchor}' is not allowed")]
            )
        if isinstance(event, yaml.DocumentStartEvent):
            documents += 1
            if documents > 1:
                line, col = _mark(event.start_mark)
                raise LoadError(
                    [Problem(name, line, col, "expected one YAML document, found several")]
                )
        if isinstance(event, yaml.MappingStartEvent | yaml.SequenceStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                line, col = _mark(event.start_mark)
                raise LoadError(
                    [Problem(name, line, col, f"nesting deeper than {MAX_DEPTH} levels")]
                )
        elif isinstance(event, yaml.MappingEndEvent | yaml.SequenceEndEvent):
            depth -= 1


class _Builder:
    """Turns a composed YAML node graph into plain data plus marks."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.constructor = yaml.SafeLoader("")
        self.result = Located(None, name)

    def fail(self, node: yaml.Node, message: str) -> LoadError:
        line, col = _mark(node.start_mark)
        return LoadError([Problem(self.name, line, col, message)])

    def build(self, node: yaml.Node, path: Path) -> Any:
        self.result.marks[path] = _mark(node.start_mark)
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ:
                raise self.fail(node, f"tag '{_tag(node.tag)}' is not allowed (plain YAML data only)")
            return [self.build(item, (*path, i)) for i, item in enumerate(node.value)]
        if isinstance(node, yaml.MappingNode):
            if node.tag != _MAP:
                raise self.fail(node, f"tag '{_tag(node.tag)}' is not allowed (plain YAML data only)")
            out: dict[Any, Any] = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise self.fail(key_node, "mapping keys must be plain scalars")
                if key_node.tag == "tag:yaml.org,2002:merge":
                    raise self.fail(key_node, "YAML merge keys '<<' are not allowed")
                key = self.scalar(key_node)
                if isinstance(key, list | dict):
                    raise self.fail(key_node, "mapping keys must be plain scalars")
                if key in out:
                    raise self.fail(key_node, f"duplicate key '{key}'")
                self.result.key_marks[(*path, key)] = _mark(key_node.start_mark)
                out[key] = self.build(value_node, (*path, key))
            return out
        raise self.fail(node, "unsupported YAML node")  # pragma: no cover - yaml has 3 kinds

    def scalar(self, node: yaml.ScalarNode) -> Any:
        if node.tag == _TIMESTAMP:
            return node.value  # keep dates as text: no format here needs datetime objects
        if node.tag not in _PLAIN_SCALAR_TAGS:
            raise self.fail(node, f"tag '{_tag(node.tag)}' is not allowed (plain YAML data only)")
        return self.constructor.construct_object(node, deep=True)


def loads_located(source: bytes | str, name: str = "<string>") -> Located:
    """Safely parse YAML text or bytes; raise :class:`LoadError` with located problems."""
    text = _decode(source, name) if isinstance(source, bytes) else source
    if len(text) > MAX_BYTES:
        raise LoadError([Problem(name, 0, 0, f"input over {MAX_BYTES} bytes is not accepted")])
    try:
        _check_events(text, name)
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = _mark(mark)
        what = exc.problem or exc.context or "invalid YAML"
        if exc.context and exc.problem:
            what = f"{exc.problem} ({exc.context})"
        raise LoadError([Problem(name, line, col, f"invalid YAML: {what}")]) from None
    except yaml.YAMLError as exc:
        raise LoadError([Problem(name, 1, 1, f"invalid YAML: {exc}")]) from None
    builder = _Builder(name)
    if node is None:
        return Located(None, name, {(): (1, 1)})
    builder.result.data = builder.build(node, ())
    return builder.result
