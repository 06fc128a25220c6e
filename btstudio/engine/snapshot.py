"""Session snapshots: capture and restore every piece of evolving state, generically.

Why generic: steering, animation and the session's phases change their internal
layouts often (numba kernels, one-pass arrays); a snapshot that listed their fields
would silently miss the next new accumulator. :func:`capture` instead walks the object
graph from a root (a :class:`~btstudio.engine.session.Session`) and keeps

* every numpy array (a copy; arrays shared by two holders stay shared),
* every random generator's state (``bit_generator.state``),
* every scalar, string and ``None`` attribute, tuple and set,
* the identity of every mutable object, list and dict it passed through,

except for *static* objects - configuration that never changes while a session runs
(the registry, aquarium, species, tree documents and built trees, navigation grids,
steering profiles, spatial indexes...) and callables: those are kept by reference.
:func:`restore` puts everything back (arrays in place when their shape still fits,
objects by identity, so a rewind across a hot reload brings back the old tree and its
runner). Stepping a restored session repeats the original run bit for bit.

A :class:`Snapshot` also knows every object's first *path* from the root
(``world.fish.position``, ``trees['community_fish'].runner.state``), which is how
:mod:`btstudio.engine.snapshot_file` stores it in a recording and restores it into a
fresh session built from the same files.
"""

from __future__ import annotations

import copy
import enum
import types
from dataclasses import dataclass, field
from typing import Any

import numpy as np

Enc = tuple[Any, ...]
"""One encoded value: ``(kind, ...)`` - see :func:`capture`'s encoder."""

MISSING = object()
_SHARE_BYTES = 8192  # smaller arrays are copied: cheaper than comparing them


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


@dataclass
class Entry:
    """One mutable object of the graph: its attributes (or items) encoded."""

    obj: Any
    path: str
    kind: str  # "obj" | "list" | "dict"
    items: list[tuple[Any, Enc]]


@dataclass
class Snapshot:
    """The evolving state of a root object at one moment (see the module docstring)."""

    entries: list[Entry]
    arrays: list[np.ndarray]
    tick: int = -1
    skip: frozenset[str] = frozenset()
    new_bytes: int = 0
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def nbytes(self) -> int:
        """Bytes held by the copied arrays (the bulk of a snapshot's memory)."""
        return sum(a.nbytes for a in self.arrays)


class _Capture:
    def __init__(self, skip: frozenset[str], previous: Snapshot | None) -> None:
        self.static = static_types()
        self.skip = skip
        self.previous = _arrays_by_place(previous) if previous is not None else {}
        self.new_bytes = 0
        self.entries: list[Entry] = []
        self.arrays: list[np.ndarray] = []
        self._objects: dict[int, int] = {}
        self._array_ids: dict[int, int] = {}
        self._alive: list[Any] = []  # keeps ids valid while walking

    def encode(self, value: Any, path: str) -> Enc:
        if value is None or isinstance(value, _SCALARS):
            return ("v", value)
        if isinstance(value, np.ndarray):
            if value.dtype.hasobject:
                return ("s", value)
            index = self._array_ids.get(id(value))
            if index is None:
                index = len(self.arrays)
                self.arrays.append(self._copy(value, path))
                self._array_ids[id(value)] = index
                self._alive.append(value)
            return ("a", index)
        if isinstance(value, np.random.Generator):
            return ("r", value, copy.deepcopy(value.bit_generator.state))
        if isinstance(value, self.static):
            return ("s", value)
        if isinstance(value, tuple):
            items = tuple(self.encode(v, f"{path}[{i}]") for i, v in enumerate(value))
            return ("t", type(value), items)
        if isinstance(value, set | frozenset):
            return ("x", type(value), frozenset(value))
        if isinstance(value, list):
            return ("o", self._walk(value, path, "list"))
        if isinstance(value, dict):
            return ("o", self._walk(value, path, "dict"))
        if hasattr(value, "__dict__") or hasattr(type(value), "__slots__"):
            return ("o", self._walk(value, path, "obj"))
        return ("s", value)  # opaque (C extension objects: spatial indexes, locks)

    def _copy(self, value: np.ndarray, path: str) -> np.ndarray:
        """A frozen copy of ``value``, or the previous snapshot's equal one (shared)."""
        before = self.previous.get(path) if value.nbytes >= _SHARE_BYTES else None
        if (
            before is not None
            and before.shape == value.shape
            and before.dtype == value.dtype
            and before.tobytes() == value.tobytes()
        ):
            return before
        out = value.copy()
        out.flags.writeable = False
        self.new_bytes += out.nbytes
        return out

    def _walk(self, obj: Any, path: str, kind: str) -> int:
        known = self._objects.get(id(obj))
        if known is not None:
            return known
        index = len(self.entries)
        entry = Entry(obj, path, kind, [])
        self.entries.append(entry)
        self._objects[id(obj)] = index
        self._alive.append(obj)
        if kind == "list":
            entry.items = [(i, self.encode(v, f"{path}[{i}]")) for i, v in enumerate(obj)]
        elif kind == "dict":
            entry.items = [(k, self.encode(v, f"{path}[{k!r}]")) for k, v in obj.items()]
        else:
            entry.items = [
                (name, self.encode(value, f"{path}.{name}" if path else name))
                for name, value in _attributes(obj)
                if name not in self.skip
            ]
        return index


