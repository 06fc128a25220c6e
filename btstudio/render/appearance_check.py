"""Validation of a species file's ``appearance:`` section, with located messages.

:func:`check_appearance` is re-exported by :mod:`btstudio.render.fish_shape`, where the
engine's species checker looks for it. Keys and ranges follow the format documented in
:mod:`btstudio.render.fish_shape`.
"""

from __future__ import annotations

import difflib
from typing import Any

from btstudio.yamlio import KeyPath, Located, Problem, is_number

_NUMBERS = {
    "height": (0.02, 1.5),
    "width": (0.02, 1.0),
    "hump": (0.05, 0.95),
    "flat_belly": (0.0, 1.0),
}
_COLOURS = ("back", "belly", "fins")
_FINS = {
    "caudal": ("length", "spread", "fork"),
    "dorsal": ("start", "end", "height"),
    "anal": ("start", "end", "height"),
    "pectoral": ("at", "length"),
}
_KEYS = ("plan", *_NUMBERS, *_COLOURS, "patches", *_FINS)


def _unknown(located: Located, path: KeyPath, key: Any, known: tuple[str, ...]) -> Problem:
    close = difflib.get_close_matches(str(key), known, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else f" (expected one of: {', '.join(known)})"
    return located.problem((*path, key), f"unknown appearance key '{key}'{hint}", key=True)


def _colour(located: Located, path: KeyPath, value: Any) -> list[Problem]:
    if (
        not isinstance(value, list)
        or len(value) != 3
        or not all(is_number(c) and 0.0 <= c <= 1.0 for c in value)
    ):
        return [located.problem(path, "a colour must be [r, g, b] with each value in 0..1")]
    return []


def _pair(located: Located, path: KeyPath, value: Any, lo: float, hi: float) -> list[Problem]:
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(is_number(c) for c in value)
        or not lo <= value[0] <= value[1] <= hi
    ):
        return [located.problem(path, f"expected [from, to] with {lo:g} <= from <= to <= {hi:g}")]
    return []


def check_appearance(located: Located, path: KeyPath = ("appearance",)) -> list[Problem]:
    """Problems of the appearance mapping at ``path`` (empty when valid or absent)."""
    from btstudio.render.fish_shape import PLANS

    data: Any = located.data
    for step in path:
        if not isinstance(data, dict | list):
            return []
        try:
            data = data[step]  # type: ignore[index]
        except (KeyError, IndexError, TypeError):
            return []
    if data is None:
        return []
    if not isinstance(data, dict):
        return [located.problem(path, "'appearance' must be a mapping")]
    problems: list[Problem] = []
    for key, value in data.items():
        here = (*path, key)
        if key not in _KEYS:
            problems.append(_unknown(located, path, key, _KEYS))
        elif key == "plan":
            if value not in PLANS:
                problems.append(
                    located.problem(
                        here, f"unknown body plan {value!r} (known: {', '.join(sorted(PLANS))})"
                    )
                )
        elif key in _NUMBERS:
            lo, hi = _NUMBERS[key]
            if not is_number(value) or not lo <= value <= hi:
                problems.append(
                    located.problem(here, f"'{key}' must be a number in {lo:g}..{hi:g}")
                )
        elif key in _COLOURS:
            problems += _colour(located, here, value)
        elif key == "patches":
            problems += _patches(located, here, value)
        else:
            problems += _fin(located, here, key, value)
    return problems


def _patches(located: Located, path: KeyPath, value: Any) -> list[Problem]:
    if not isinstance(value, list):
        return [located.problem(path, "'patches' must be a list of {colour, t, v} mappings")]
    problems: list[Problem] = []
    for i, patch in enumerate(value):
        here = (*path, i)
        if not isinstance(patch, dict):
            problems.append(located.problem(here, "a patch must be a mapping {colour, t, v}"))
            continue
        for key in patch:
            if key not in ("colour", "t", "v"):
                problems.append(_unknown(located, here, key, ("colour", "t", "v")))
        if "colour" not in patch:
            problems.append(located.problem(here, "a patch needs a 'colour'"))
        else:
            problems += _colour(located, (*here, "colour"), patch["colour"])
        if "t" in patch:
            problems += _pair(located, (*here, "t"), patch["t"], 0.0, 1.0)
        if "v" in patch:
            problems += _pair(located, (*here, "v"), patch["v"], -1.0, 1.0)
    return problems


def _fin(located: Located, path: KeyPath, name: str, value: Any) -> list[Problem]:
    if not isinstance(value, dict):
        return [located.problem(path, f"'{name}' must be a mapping")]
    problems: list[Problem] = []
    for key, number in value.items():
        if key not in _FINS[name]:
            problems.append(_unknown(located, path, key, _FINS[name]))
        elif not is_number(number) or not 0.0 <= number <= 1.5:
            problems.append(
                located.problem((*path, key), f"'{name}.{key}' must be a number in 0..1.5")
            )
    return problems
