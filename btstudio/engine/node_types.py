"""The registry a session uses: built-in node types plus every plugin's types."""

from __future__ import annotations

from btstudio.bt import register_builtins
from btstudio.registry import Registry


def make_registry() -> Registry:
    """A fresh registry with all node types btstudio ships (one per session)."""
    registry = Registry()
    register_builtins(registry)
    return registry
