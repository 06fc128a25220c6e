"""Checks of a tree file's ``steering:`` section (the tree's steering profiles).

The section is kept in :class:`~btstudio.doc.tree_data.TreeData` as plain data. When the
steering layer provides ``btstudio.steering.profile_file.parse_profiles`` (located
profile validation), it does the checking; otherwise the section is checked to be a
mapping of profile name -> mapping of settings.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable
from typing import Any

from btstudio.yamlio import Located, Problem

Path = tuple[str | int, ...]


def _profile_parser() -> Callable[[Located, Path], tuple[Any, list[Problem]]] | None:
    try:
        profile_file = importlib.import_module("btstudio.steering.profile_file")
    except ImportError:
        return None
    parse = getattr(profile_file, "parse_profiles", None)
    return parse if callable(parse) else None


def _field(path: Path) -> str:
    return ".".join(str(part) for part in path)


def check_steering_plain(located: Located, path: Path) -> list[Problem]:
    """The section must be a mapping of profile name (text) -> mapping."""
    section: Any = located.data
    for step in path:
        section = section.get(step) if isinstance(section, dict) else None
    if section is None:
        return []
    if not isinstance(section, dict):
        return [
            located.problem(
                path, "'steering' must be a mapping of profile name: profile", field=_field(path)
            )
        ]
    problems = []
    for name, profile in section.items():
        where = (*path, name)
        if not isinstance(name, str) or not name:
            problems.append(
                located.problem(where, "steering profile names must be text", key=True,
                                field=_field(where))
            )
        elif not isinstance(profile, dict):
            problems.append(
                located.problem(
                    where,
                    f"steering profile '{name}' must be a mapping of its settings",
                    field=_field(where),
                )
            )
    return problems


def check_steering(located: Located, path: Path) -> list[Problem]:
    """Problems of the steering section at ``path`` (none when it is absent)."""
    section: Any = located.data
    for step in path:
        section = section.get(step) if isinstance(section, dict) else None
    if section is None:
        return []
    parse = _profile_parser()
    if parse is None:
        return check_steering_plain(located, path)
    _, problems = parse(located, path)
    name = _field(path)
    return [p if p.field else dataclasses.replace(p, field=name) for p in problems]


def check_steering_data(steering: Any, file: str) -> list[Problem]:
    """The same checks for an in-memory steering section (positions are 0:0)."""
    if steering is None or steering == {}:
        return []
    located = Located({"steering": steering}, file, {(): (0, 0)})
    return check_steering(located, ("steering",))
