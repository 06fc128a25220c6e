"""Load YAML into plain Python data while remembering where every value came from.

Only plain data is accepted: mappings, sequences, strings, numbers, booleans and null.
Aliases and anchors, explicit tags (``!!python/...`` or any other), merge keys, duplicate
keys, several documents, nesting deeper than :data:`MAX_DEPTH`, more than
:data:`MAX_EVENTS` YAML nodes, inputs over :data:`MAX_BYTES` and invalid UTF-8 are refused
with a located :class:`~btstudio.yamlio.problem.Problem`.

Why it is safe and fast: the file is read as a stream of parser *events* (libyaml's C
parser when PyYAML has it, else PyYAML's pure-Python one) and this module builds the data
itself in one pass, without recursion. Nothing in a file can make us construct an object
or run code: the only values ever made are None, bool, int, float and str. Limits are
checked while streaming, so a hostile file is refused at the first offending event,
before any data is built from it.

Plain scalars mean what the YAML 1.2 core schema says (:func:`resolve_core`), so any
JSON file reads as JSON means it: only ``true``/``false`` are booleans (``yes``, ``on``,
``off`` and ``no`` are text), ``1e-05`` is a float, ``010`` is ten, ``~``/``null``/empty
are null, ``.inf``/``.nan`` are floats (refused later by every format's number rule).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import yaml

from btstudio.yamlio.problem import LoadError, Problem
from btstudio.yamlio.regular import read_regular

MAX_DEPTH = 128
MAX_BYTES = 4 * 1024 * 1024
MAX_EVENTS = 100_000  # a 3,000-node tree has ~45,000
_CACHE_SIZE = 20_000

# A key path: the mapping keys and sequence indices from the document root to a value
# (never a file path; that is pathlib.Path).
KeyPath = tuple[str | int, ...]

_NULL = "tag:yaml.org,2002:null"
_STR = "tag:yaml.org,2002:str"
_INT = "tag:yaml.org,2002:int"
_MERGE = "tag:yaml.org,2002:merge"
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_PLAIN_SCALAR_TAGS = {
    _NULL,
    "tag:yaml.org,2002:bool",
    _INT,
    "tag:yaml.org,2002:float",
    _STR,
}
_BOOL = "tag:yaml.org,2002:bool"
_FLOAT = "tag:yaml.org,2002:float"
_RAW_TAGS = {_NULL, _BOOL}

# YAML 1.2 core schema (spec 1.2.2, 10.3.2): what a plain scalar means. Only true/false
# are booleans (``yes``, ``on``, ``no`` are text), ``1e-05`` is a float (as in JSON), a
# leading 0 is decimal, dates and ``1_000`` stay text. ``<<`` keeps its own tag only so
# that merge keys are still refused by name.
_CORE_NULL = re.compile(r"(?:~|null|Null|NULL|)\Z")
_CORE_BOOL = {"true": True, "True": True, "TRUE": True, "false": False, "False": False,
              "FALSE": False}  # fmt: skip
_CORE_INT = re.compile(r"[-+]?[0-9]+\Z|0o[0-7]+\Z|0x[0-9a-fA-F]+\Z")
_CORE_FLOAT = re.compile(
    r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?\Z"
    r"|[-+]?\.(?:inf|Inf|INF)\Z|\.(?:nan|NaN|NAN)\Z"
)


def resolve_core(text: str) -> str:
    """The YAML 1.2 core-schema tag of the plain scalar ``text``."""
    if text in _CORE_BOOL:
        return _BOOL
    if _CORE_NULL.match(text):
        return _NULL
    if _CORE_INT.match(text):
        return _INT
    if _CORE_FLOAT.match(text):
        return _FLOAT
    if text == "<<":
        return _MERGE
    return _STR


def _core_value(tag: str, text: str) -> Any:
    """The value of a scalar of core-schema ``tag`` (str, timestamp and merge excluded)."""
    if tag == _NULL:
        return None
    if tag == _BOOL:
        return _CORE_BOOL[text]
    if tag == _INT:
        if text.startswith(("0o", "0x")):
            return int(text[2:], 8 if text[1] == "o" else 16)
        return int(text)
    if text.lstrip("+-").lower() == ".inf":
        return float("-inf") if text.startswith("-") else float("inf")
    if text.lower() == ".nan":
        return float("nan")
    return float(text)


_COLLECTION_TAGS = {None, "!", "tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"}

#: The event source: libyaml's C parser when available (about 10x faster).
_PARSER_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@dataclass
class Located:
    """Plain data loaded from a file plus the source position of every value and key.

    ``marks[path]`` is the 1-based ``(line, column)`` of the value at ``path`` (a tuple
    of mapping keys and sequence indices); ``key_marks[path]`` the position of the key
    that holds it. :meth:`where` falls back to the nearest enclosing value. ``raw[path]``
    is the source text of plain scalars YAML read as a boolean or null (``yes``, ``off``,
    ``~``), so messages can say "put it in quotes" when text was meant.
    """

    data: Any
    file: str
    marks: dict[KeyPath, tuple[int, int]] = field(default_factory=dict)
    key_marks: dict[KeyPath, tuple[int, int]] = field(default_factory=dict)
    raw: dict[KeyPath, str] = field(default_factory=dict)

    def where(self, path: KeyPath, key: bool = False) -> tuple[int, int]:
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
        self,
        path: KeyPath,
        message: str,
        node_id: str | None = None,
        key: bool = False,
        field: str | None = None,
    ) -> Problem:
        """A :class:`Problem` located at ``path`` in this file."""
        line, column = self.where(path, key=key)
        return Problem(self.file, line, column, message, node_id, field)

    def sub(self, path: KeyPath) -> Located:
        """A view of the value at ``path`` whose marks are relative to it."""
        n = len(path)
        value: Any = self.data
        for step in path:
            value = value[step]
        marks = {p[n:]: m for p, m in self.marks.items() if p[:n] == tuple(path)}
        keys = {p[n:]: m for p, m in self.key_marks.items() if p[:n] == tuple(path)}
        raw = {p[n:]: t for p, t in self.raw.items() if p[:n] == tuple(path)}
        return Located(value, self.file, marks, keys, raw)

    def as_written(self, path: KeyPath) -> str:
        """How the value at ``path`` reads to a person: its source text for YAML's
        implicit booleans and nulls (``yes``, ``~``), else its ``repr``."""
        if path in self.raw:
            return self.raw[path]
        value: Any = self.data
        try:
            for step in path:
                value = value[step]
        except (KeyError, IndexError, TypeError):
            return "?"
        return repr(value)


def _tag(tag: str) -> str:
    return tag.replace("tag:yaml.org,2002:", "!!")


def _mark(mark: Any) -> tuple[int, int]:
    if mark is None:
        return (1, 1)
    return (mark.line + 1, mark.column + 1)


def load_located(path: str | os.PathLike[str], display_name: str | None = None) -> Located:
    """Read and safely parse the YAML file at ``path``; raise :class:`LoadError` if bad."""
    name = display_name or os.fspath(path)
    raw = read_regular(path, MAX_BYTES, name)  # a FIFO, device or folder: refused, located
    return loads_located(raw, name)


def _decode(raw: bytes, name: str) -> str:
    if len(raw) > MAX_BYTES:
        raise LoadError([Problem(name, 0, 0, f"input over {MAX_BYTES} bytes is not accepted")])
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise LoadError([Problem(name, 1, 1, "file is UTF-16 encoded; files must be UTF-8")])
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        line_start = before.rfind(b"\n") + 1
        column = len(before[line_start:].decode("utf-8", errors="replace")) + 1
        bad = raw[exc.start]
        raise LoadError(
            [Problem(name, line, column, f"invalid UTF-8 byte 0x{bad:02x}; files must be UTF-8")]
        ) from None
    return text.removeprefix("\ufeff")


class _Frame:
    """An open mapping or sequence while streaming: its value, path and pending key."""

    __slots__ = ("value", "path", "key", "has_key")

    def __init__(self, value: dict[Any, Any] | list[Any], path: KeyPath) -> None:
        self.value = value
        self.path = path
        self.key: Any = None
        self.has_key = False


class _Builder:
    """Builds plain data plus marks from a stream of parser events, without recursion."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.result = Located(None, name)
        self.stack: list[_Frame] = []
        self.cache: dict[tuple[str, Any], tuple[str, Any]] = {}
        self.documents = 0
        self.done = False

    def fail(self, mark: Any, message: str) -> LoadError:
        line, col = _mark(mark)
        return LoadError([Problem(self.name, line, col, message)])

    def run(self, events: Iterator[Any]) -> Located:
        for count, event in enumerate(events, 1):
            if count > MAX_EVENTS:
                raise self.fail(event.start_mark, f"file has more than {MAX_EVENTS} YAML nodes")
            if type(event) is yaml.ScalarEvent:  # the hot path: most events are scalars
                self.scalar(event)
            else:
                self.feed(event)
        if not self.done:
            self.result.marks.setdefault((), (1, 1))
        return self.result

    def feed(self, event: Any) -> None:
        if isinstance(event, yaml.AliasEvent):
            raise self.fail(event.start_mark, f"YAML alias '*{event.anchor}' is not allowed")
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            raise self.fail(event.start_mark, f"YAML anchor '&{anchor}' is not allowed")
        if isinstance(event, yaml.DocumentStartEvent):
            self.documents += 1
            if self.documents > 1:
                raise self.fail(event.start_mark, "expected one YAML document, found several")
        elif isinstance(event, yaml.MappingStartEvent | yaml.SequenceStartEvent):
            self.open(event)
        elif isinstance(event, yaml.MappingEndEvent | yaml.SequenceEndEvent):
            frame = self.stack.pop()
            self.place(frame.value)

    def child_path(self, mark: Any, is_scalar: bool) -> KeyPath | None:
        """Key path of the value about to be placed, or None when it is a mapping key."""
        if not self.stack:
            return ()
        top = self.stack[-1]
        if isinstance(top.value, list):
            return (*top.path, len(top.value))
        if not top.has_key:
            if not is_scalar:
                raise self.fail(mark, "mapping keys must be plain scalars")
            return None
        return (*top.path, top.key)

    def open(self, event: Any) -> None:
        if event.tag not in _COLLECTION_TAGS:
            raise self.fail(
                event.start_mark, f"tag '{_tag(event.tag)}' is not allowed (plain YAML data only)"
            )
        if len(self.stack) >= MAX_DEPTH:
            raise self.fail(event.start_mark, f"nesting deeper than {MAX_DEPTH} levels")
        path = self.child_path(event.start_mark, is_scalar=False)
        assert path is not None
        self.result.marks[path] = _mark(event.start_mark)
        value: dict[Any, Any] | list[Any] = {} if isinstance(event, yaml.MappingStartEvent) else []
        self.stack.append(_Frame(value, path))

    def construct(self, tag: str, text: str, mark: Any) -> Any:
        """The value of a scalar with resolved ``tag``; only safe scalar types exist."""
        if tag in (_STR, _TIMESTAMP):  # dates stay text: no format needs datetime
            return text
        if tag == _MERGE:
            raise self.fail(mark, "YAML merge keys '<<' are not allowed")
        if tag not in _PLAIN_SCALAR_TAGS:
            raise self.fail(mark, f"tag '{_tag(tag)}' is not allowed (plain YAML data only)")
        try:
            return _core_value(tag, text)
        except ValueError:  # e.g. Python's limit on the digits of an int
            shown = text if len(text) <= 20 else f"{text[:20]}..."
            raise self.fail(mark, f"cannot read the number {shown!r}") from None

    def scalar(self, event: Any) -> None:
        mark = event.start_mark
        text = event.value
        explicit = event.tag
        if explicit is None or explicit == "!":
            key = (text, event.implicit)
            cached = self.cache.get(key)
            if cached is None:
                tag = resolve_core(text) if event.implicit[0] else _STR
                cached = (tag, self.construct(tag, text, mark))
                if len(self.cache) < _CACHE_SIZE:
                    self.cache[key] = cached
            tag, value = cached
        else:
            resolved = resolve_core(text)
            fits = resolved == explicit or (explicit == _FLOAT and resolved == _INT)
            if explicit in _RAW_TAGS | {_INT, _FLOAT} and not fits:
                shown = text if len(text) <= 20 else f"{text[:20]}..."
                raise self.fail(mark, f"{shown!r} is not a valid '{_tag(explicit)}'")
            tag, value = explicit, self.construct(explicit, text, mark)
            if tag == _FLOAT:
                value = float(value)
        position = (mark.line + 1, mark.column + 1)
        stack = self.stack
        if stack:
            top = stack[-1]
            if type(top.value) is list:
                path: KeyPath = (*top.path, len(top.value))
            elif not top.has_key:
                self.key(top, value, mark, position)
                return
            else:
                path = (*top.path, top.key)
        else:
            path = ()
        self.result.marks[path] = position
        if explicit is None and tag in _RAW_TAGS:
            self.result.raw[path] = text or "(empty)"
        self.place(value)

    def key(self, top: _Frame, value: Any, mark: Any, position: tuple[int, int]) -> None:
        """A scalar in key position of the open mapping ``top``."""
        assert isinstance(top.value, dict)
        if value in top.value:
            first, _ = self.result.key_marks.get((*top.path, value), (0, 0))
            raise self.fail(mark, f"duplicate key '{value}' (first given on line {first})")
        top.key = value
        top.has_key = True
        self.result.key_marks[(*top.path, value)] = position

    def place(self, value: Any) -> None:
        """Store a finished value in its parent (or as the document's data)."""
        if not self.stack:
            self.result.data = value
            self.done = True
            return
        top = self.stack[-1]
        if isinstance(top.value, list):
            top.value.append(value)
        else:
            top.value[top.key] = value
            top.key = None
            top.has_key = False


