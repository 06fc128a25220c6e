"""The registry a session uses: built-in node types plus every plugin's types."""

from __future__ import annotations

from btstudio.bt import register_builtins
from btstudio.fish.leaves import register_fish_nodes
from btstudio.registry import Registry


def make_registry() -> Registry:
    """A fresh registry with all node types btstudio ships (one per session):
    the built-in composites/decorators/Mock and the fish conditions and actions."""
    registry = Registry()
    register_builtins(registry)
    register_fish_nodes(registry)
    return registry
