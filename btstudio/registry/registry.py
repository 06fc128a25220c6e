"""The registry: a session's set of node types, looked up by type name."""

from __future__ import annotations

import difflib
from collections.abc import Iterator

from btstudio.registry.spec import NodeSpec


class UnknownNodeType(KeyError):
    """Raised by :meth:`Registry.get` for a type name that is not registered."""


class Registry:
    """Node types by name, in registration order. One instance per session."""

    def __init__(self) -> None:
        self._specs: dict[str, NodeSpec] = {}

    def register(self, spec: NodeSpec, replace: bool = False) -> NodeSpec:
        """Add ``spec``; registering a name twice is an error unless ``replace``."""
        if not replace and spec.type_name in self._specs:
            raise ValueError(f"node type '{spec.type_name}' is already registered")
        self._specs[spec.type_name] = spec
        return spec

    def get(self, type_name: str) -> NodeSpec:
        try:
            return self._specs[type_name]
        except KeyError:
            raise UnknownNodeType(type_name) from None

    def __contains__(self, type_name: object) -> bool:
        return type_name in self._specs

    def __iter__(self) -> Iterator[NodeSpec]:
        return iter(self._specs.values())

    def __len__(self) -> int:
        return len(self._specs)

    def names(self) -> list[str]:
        return list(self._specs)

    def categories(self) -> dict[str, list[NodeSpec]]:
        """Specs grouped by category, categories and types sorted by name (for the palette)."""
        groups: dict[str, list[NodeSpec]] = {}
        for spec in self._specs.values():
            groups.setdefault(spec.category, []).append(spec)
        return {cat: sorted(groups[cat], key=lambda s: s.type_name) for cat in sorted(groups)}

    def suggest(self, type_name: str) -> str | None:
        """The closest registered name, for "did you mean" messages."""
        lowered = {name.lower(): name for name in self._specs}
        if type_name.lower() in lowered:
            return lowered[type_name.lower()]
        match = difflib.get_close_matches(type_name, list(self._specs), n=1, cutoff=0.6)
        if not match:
            hits = difflib.get_close_matches(type_name.lower(), list(lowered), n=1, cutoff=0.6)
            return lowered[hits[0]] if hits else None
        return match[0]

    def copy(self) -> Registry:
        other = Registry()
        other._specs = dict(self._specs)
        return other
