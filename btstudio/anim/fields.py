"""Reading typed fields out of a located YAML mapping, collecting located problems.

The species file's ``spine:`` and ``fins:`` sections are parsed with these helpers so
that every bad value is reported as ``file:line:col: message`` and parsing continues
(a designer sees all problems of a file at once, not only the first).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from btstudio.yamlio import Located, Problem

Path = tuple[str | int, ...]


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _dotted(path: Path) -> str:
    return ".".join(str(p) for p in path)


class FieldReader:
    """Reads fields of the mapping at ``path`` in ``located``; problems accumulate."""

    def __init__(self, located: Located, path: Path, allowed: Iterable[str]) -> None:
        self.located = located
        self.path = tuple(path)
        self.problems: list[Problem] = []
        self.data: dict[str, Any] = {}
        value: Any = located.data
        try:
            for step in self.path:
                value = value[step]
        except (KeyError, IndexError, TypeError):
            value = None
        if value is None:
            return
        if not isinstance(value, dict):
            self.fail(self.path, f"'{_dotted(self.path)}' must be a mapping")
            return
        self.data = value
        names = list(allowed)
        for key in value:
            if key not in names:
                self.problems.append(
                    located.problem(
                        (*self.path, key),
                        f"unknown key '{key}' in '{_dotted(self.path)}'"
                        f" (expected one of: {', '.join(names)})",
                        key=True,
                    )
                )

    def fail(self, path: Path, message: str) -> None:
        self.problems.append(self.located.problem(path, message))

    def sub(self, key: str, allowed: Iterable[str]) -> FieldReader:
        """A reader for the nested mapping under ``key``; its problems join ours."""
        reader = FieldReader(self.located, (*self.path, key), allowed)
        if key not in self.data:
            reader.data = {}
        self.problems.extend(reader.problems)
        reader.problems = self.problems
        return reader

    def number(
        self,
        key: str,
        default: float,
        lo: float | None = None,
        hi: float | None = None,
        lo_open: bool = False,
    ) -> float:
        """A finite number within ``[lo, hi]`` (``(lo, hi]`` when ``lo_open``)."""
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        name = _dotted(where)
        if not _is_number(value):
            self.fail(where, f"'{name}' must be a number, got {value!r}")
            return default
        low_bad = lo is not None and (value <= lo if lo_open else value < lo)
        if low_bad or (hi is not None and value > hi):
            self.fail(where, f"'{name}' must be in {_range(lo, hi, lo_open)}, got {value!r}")
            return default
        return float(value)

    def integer(self, key: str, default: int, lo: int, hi: int) -> int:
        """An integer within ``[lo, hi]``."""
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
            self.fail(where, f"'{_dotted(where)}' must be an integer {lo}..{hi}, got {value!r}")
            return default
        return value

    def boolean(self, key: str, default: bool) -> bool:
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        if not isinstance(value, bool):
            self.fail(where, f"'{_dotted(where)}' must be true or false, got {value!r}")
            return default
        return value

    def choice(self, key: str, default: str, choices: tuple[str, ...]) -> str:
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        if value not in choices:
            options = ", ".join(choices)
            self.fail(where, f"'{_dotted(where)}' must be one of {options}, got {value!r}")
            return default
        return str(value)

    def numbers(
        self,
        key: str,
        default: tuple[float, ...],
        lo: float | None = None,
        hi: float | None = None,
        length: int | None = None,
        lo_open: bool = False,
    ) -> tuple[float, ...]:
        """A list of numbers (exactly ``length`` of them if given), each in range."""
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        name = _dotted(where)
        if not isinstance(value, list) or not value:
            self.fail(where, f"'{name}' must be a list of numbers, got {value!r}")
            return default
        if length is not None and len(value) != length:
            self.fail(where, f"'{name}' must have {length} numbers, got {len(value)}")
            return default
        out: list[float] = []
        for i, item in enumerate(value):
            low_bad = lo is not None and _is_number(item) and (item <= lo if lo_open else item < lo)
            high_bad = hi is not None and _is_number(item) and item > hi
            if not _is_number(item) or low_bad or high_bad:
                self.fail(
                    (*where, i),
                    f"'{name}[{i}]' must be a number in {_range(lo, hi, lo_open)}, got {item!r}",
                )
                return default
            out.append(float(item))
        return tuple(out)


def _range(lo: float | None, hi: float | None, lo_open: bool) -> str:
    left = "(" if lo_open else "["
    low = "-inf" if lo is None else f"{lo:g}"
    high = "inf" if hi is None else f"{hi:g}"
    return f"{left}{low}, {high}]"