def _yaml_message(exc: yaml.MarkedYAMLError, text: str) -> str:
    """PyYAML's / libyaml's error text, naming the offending character where it helps."""
    what = exc.problem or exc.context or "invalid YAML"
    if exc.context and exc.problem:
        what = f"{exc.problem} ({exc.context})"
    if "maximum nesting depth" in what:
        return f"nesting deeper than {MAX_DEPTH} levels"
    mark = exc.problem_mark
    if mark is not None and "cannot start any token" in what:
        lines = text.split("\n")
        if mark.line < len(lines) and mark.column < len(lines[mark.line]):
            char = lines[mark.line][mark.column]
            if char == "\t":
                return "tab character found; YAML indentation must use spaces"
            what = f"character {char!r} cannot start any token"
    return f"invalid YAML: {what}"


def loads_located(source: bytes | str, name: str = "<string>") -> Located:
    """Safely parse YAML text or bytes; raise :class:`LoadError` with located problems."""
    text = _decode(source, name) if isinstance(source, bytes) else source.removeprefix("\ufeff")
    if len(text) > MAX_BYTES:
        raise LoadError([Problem(name, 0, 0, f"input over {MAX_BYTES} bytes is not accepted")])
    builder = _Builder(name)
    try:
        return builder.run(yaml.parse(text, Loader=_PARSER_LOADER))
    except yaml.MarkedYAMLError as exc:
        line, col = _mark(exc.problem_mark or exc.context_mark)
        raise LoadError([Problem(name, line, col, _yaml_message(exc, text))]) from None
    except yaml.reader.ReaderError as exc:
        before = text[: exc.position]
        line = before.count("\n") + 1
        column = exc.position - (before.rfind("\n") + 1) + 1
        code = exc.character if isinstance(exc.character, int) else ord(str(exc.character)[:1])
        raise LoadError(
            [Problem(name, line, column, f"invalid YAML: character U+{code:04X} is not allowed")]
        ) from None
    except yaml.YAMLError as exc:
        message = " ".join(str(exc).split())
        raise LoadError([Problem(name, 1, 1, f"invalid YAML: {message}")]) from None
