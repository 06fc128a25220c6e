"""The one field checker: typed values read out of a :class:`Located` document, every bad
value collected as a located :class:`Problem` (``file:line:col: message``).

Every file format reads its fields through here, so they share one rule for numbers:
a number is an ``int`` or ``float`` (never a boolean) that is finite and fits a float,
and a range check holds only for such numbers (NaN is inside no range; the bare
``v < lo or v > hi`` would let it through). Checks append a problem and return ``None``
(or the default) instead of raising, so one pass reports every problem in a file.

- :class:`FieldChecker` checks values by their full key path (the aquarium, events and
  the steering profiles' structure);
- :class:`Section` reads the fields of one mapping with defaults (the species'
  ``spine:`` and ``fins:``); it is what :meth:`FieldChecker.section` returns.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Collection, Iterable
from typing import Any

from btstudio.yamlio.limits import Limit
from btstudio.yamlio.located import KeyPath, Located
from btstudio.yamlio.problem import Problem

FLOAT_MAX = sys.float_info.max


def is_number(value: Any) -> bool:
    """A finite real number as YAML gives it: int or float, not a boolean, not NaN or
    ±inf, and an int small enough to become a float (a 400-digit int is not)."""
    if isinstance(value, bool):
        return False
    if isinstance(value, float):
        return math.isfinite(value)
    return isinstance(value, int) and -FLOAT_MAX <= value <= FLOAT_MAX


def within(
    value: Any, lo: float | None = None, hi: float | None = None, lo_open: bool = False
) -> bool:
    """``value`` is a number (:func:`is_number`) in ``[lo, hi]`` (``(lo, hi]`` when
    ``lo_open``); a missing bound is no bound. Never true for NaN."""
    if not is_number(value):
        return False
    if lo is not None and (value <= lo if lo_open else value < lo):
        return False
    return hi is None or value <= hi


def range_text(lo: float | None, hi: float | None, lo_open: bool = False) -> str:
    """An interval for messages: ``[0, 1]``, ``(0, inf]``."""
    left = "(" if lo_open else "["
    low = "-inf" if lo is None else f"{lo:g}"
    high = "inf" if hi is None else f"{hi:g}"
    return f"{left}{low}, {high}]"


def dotted(path: KeyPath) -> str:
    """``spine.bones`` for the key path ``("spine", "bones")``."""
    return ".".join(str(p) for p in path)


def value_at(located: Located, path: KeyPath) -> Any:
    """The plain value at ``path`` (``None`` when a step is missing)."""
    value: Any = located.data
    for step in path:
        in_map = isinstance(value, dict) and step in value
        in_list = isinstance(value, list) and isinstance(step, int) and 0 <= step < len(value)
        if not (in_map or in_list):
            return None
        value = value[step]
    return value


def type_name(value: Any) -> str:
    """YAML-ish name of a value's type for messages."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "a text"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


class FieldChecker:
    """Collects problems while reading values out of a :class:`Located` document."""

    def __init__(self, located: Located) -> None:
        self.located = located
        self.problems: list[Problem] = []

    def fail(self, path: KeyPath, message: str, key: bool = False) -> None:
        self.problems.append(self.located.problem(path, message, key=key))

    def value(self, path: KeyPath) -> Any:
        """The value at ``path``, which must exist (the caller checked the structure)."""
        data: Any = self.located.data
        for step in path:
            data = data[step]
        return data

    def mapping(
        self,
        path: KeyPath,
        what: str,
        required: Collection[str] = (),
        optional: Collection[str] = (),
    ) -> dict[str, Any] | None:
        """The mapping at ``path``; reports a non-mapping, missing and unknown keys."""
        data = self.value(path)
        if not isinstance(data, dict):
            self.fail(path, f"{what} must be a mapping, got {type_name(data)}")
            return None
        for key in required:
            if key not in data:
                self.fail(path, f"{what} is missing required key '{key}'")
        allowed = set(required) | set(optional)
        for key in data:
            if key not in allowed and not (isinstance(key, str) and key.startswith("x-")):
                expected = ", ".join(sorted(allowed))
                self.fail(
                    (*path, key), f"unknown key '{key}' in {what} (expected: {expected})", key=True
                )
        return data

    def sequence(self, path: KeyPath, what: str) -> list[Any] | None:
        data = self.value(path)
        if not isinstance(data, list):
            self.fail(path, f"{what} must be a list, got {type_name(data)}")
            return None
        return data

    def number(
        self,
        path: KeyPath,
        what: str,
        minimum: float | None = None,
        maximum: float | None = None,
        exclusive_min: bool = False,
    ) -> float | None:
        """A number (:func:`is_number`) within the bounds, as a float."""
        data = self.value(path)
        if not is_number(data):
            self.fail(path, f"{what} must be a number, got {data!r}")
            return None
        value = float(data)
        if minimum is not None and not within(value, minimum, None, exclusive_min):
            op = ">" if exclusive_min else ">="
            self.fail(path, f"{what} must be {op} {minimum:g}, got {value:g}")
            return None
        if maximum is not None and not within(value, None, maximum):
            self.fail(path, f"{what} must be <= {maximum:g}, got {value:g}")
            return None
        return value

    def limited(self, path: KeyPath, what: str, item: Limit) -> float | None:
        """A number inside the documented :class:`~btstudio.yamlio.limits.Limit` ``item``
        (an ``int`` for a count), else a located problem and ``None``."""
        data = self.value(path)
        message = item.problem(data, what)
        if message is not None:
            self.fail(path, message)
            return None
        return int(data) if item.whole else float(data)

    def integer(
        self, path: KeyPath, what: str, minimum: int | None = None, maximum: int | None = None
    ) -> int | None:
        data = self.value(path)
        if isinstance(data, bool) or not isinstance(data, int):
            self.fail(path, f"{what} must be a whole number, got {data!r}")
            return None
        if minimum is not None and data < minimum:
            self.fail(path, f"{what} must be >= {minimum}, got {data}")
            return None
        if maximum is not None and data > maximum:
            shown = data if data <= 10**15 else "a larger number"
            self.fail(path, f"{what} must be <= {maximum}, got {shown}")
            return None
        return int(data)

    def text(self, path: KeyPath, what: str, choices: Collection[str] | None = None) -> str | None:
        data = self.value(path)
        if not isinstance(data, str) or not data.strip():
            self.fail(path, f"{what} must be a non-empty text, got {data!r}")
            return None
        if choices is not None and data not in choices:
            self.fail(path, f"{what} must be one of {', '.join(choices)}, got '{data}'")
            return None
        return data

    def point(self, path: KeyPath, what: str) -> tuple[float, float, float] | None:
        """``[x, y, z]``, three numbers."""
        data = self.value(path)
        if not isinstance(data, list) or len(data) != 3 or not all(is_number(v) for v in data):
            self.fail(path, f"{what} must be a point [x, y, z] of numbers, got {data!r}")
            return None
        return (float(data[0]), float(data[1]), float(data[2]))

    def section(self, path: KeyPath, allowed: Iterable[str]) -> Section:
        """A :class:`Section` reader of the mapping at ``path``; its problems join ours."""
        return Section(self.located, path, allowed, problems=self.problems)


