"""One registration per built-in node type: the ``@builtin(NodeSpec(...))`` decorator.

A built-in node type is its runtime class with its spec written right above it::

    @builtin(NodeSpec("Inverter", NodeKind.DECORATOR, CONTROL, "Swaps SUCCESS and FAILED."))
    class Inverter(Decorator): ...

The decorator sets the class's ``SPEC`` (the spec with ``factory`` = the class and
``extra["world_free"]`` - built-ins act without a world, so ``btstudio trace`` runs
them) and lists the class in :data:`BUILTINS`, which
:func:`btstudio.bt.register_builtins` registers. Adding a built-in is that one edit.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, TypeVar

from btstudio.registry import NodeSpec

COMPOSITES = "Composites"
CONTROL = "Decorators/Control"
FILTERS = "Decorators/Filters"
DEBUG = "Decorators/Debug"
TESTING = "Leaves/Testing"

#: Every class decorated with :func:`builtin`, in definition order (the palette's).
BUILTINS: list[Any] = []

T = TypeVar("T", bound=type)


def builtin(spec: NodeSpec) -> Callable[[T], T]:
    """Class decorator: ``spec`` is the node type implemented by the class."""

    def attach(cls: T) -> T:
        extra = {"world_free": True, **spec.extra}
        cls.SPEC = dataclasses.replace(spec, factory=cls, extra=extra)  # type: ignore[attr-defined]
        BUILTINS.append(cls)
        return cls

    return attach


def builtin_specs() -> tuple[NodeSpec, ...]:
    """The specs of every built-in node type: composites, decorators, leaves, SubTree, each
    module's in definition order (a stable order for the palette and the schema)."""
    from btstudio.bt import composites, decorators, leaves, subtree_node

    rank = {m.__name__: i for i, m in enumerate((composites, decorators, leaves, subtree_node))}
    ordered = sorted(BUILTINS, key=lambda cls: rank.get(cls.__module__, len(rank)))
    return tuple(cls.SPEC for cls in ordered)
