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
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from btstudio.engine.snapshot_values import (
    K_ARRAY,
    K_DICT,
    K_GENERATOR,
    K_LIST,
    K_SCALAR,
    K_SET,
    K_STATIC,
    K_TUPLE,
    KINDS,
    Enc,
    attributes,
    kind_of,
    same_bits,
    same_enc,
    same_value,
    static_types,
)

MISSING = object()
_SHARE_BYTES = 8192  # smaller arrays are copied: cheaper than comparing them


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
    # each large array by its path (what the next capture may share); None: not known
    places: dict[str, np.ndarray] | None = field(default=None, repr=False)
    # the encodings of its tuples of scalars, by id (the tuples kept alive here)
    tuples: dict[int, tuple[tuple[Any, ...], Enc]] | None = field(default=None, repr=False)

    @property
    def nbytes(self) -> int:
        """Bytes held by the copied arrays (the bulk of a snapshot's memory)."""
        return sum(a.nbytes for a in self.arrays)


class _Capture:
    def __init__(self, skip: frozenset[str], previous: Snapshot | None) -> None:
        self.static = static_types()
        self.skip = skip
        self.previous = _places(previous) if previous is not None else {}
        # the previous snapshot's entries by object: an unchanged entry shares its items
        self.before: dict[int, Entry] = (
            {id(e.obj): e for e in previous.entries} if previous is not None else {}
        )
        # tuples of scalars (immutable: their encoding is that of the same tuple before)
        self.tuples: dict[int, tuple[tuple[Any, ...], Enc]] = {}
        self.tuples_before = (previous.tuples if previous is not None else None) or {}
        self.places: dict[str, np.ndarray] = {}  # where this snapshot's large arrays are
        self.new_bytes = 0
        self.entries: list[Entry] = []
        self.arrays: list[np.ndarray] = []
        self._objects: dict[int, int] = {}
        self._array_ids: dict[int, int] = {}
        self._alive: list[Any] = []  # keeps ids valid while walking

    def encode(self, value: Any, path: str) -> Enc:
        kind = KINDS.get(type(value))
        if kind is None:
            kind = kind_of(type(value))
        if kind == K_SCALAR:
            return ("v", value)
        if kind == K_ARRAY:
            return self._array(value, path)
        if kind == K_GENERATOR:
            return ("r", value, copy.deepcopy(value.bit_generator.state))
        if kind == K_STATIC:
            return ("s", value)
        if kind == K_TUPLE:
            known = self.tuples_before.get(id(value))
            if known is not None and known[0] is value:
                self.tuples[id(value)] = known
                return known[1]
            items = self._tuple(value, path)
            enc = ("t", type(value), items)
            if all(item[0] == "v" for item in items):
                self.tuples[id(value)] = (value, enc)
            return enc
        if kind == K_SET:
            return ("x", type(value), frozenset(value))
        if kind == K_LIST:
            return ("o", self._walk(value, path, "list"))
        if kind == K_DICT:
            return ("o", self._walk(value, path, "dict"))
        if hasattr(value, "__dict__") or hasattr(type(value), "__slots__"):
            return ("o", self._walk(value, path, "obj"))
        return ("s", value)  # opaque (C extension objects: spatial indexes, locks)

    def _array(self, value: np.ndarray, path: str) -> Enc:
        if value.dtype.hasobject:
            return ("s", value)
        index = self._array_ids.get(id(value))
        if index is None:
            index = len(self.arrays)
            self.arrays.append(self._copy(value, path))
            self._array_ids[id(value)] = index
            self._alive.append(value)
        elif value.nbytes >= _SHARE_BYTES:
            self.places[path] = self.arrays[index]
        return ("a", index)

    def _tuple(self, value: tuple[Any, ...], path: str) -> tuple[Enc, ...]:
        kinds = KINDS
        out = []
        for i, v in enumerate(value):
            if kinds.get(type(v)) == K_SCALAR:
                out.append(("v", v))
            else:
                out.append(self.encode(v, f"{path}[{i}]"))
        return tuple(out)

    def _copy(self, value: np.ndarray, path: str) -> np.ndarray:
        """A frozen copy of ``value``, or the previous snapshot's equal one (shared)."""
        if value.nbytes < _SHARE_BYTES:
            out = value.copy()
            out.flags.writeable = False
            self.new_bytes += out.nbytes
            return out
        before = self.previous.get(path)
        if before is not None and same_bits(before, value):
            self.places[path] = before
            return before
        out = value.copy()
        out.flags.writeable = False
        self.new_bytes += out.nbytes
        self.places[path] = out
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
        pairs: Any
        if kind == "list":
            pairs, count = enumerate(obj), len(obj)
        elif kind == "dict":
            pairs, count = obj.items(), len(obj)
        else:
            pairs = attributes(obj, self.skip)
            count = len(pairs)
        # An entry equal to the previous snapshot's for this object is that entry (fewer
        # long-lived objects for the garbage collector to go through, less memory):
        # ``old`` is compared item by item while walking, and dropped at a difference.
        before = self.before.get(id(obj))
        old: list[tuple[Any, Enc]] | None = None
        if before is not None and before.path == path and before.kind == kind:
            old = before.items if len(before.items) == count else None
        # most values are scalars and small arrays: encoded inline, without their paths
        kinds, array_ids, arrays = KINDS, self._array_ids, self.arrays
        items: list[tuple[Any, Enc]] = []
        append = items.append
        prefix = f"{path}." if path else ""
        for i, (key, value) in enumerate(pairs):
            k = kinds.get(type(value))
            if k == K_SCALAR:
                if old is not None:
                    pair = old[i]
                    enc = pair[1]
                    if (
                        enc[0] == "v"
                        and (enc[1] is value or same_value(enc[1], value))
                        and (pair[0] is key or same_value(pair[0], key))
                    ):
                        append(pair)
                        continue
                    old = None
                append((key, ("v", value)))
                continue
            if k == K_ARRAY and value.nbytes < _SHARE_BYTES and not value.dtype.hasobject:
                at = array_ids.get(id(value))
                if at is None:
                    at = array_ids[id(value)] = len(arrays)
                    out = value.copy()
                    out.flags.writeable = False
                    self.new_bytes += out.nbytes
                    arrays.append(out)
                    self._alive.append(value)
                enc = ("a", at)
            elif kind == "obj":
                enc = self.encode(value, prefix + key)
            elif kind == "dict":
                enc = self.encode(value, f"{path}[{key!r}]")
            else:
                enc = self.encode(value, f"{path}[{key}]")
            if old is not None:
                pair = old[i]
                if same_enc(pair[1], enc) and (pair[0] is key or same_value(pair[0], key)):
                    append(pair)
                    continue
                old = None
            append((key, enc))
        if old is not None and before is not None:
            self.entries[index] = before
        else:
            entry.items = items
        return index


def _places(snap: Snapshot) -> dict[str, np.ndarray]:
    """Where ``snap``'s large arrays are (the candidates to share)."""
    return snap.places if snap.places is not None else _arrays_by_place(snap)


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
    snap = Snapshot(walker.entries, walker.arrays, tick, skip, walker.new_bytes)
    snap.places, snap.tuples = walker.places, walker.tuples
    return snap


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
