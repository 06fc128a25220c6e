"""What the snapshot walk sees in a value: its kind (by type, looked up once per type),
an object's attributes, and whether two encoded values are strictly the same.

Split from :mod:`btstudio.engine.snapshot`, whose walk runs these for every one of the
thousands of values of a session (the time machine captures every 30 ticks).
"""

from __future__ import annotations

import enum
import math
import types
from typing import Any

import numpy as np

Enc = tuple[Any, ...]
"""One encoded value: ``(kind, ...)`` - see :func:`btstudio.engine.snapshot.capture`."""


def _static_types() -> tuple[type, ...]:
    """Classes whose instances are configuration: kept by reference, never walked."""
    from btstudio.bt.node import Node
    from btstudio.bt.tree import Tree
    from btstudio.doc.tree_data import NodeData, TreeData
    from btstudio.engine.session_debugger import SessionDebugger
    from btstudio.fish.navigation import Navigator
    from btstudio.fish.species import Species
    from btstudio.fish.traits import Traits
    from btstudio.registry import Registry
    from btstudio.sim.aquarium import Aquarium
    from btstudio.sim.decoration import Decoration, Obstacles, RestPlace
    from btstudio.sim.species_params import SpeciesPhysics
    from btstudio.sim.tank import Tank
    from btstudio.steering.profile import SteeringProfile

    return (
        Node,
        Tree,
        NodeData,
        TreeData,
        SessionDebugger,
        Navigator,
        Species,
        Traits,
        Registry,
        Aquarium,
        Decoration,
        Obstacles,
        RestPlace,
        SpeciesPhysics,
        Tank,
        SteeringProfile,
        types.FunctionType,
        types.MethodType,
        types.BuiltinFunctionType,
        types.ModuleType,
        type,
    )


_STATIC: tuple[type, ...] | None = None
_SCALARS = (bool, int, float, complex, str, bytes, np.generic, enum.Enum)


def static_types() -> tuple[type, ...]:
    global _STATIC
    if _STATIC is None:
        _STATIC = _static_types()
    return _STATIC


# what a value is, by its type (see ``_Capture.encode``); kept per type in ``KINDS``
K_SCALAR, K_ARRAY, K_GENERATOR, K_STATIC, K_TUPLE, K_SET, K_LIST, K_DICT, K_OTHER = range(9)
KINDS: dict[type, int] = {}
_SLOTS: dict[type, tuple[str, ...]] = {}


def kind_of(t: type) -> int:
    """The encoding a value of type ``t`` gets (``encode``'s order of tests, once per
    type: the walk meets a few dozen types thousands of times)."""
    kind = KINDS.get(t)
    if kind is None:
        if t is type(None) or issubclass(t, _SCALARS):
            kind = K_SCALAR
        elif issubclass(t, np.ndarray):
            kind = K_ARRAY
        elif issubclass(t, np.random.Generator):
            kind = K_GENERATOR
        elif issubclass(t, static_types()):
            kind = K_STATIC
        elif issubclass(t, tuple):
            kind = K_TUPLE
        elif issubclass(t, set | frozenset):
            kind = K_SET
        elif issubclass(t, list):
            kind = K_LIST
        elif issubclass(t, dict):
            kind = K_DICT
        else:
            kind = K_OTHER
        KINDS[t] = kind
    return kind


def _slot_names(t: type) -> tuple[str, ...]:
    """The ``__slots__`` names of ``t`` and its bases (the walk reads them per object)."""
    names = _SLOTS.get(t)
    if names is None:
        names = tuple(
            name
            for klass in t.__mro__
            for name in getattr(klass, "__slots__", ())
            if name not in ("__dict__", "__weakref__")
        )
        _SLOTS[t] = names
    return names


def same_enc(a: Enc, b: Enc) -> bool:
    """Whether two encodings are strictly the same (``==`` would take ``1`` for ``True``
    and ``0.0`` for ``-0.0``)."""
    if a is b:
        return True
    kind = a[0]
    if kind != b[0]:
        return False
    if kind in ("a", "o"):
        return bool(a[1] == b[1])
    if kind == "v":
        return same_value(a[1], b[1])
    if kind == "s":
        return a[1] is b[1]
    if kind == "t":
        return a[1] is b[1] and len(a[2]) == len(b[2]) and all(map(same_enc, a[2], b[2]))
    return False  # random generator states and sets: taken afresh each time


def same_value(x: Any, y: Any) -> bool:
    if x is y:
        return True
    kind = type(x)
    if kind is not type(y):
        return False
    if kind is float:  # NaN is never the same; 0.0 and -0.0 differ
        return bool(x == y and (x != 0.0 or math.copysign(1.0, x) == math.copysign(1.0, y)))
    if kind in (int, str, bool, bytes):
        return bool(x == y)
    return False  # numpy scalars, enums...: only the very same object


def same_bits(before: np.ndarray, value: np.ndarray) -> bool:
    """Whether two arrays hold the same bytes (NaNs and signed zeros included), without
    copying them out as ``bytes``."""
    if before.shape != value.shape or before.dtype != value.dtype:
        return False
    size = value.dtype.itemsize
    if size in (1, 2, 4, 8) and value.dtype.kind in "biufcmM?":
        bits = np.dtype(f"u{size}")
        return bool(np.array_equal(before.view(bits), value.view(bits)))
    return before.tobytes() == value.tobytes()


def attributes(obj: Any, skip: frozenset[str] = frozenset()) -> list[tuple[str, Any]]:
    """An object's instance attributes: ``__dict__`` then any ``__slots__`` (those named
    in ``skip`` left out)."""
    out = [(k, v) for k, v in getattr(obj, "__dict__", {}).items() if k not in skip]
    for name in _slot_names(type(obj)):
        if name not in skip and hasattr(obj, name):
            out.append((name, getattr(obj, name)))
    return out
