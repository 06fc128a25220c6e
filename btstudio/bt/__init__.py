"""Behaviour-tree runtime: statuses, node types, the shared tree and per-agent state.

Knows nothing about fish. See ``btstudio.bt.builtin_specs`` for the built-in types.
"""

from __future__ import annotations

from btstudio.bt.builtin_specs import BUILTIN_SPECS
from btstudio.registry import Registry


def register_builtins(registry: Registry) -> None:
    """Register every built-in node type of FORMATS.md §2 in ``registry``."""
    for spec in BUILTIN_SPECS:
        registry.register(spec)
