"""Reading one mapping section of a data file against a list of :class:`ParamSpec`.

Species files (and the fish's other data) are small mappings of named numbers, flags and
choices; the registry's :class:`~btstudio.registry.ParamSpec` already knows how to check
and normalise such values, so each section is declared as a tuple of specs and read here
with located problems: unknown keys (with the expected ones), missing required keys and
bad values, each at the ``file:line:col`` of the offending key or value. The values are
checked by the specs (whose number rule is :func:`btstudio.yamlio.is_number`), the
structure and the locations come from :mod:`btstudio.yamlio.fields`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from btstudio.registry import ParamError, ParamSpec
from btstudio.yamlio import KeyPath, Located, Problem, is_number
from btstudio.yamlio.fields import value_at

__all__ = ["read_pair", "read_section", "value_at"]


def read_section(
    located: Located,
    path: KeyPath,
    specs: Sequence[ParamSpec],
    what: str,
    required: bool = False,
) -> tuple[dict[str, Any], list[Problem]]:
    """Validate the mapping at ``path``: returns (defaults merged with values, problems).

    ``what`` names the section in messages (e.g. ``"physics"``). A missing section is
    fine unless ``required``; then all defaults apply (required keys are reported).
    """
    problems: list[Problem] = []
    raw = value_at(located, path)
    values: dict[str, Any] = {s.name: s.default for s in specs if not s.required}
    if raw is None:
        if required:
            problems.append(located.problem(path[:-1], f"missing section '{what}'"))
            return values, problems
        raw = {}
    if not isinstance(raw, dict):
        problems.append(located.problem(path, f"'{what}' must be a mapping"))
        return values, problems
    known = {s.name: s for s in specs}
    for key, value in raw.items():
        spec = known.get(key) if isinstance(key, str) else None
        if spec is None:
            expected = ", ".join(known) or "none"
            problems.append(
                located.problem(
                    (*path, key), f"unknown key '{key}' in {what} (expected: {expected})", key=True
                )
            )
            continue
        try:
            values[key] = spec.check(value)
        except ParamError as exc:
            problems.append(located.problem((*path, key), f"{what}: {exc}"))
    for spec in specs:
        if spec.required and spec.name not in raw:
            problems.append(located.problem(path, f"{what}: missing required key '{spec.name}'"))
    return values, problems


def read_pair(
    located: Located,
    path: KeyPath,
    what: str,
    low: float,
    high: float,
    ordered: bool = True,
) -> tuple[tuple[float, float] | None, list[Problem]]:
    """A ``[a, b]`` pair of numbers within ``low .. high`` (``a <= b`` when ``ordered``)."""
    raw = value_at(located, path)
    ok = isinstance(raw, list) and len(raw) == 2 and all(is_number(v) for v in raw)
    if not ok:
        return None, [located.problem(path, f"'{what}' must be a pair [low, high] of numbers")]
    a, b = float(raw[0]), float(raw[1])
    if not (low <= a <= high and low <= b <= high):
        return None, [located.problem(path, f"'{what}' values must be {low:g} .. {high:g}")]
    if ordered and a > b:
        return None, [located.problem(path, f"'{what}' must be [low, high] with low <= high")]
    return (a, b), []