def _attributes(obj: Any) -> list[tuple[str, Any]]:
    """An object's instance attributes: ``__dict__`` then any ``__slots__``."""
    out = list(getattr(obj, "__dict__", {}).items())
    for klass in type(obj).__mro__:
        for name in getattr(klass, "__slots__", ()):
            if name not in ("__dict__", "__weakref__") and hasattr(obj, name):
                out.append((name, getattr(obj, name)))
    return out


def _arrays_by_place(snap: Snapshot) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for entry in snap.entries:
        for key, enc in entry.items:
            if enc[0] == "a":
                out[_item_path(entry, key)] = snap.arrays[enc[1]]
    return out


def _item_path(entry: Entry, key: Any) -> str:
    if entry.kind == "obj":
        return f"{entry.path}.{key}" if entry.path else str(key)
    return f"{entry.path}[{key!r}]" if entry.kind == "dict" else f"{entry.path}[{key}]"


WIRING = frozenset(
    {"debugger", "observers", "tick_listeners", "step_listeners", "debugging", "sinks"}
)
"""Attributes that connect observers (debuggers, timelines, recorders), not state."""


def capture(root: Any, skip: frozenset[str] = WIRING, previous: Snapshot | None = None) -> Snapshot:
    """Snapshot ``root``'s evolving state (attributes named in ``skip`` are left out).

    With ``previous`` (an earlier snapshot of the same root) arrays that did not change
    since are shared with it instead of copied again; :attr:`Snapshot.new_bytes` counts
    only what this snapshot added.
    """
    walker = _Capture(skip, previous)
    walker.encode(root, "")
    tick = getattr(root, "tick", -1)
    tick = tick if isinstance(tick, int) else -1
    return Snapshot(walker.entries, walker.arrays, tick, skip, walker.new_bytes)


class _Restore:
    def __init__(self, snap: Snapshot, prune: bool = True) -> None:
        self.snap = snap
        self.prune = prune  # drop attributes the snapshot did not have (lazy caches)
        self.arrays: dict[int, np.ndarray] = {}
        self.written: set[int] = set()

    def decode(self, enc: Enc, current: Any) -> Any:
        kind = enc[0]
        if kind in ("v", "s"):
            return enc[1]
        if kind == "a":
            return self.array(enc[1], current)
        if kind == "r":
            generator = enc[1] if enc[1] is not None else current
            if not isinstance(generator, np.random.Generator):
                raise ValueError("a random generator state has no generator to go into")
            generator.bit_generator.state = copy.deepcopy(enc[2])
            return generator
        if kind == "keep":
            return None if current is MISSING else current
        if kind == "o":
            return self.snap.entries[enc[1]].obj
        if kind == "t":
            items = [self.decode(e, MISSING) for e in enc[2]]
            return enc[1](*items) if hasattr(enc[1], "_fields") else enc[1](items)
        if kind == "x":
            return enc[1](enc[2])
        raise ValueError(f"unknown snapshot encoding {kind!r}")

    def array(self, index: int, current: Any) -> np.ndarray:
        done = self.arrays.get(index)
        if done is not None:
            return done
        saved = self.snap.arrays[index]
        if (
            isinstance(current, np.ndarray)
            and current.shape == saved.shape
            and current.dtype == saved.dtype
            and current.flags.writeable
            and id(current) not in self.written
        ):
            current[...] = saved
            out = current
        else:
            out = saved.copy()
        self.written.add(id(out))
        self.arrays[index] = out
        return out

    def run(self) -> None:
        for entry in self.snap.entries:
            obj = entry.obj
            if entry.kind == "list":
                old = list(obj)
                obj[:] = [
                    self.decode(enc, old[i] if i < len(old) else MISSING) for i, enc in entry.items
                ]
            elif entry.kind == "dict":
                new = {k: self.decode(enc, obj.get(k, MISSING)) for k, enc in entry.items}
                obj.clear()
                obj.update(new)
            else:
                kept = set()
                inst = getattr(obj, "__dict__", None)
                for name, enc in entry.items:
                    kept.add(name)
                    present = inst is None or name in inst  # not a class-level default
                    current = getattr(obj, name, MISSING) if present else MISSING
                    value = self.decode(enc, current)
                    if value is not current:
                        object.__setattr__(obj, name, value)
                if not self.prune:
                    continue
                skip = self.snap.skip
                extra = [k for k in getattr(obj, "__dict__", {}) if k not in kept | skip]
                for name in extra:  # attributes created after the snapshot (lazy caches)
                    del obj.__dict__[name]


def restore(snap: Snapshot) -> None:
    """Put the state captured in ``snap`` back into the very objects it came from."""
    _Restore(snap).run()
