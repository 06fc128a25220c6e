"""Small helpers that check plain located YAML data and collect located problems.

Shared by the aquarium file reader here and the steering-profile reader above; every
check appends a :class:`~btstudio.yamlio.Problem` at the offending value (or key) and
returns ``None`` instead of raising, so one pass reports every problem in a file.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import Any

from btstudio.yamlio import Located, Problem

Path = tuple[str | int, ...]


class Checker:
    """Collects problems while reading values out of a :class:`Located` document."""

    def __init__(self, located: Located) -> None:
        self.located = located
        self.problems: list[Problem] = []

    def fail(self, path: Path, message: str, key: bool = False) -> None:
        self.problems.append(self.located.problem(path, message, key=key))

    def value(self, path: Path) -> Any:
        data: Any = self.located.data
        for step in path:
            data = data[step]
        return data

    def mapping(
        self,
        path: Path,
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

    def sequence(self, path: Path, what: str) -> list[Any] | None:
        data = self.value(path)
        if not isinstance(data, list):
            self.fail(path, f"{what} must be a list, got {type_name(data)}")
            return None
        return data

    def number(
        self,
        path: Path,
        what: str,
        minimum: float | None = None,
        maximum: float | None = None,
        exclusive_min: bool = False,
    ) -> float | None:
        data = self.value(path)
        if isinstance(data, bool) or not isinstance(data, int | float) or not math.isfinite(data):
            self.fail(path, f"{what} must be a number, got {data!r}")
            return None
        value = float(data)
        if minimum is not None and (value <= minimum if exclusive_min else value < minimum):
            op = ">" if exclusive_min else ">="
            self.fail(path, f"{what} must be {op} {minimum:g}, got {value:g}")
            return None
        if maximum is not None and value > maximum:
            self.fail(path, f"{what} must be <= {maximum:g}, got {value:g}")
            return None
        return value

    def integer(self, path: Path, what: str, minimum: int | None = None) -> int | None:
        data = self.value(path)
        if isinstance(data, bool) or not isinstance(data, int):
            self.fail(path, f"{what} must be a whole number, got {data!r}")
            return None
        if minimum is not None and data < minimum:
            self.fail(path, f"{what} must be >= {minimum}, got {data}")
            return None
        return int(data)

    def text(self, path: Path, what: str, choices: Collection[str] | None = None) -> str | None:
        data = self.value(path)
        if not isinstance(data, str) or not data.strip():
            self.fail(path, f"{what} must be a non-empty text, got {data!r}")
            return None
        if choices is not None and data not in choices:
            self.fail(path, f"{what} must be one of {', '.join(choices)}, got '{data}'")
            return None
        return data

    def point(self, path: Path, what: str) -> tuple[float, float, float] | None:
        data = self.value(path)
        if (
            not isinstance(data, list)
            or len(data) != 3
            or not all(
                isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
                for v in data
            )
        ):
            self.fail(path, f"{what} must be a point [x, y, z] of numbers, got {data!r}")
            return None
        return (float(data[0]), float(data[1]), float(data[2]))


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
