"""``btstudio validate`` for species files: the fish layer's checks plus the renderer's.

The species file is parsed by :func:`btstudio.fish.species.parse_species` (every
section, including ``spine:``/``fins:`` through the animation layer's parsers). Its
``appearance:`` is the renderer's format; the engine sits above ``render`` and can ask it:
a checker ``btstudio.render.fish_shape.check_appearance(located, path)`` is used when the
renderer offers one, otherwise the shape is built with ``FishShape.from_mapping`` and a
failure is reported at the ``appearance:`` section.
"""

from __future__ import annotations

import os
from typing import Any

from btstudio.fish.species import parse_species
from btstudio.render import fish_shape
from btstudio.yamlio import LoadError, Located, Problem, load_located


def check_appearance(located: Located) -> list[Problem]:
    """Problems of the ``appearance:`` section (empty when absent or valid)."""
    data = located.data.get("appearance") if isinstance(located.data, dict) else None
    if data is None:
        return []
    checker = getattr(fish_shape, "check_appearance", None)
    if checker is not None:
        return list(checker(located, ("appearance",)))
    if not isinstance(data, dict):
        return [located.problem(("appearance",), "'appearance' must be a mapping")]
    plan = data.get("plan")
    if plan is not None and plan not in fish_shape.PLANS:
        return [
            located.problem(
                ("appearance", "plan"),
                f"unknown body plan {plan!r} (known: {', '.join(sorted(fish_shape.PLANS))})",
            )
        ]
    try:
        fish_shape.FishShape.from_mapping(data)
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        return [located.problem(("appearance",), f"invalid appearance: {exc}")]
    return []


def check_species_file(
    path: str | os.PathLike[str], registry: Any = None, located: Located | None = None
) -> list[Problem]:
    """Every problem of the species file at ``path`` (empty when valid); ``located`` is
    the file already parsed (``validate`` reads each file once)."""
    del registry  # species files name no node types
    if located is None:
        try:
            located = load_located(path)
        except LoadError as exc:
            return list(exc.problems)
    _, problems = parse_species(located)
    return problems + check_appearance(located)
