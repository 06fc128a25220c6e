"""Behaviour-tree runtime: statuses, node types, the shared tree and per-agent state.

Knows nothing about fish. See ``btstudio.bt.builtin_specs`` for the built-in types.
"""
