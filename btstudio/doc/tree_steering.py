"""Checks of a tree file's ``steering:`` section (the tree's steering profiles).

The section is kept in :class:`~btstudio.doc.tree_data.TreeData` as plain data; the
steering layer's :func:`~btstudio.steering.profile_file.parse_profiles` checks it (every
profile, combiner and behaviour row, located).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from btstudio.steering.profile_file import parse_profiles
from btstudio.yamlio import KeyPath, Located, Problem


def _field(path: KeyPath) -> str:
    return ".".join(str(part) for part in path)


def check_steering(located: Located, path: KeyPath) -> list[Problem]:
    """Problems of the steering section at ``path`` (none when it is absent)."""
    section: Any = located.data
    for step in path:
        section = section.get(step) if isinstance(section, dict) else None
    if section is None:
        return []
    _, problems = parse_profiles(located, path)
    name = _field(path)
    return [p if p.field else dataclasses.replace(p, field=name) for p in problems]


def check_steering_data(steering: Any, file: str) -> list[Problem]:
    """The same checks for an in-memory steering section (positions are 0:0)."""
    if steering is None or steering == {}:
        return []
    located = Located({"steering": steering}, file, {(): (0, 0)})
    return check_steering(located, ("steering",))