class Section:
    """Reads the fields of the (optional) mapping at ``path``: each read returns the
    value, or the default when the key is absent or its value is bad (then reported)."""

    def __init__(
        self,
        located: Located,
        path: KeyPath,
        allowed: Iterable[str],
        problems: list[Problem] | None = None,
    ) -> None:
        self.located = located
        self.path = tuple(path)
        self.problems: list[Problem] = [] if problems is None else problems
        self.data: dict[str, Any] = {}
        value: Any = value_at(located, self.path)
        if value is None:
            return
        if not isinstance(value, dict):
            self.fail(self.path, f"'{dotted(self.path)}' must be a mapping")
            return
        self.data = value
        names = list(allowed)
        for key in value:
            if key not in names:
                self.problems.append(
                    located.problem(
                        (*self.path, key),
                        f"unknown key '{key}' in '{dotted(self.path)}'"
                        f" (expected one of: {', '.join(names)})",
                        key=True,
                    )
                )

    def fail(self, path: KeyPath, message: str) -> None:
        self.problems.append(self.located.problem(path, message))

    def sub(self, key: str, allowed: Iterable[str]) -> Section:
        """A reader for the nested mapping under ``key``; its problems join ours."""
        reader = Section(self.located, (*self.path, key), allowed, problems=self.problems)
        if key not in self.data:
            reader.data = {}
        return reader

    def number(
        self,
        key: str,
        default: float,
        lo: float | None = None,
        hi: float | None = None,
        lo_open: bool = False,
    ) -> float:
        """A number within ``[lo, hi]`` (``(lo, hi]`` when ``lo_open``)."""
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        name = dotted(where)
        if not is_number(value):
            self.fail(where, f"'{name}' must be a number, got {value!r}")
            return default
        if not within(value, lo, hi, lo_open):
            self.fail(where, f"'{name}' must be in {range_text(lo, hi, lo_open)}, got {value!r}")
            return default
        return float(value)

    def integer(self, key: str, default: int, lo: int, hi: int) -> int:
        """An integer within ``[lo, hi]``."""
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
            self.fail(where, f"'{dotted(where)}' must be an integer {lo}..{hi}, got {value!r}")
            return default
        return value

    def boolean(self, key: str, default: bool) -> bool:
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        if not isinstance(value, bool):
            self.fail(where, f"'{dotted(where)}' must be true or false, got {value!r}")
            return default
        return value

    def choice(self, key: str, default: str, choices: tuple[str, ...]) -> str:
        if key not in self.data:
            return default
        value = self.data[key]
        where = (*self.path, key)
        if value not in choices:
            options = ", ".join(choices)
            self.fail(where, f"'{dotted(where)}' must be one of {options}, got {value!r}")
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
        name = dotted(where)
        if not isinstance(value, list) or not value:
            self.fail(where, f"'{name}' must be a list of numbers, got {value!r}")
            return default
        if length is not None and len(value) != length:
            self.fail(where, f"'{name}' must have {length} numbers, got {len(value)}")
            return default
        out: list[float] = []
        for i, item in enumerate(value):
            if not within(item, lo, hi, lo_open):
                self.fail(
                    (*where, i),
                    f"'{name}[{i}]' must be a number in {range_text(lo, hi, lo_open)},"
                    f" got {item!r}",
                )
                return default
            out.append(float(item))
        return tuple(out)
