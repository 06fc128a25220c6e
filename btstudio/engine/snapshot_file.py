"""Snapshots in files: a :class:`~btstudio.engine.snapshot.Snapshot` as ``.npz`` bytes.

The payload is a numpy ``.npz`` archive: arrays ``a0 .. aN`` (plain numeric or boolean
dtypes; loaded with ``allow_pickle=False``, so no object arrays and no pickles) and
``index``, a UTF-8 JSON document (as ``uint8``) listing the snapshot's objects by their
path from the session - ``[path, kind, class, [[key, encoding], ...]]``. Encodings:
``["v", x]`` (null, bool, int, str), ``["f", hex]`` (a float, exact), ``["g", dtype,
hex]`` (a numpy scalar), ``["a", i]`` (array ``ai``), ``["r", state]`` (a random
generator's state), ``["o", path]`` (another object), ``["s", path]`` (a static object
the session already has), ``["t", [...]]`` (a tuple) and ``["u"]`` (not stored).

:func:`restore_payload` restores into a session built from the same files (and the
same tree versions): every object is found by path; the few value objects a session
creates while it runs (user events, taps, leaf errors, poses, tick summaries...) are
rebuilt only from an allow-list of classes. Arrays must keep their dtype and trailing
dimensions, arrays with one row per fish their whole shape, and arrays of one object
that share their first dimension must still share it - a hostile file cannot hand the
kernels inconsistent lengths. Every refusal is one :class:`SnapshotError` line.
"""

from __future__ import annotations

import io
import json
import zipfile
from typing import Any

import numpy as np

from btstudio.engine.snapshot import WIRING, Entry, Snapshot, _Restore, capture

MAX_INDEX_BYTES = 64 * 1024 * 1024
MAX_ARRAYS = 100_000
_DTYPE_KINDS = "biufc"
_NOT_RESTORED = WIRING | {"_facts_key", "_obstacle_key"}  # and the id()-based cache keys


class SnapshotError(ValueError):
    """A snapshot payload that cannot be restored (one line)."""


def _value_classes() -> dict[str, type]:
    from btstudio.anim.fins import FinAngles
    from btstudio.anim.locomotion import Pose
    from btstudio.bt.context import LeafError
    from btstudio.bt.runner import TickSummary
    from btstudio.engine.user_events import UserEvent
    from btstudio.fish.threat import Tap
    from btstudio.steering.debug import StepDebug

    classes: list[type] = [FinAngles, Pose, LeafError, TickSummary, UserEvent, Tap, StepDebug]
    try:
        from btstudio.bt.context import LogRecord

        classes.append(LogRecord)
    except ImportError:  # pragma: no cover - older bt
        pass
    return {c.__qualname__: c for c in classes}


def _encode(snap: Snapshot, enc: tuple[Any, ...], static_paths: dict[int, str]) -> list[Any]:
    kind = enc[0]
    if kind == "v":
        value = enc[1]
        if (
            value is None
            or isinstance(value, bool | int | str)
            and not isinstance(value, np.generic)
        ):
            return ["v", value]
        if isinstance(value, float):
            return ["f", value.hex()]
        if isinstance(value, np.generic) and value.dtype.kind in _DTYPE_KINDS:
            return ["g", value.dtype.str, value.tobytes().hex()]
        return ["u"]
    if kind == "a":
        return ["a", enc[1]]
    if kind == "r":
        return ["r", enc[2]]
    if kind == "o":
        return ["o", snap.entries[enc[1]].path]
    if kind == "s":
        path = static_paths.get(id(enc[1]))
        return ["s", path] if path is not None else ["u"]
    if kind == "t":
        items = [_encode(snap, e, static_paths) for e in enc[2]]
        if any(item[0] in ("s", "u") for item in items):
            return ["u"]  # a tuple of configuration: the session has it already
        return ["t", items]
    return ["u"]


def _static_paths(snap: Snapshot) -> dict[int, str]:
    """The first path at which each static object appears."""
    out: dict[int, str] = {}
    for entry in snap.entries:
        for key, enc in entry.items:
            if enc[0] == "s":
                out.setdefault(id(enc[1]), _item_path(entry, key))
    return out


def _item_path(entry: Entry, key: Any) -> str:
    if entry.kind == "obj":
        return f"{entry.path}.{key}" if entry.path else str(key)
    return f"{entry.path}[{key!r}]" if entry.kind == "dict" else f"{entry.path}[{key}]"


def to_payload(snap: Snapshot) -> bytes:
    """The snapshot as ``.npz`` bytes (see the module docstring)."""
    statics = _static_paths(snap)
    index = {
        "tick": snap.tick,
        "entries": [
            [
                e.path,
                e.kind,
                type(e.obj).__qualname__,
                [
                    [k, _encode(snap, enc, statics)]
                    for k, enc in e.items
                    if isinstance(k, str | int) and not isinstance(k, bool)
                ],
            ]
            for e in snap.entries
        ],
    }
    arrays = {f"a{i}": a for i, a in enumerate(snap.arrays)}
    arrays["index"] = np.frombuffer(json.dumps(index).encode(), dtype=np.uint8)
    out = io.BytesIO()
    np.savez_compressed(out, **arrays)  # type: ignore[arg-type]
    return out.getvalue()


def _no_constant(name: str) -> Any:
    raise SnapshotError(f"the snapshot index holds {name}, which JSON does not allow")


def read_payload(payload: bytes) -> tuple[dict[str, Any], list[np.ndarray]]:
    """The JSON index and the arrays of a payload, checked (SnapshotError if bad)."""
    try:
        archive = np.load(io.BytesIO(payload), allow_pickle=False)
        names = list(archive.files)
        if "index" not in names:
            raise SnapshotError("the snapshot has no index")
        if len(names) > MAX_ARRAYS + 1:
            raise SnapshotError(f"the snapshot has more than {MAX_ARRAYS} arrays")
        raw = archive["index"]
        if raw.dtype != np.uint8 or raw.ndim != 1 or raw.size > MAX_INDEX_BYTES:
            raise SnapshotError("the snapshot index must be UTF-8 JSON bytes")
        index = json.loads(raw.tobytes().decode("utf-8"), parse_constant=_no_constant)
        count = len(names) - 1
        arrays = []
        for i in range(count):
            array = archive[f"a{i}"]
            if array.dtype.kind not in _DTYPE_KINDS:
                raise SnapshotError(f"snapshot array a{i} has dtype {array.dtype}")
            arrays.append(array)
    except SnapshotError:
        raise
    except (ValueError, KeyError, OSError, EOFError, zipfile.BadZipFile, UnicodeDecodeError) as exc:
        raise SnapshotError(f"the snapshot cannot be read ({type(exc).__name__}: {exc})") from None
    if not isinstance(index, dict) or not isinstance(index.get("entries"), list):
        raise SnapshotError("the snapshot index must be a mapping with 'entries'")
    return index, arrays


class _FileRestore:
    """Maps a payload's paths onto a live session and restores through :class:`_Restore`."""

    def __init__(self, root: Any, index: dict[str, Any], arrays: list[np.ndarray]) -> None:
        self.live = capture(root)
        self.by_path = {e.path: e.obj for e in self.live.entries}
        self.statics: dict[str, Any] = {}
        for entry in self.live.entries:
            for key, enc in entry.items:
                if enc[0] == "s":
                    self.statics.setdefault(_item_path(entry, key), enc[1])
        self.index = index
        self.arrays = arrays
        self.classes = _value_classes()
        self.fish = int(getattr(getattr(getattr(root, "world", None), "fish", None), "n", -1))

    def run(self) -> int:
        raw_entries = self.index["entries"]
        if len(raw_entries) > MAX_ARRAYS:
            raise SnapshotError(f"the snapshot has more than {MAX_ARRAYS} objects")
        objects: dict[str, int] = {}
        entries: list[Entry] = []
        for raw in raw_entries:
            if not (isinstance(raw, list) and len(raw) == 4 and isinstance(raw[0], str)):
                raise SnapshotError("a snapshot index entry must be [path, kind, class, items]")
            path, kind, klass, items = raw
            obj = self.by_path.get(path)
            if obj is None:
                obj = self._new(path, kind, klass)
            elif type(obj).__qualname__ != klass:
                raise SnapshotError(
                    f"'{path}' is a {type(obj).__qualname__} here, {klass} in the file"
                )
            objects[path] = len(entries)
            entries.append(Entry(obj, path, kind, []))
        for entry, raw in zip(entries, raw_entries, strict=True):
            if not isinstance(raw[3], list):
                raise SnapshotError(f"'{entry.path}': items must be a list")
            for item in raw[3]:
                if not (isinstance(item, list) and len(item) == 2):
                    raise SnapshotError(f"'{entry.path}': an item must be [key, encoding]")
                key, enc = item
                if entry.kind == "obj" and key in _NOT_RESTORED:
                    continue
                entry.items.append((key, self._decode(enc, objects, entry.path)))
            self._check_shapes(entry)
        tick = self.index.get("tick", -1)
        _Restore(Snapshot(entries, self.arrays), prune=False).run()
        return int(tick) if isinstance(tick, int) and not isinstance(tick, bool) else -1

    def _new(self, path: str, kind: str, klass: str) -> Any:
        if kind == "list" and klass == "list":
            return []
        if kind == "dict" and klass == "dict":
            return {}
        cls = self.classes.get(klass)
        if kind != "obj" or cls is None:
            raise SnapshotError(f"the snapshot holds '{path}' ({klass}), which this session lacks")
        return object.__new__(cls)

    def _decode(self, enc: Any, objects: dict[str, int], where: str) -> tuple[Any, ...]:
        if not (isinstance(enc, list) and enc and isinstance(enc[0], str)):
            raise SnapshotError(f"'{where}': bad encoding {str(enc)[:40]}")
        kind = enc[0]
        if (
            kind == "v"
            and len(enc) == 2
            and (enc[1] is None or isinstance(enc[1], bool | int | str))
        ):
            return ("v", enc[1])
        if kind == "f" and len(enc) == 2 and isinstance(enc[1], str):
            try:
                return ("v", float.fromhex(enc[1]))
            except ValueError:
                raise SnapshotError(f"'{where}': bad float {enc[1][:30]!r}") from None
        if kind == "g" and len(enc) == 3:
            try:
                dtype = np.dtype(enc[1])
                if dtype.kind not in _DTYPE_KINDS:
                    raise TypeError(dtype)
                return ("v", np.frombuffer(bytes.fromhex(enc[2]), dtype=dtype)[0])
            except (TypeError, ValueError, IndexError):
                raise SnapshotError(f"'{where}': bad numpy scalar") from None
        if (
            kind == "a"
            and len(enc) == 2
            and isinstance(enc[1], int)
            and 0 <= enc[1] < len(self.arrays)
        ):
            return ("a", enc[1])
        if kind == "r" and len(enc) == 2 and isinstance(enc[1], dict):
            return ("r", None, enc[1])
        if kind == "o" and len(enc) == 2 and enc[1] in objects:
            return ("o", objects[enc[1]])
        if kind == "s" and len(enc) == 2 and isinstance(enc[1], str):
            # configuration the session has (or a lazy cache it has not built yet: kept)
            return ("s", self.statics[enc[1]]) if enc[1] in self.statics else ("keep",)
        if kind == "t" and len(enc) == 2 and isinstance(enc[1], list):
            return ("t", tuple, tuple(self._decode(e, objects, where) for e in enc[1]))
        if kind == "u":
            return ("keep",)
        raise SnapshotError(f"'{where}': bad encoding {str(enc)[:40]}")

    def _check_shapes(self, entry: Entry) -> None:
        groups: dict[int, set[int]] = {}
        for key, enc in entry.items:
            if enc[0] != "a":
                continue
            saved = self.arrays[enc[1]]
            current = _current(entry, key)
            if not isinstance(current, np.ndarray):
                continue
            where = f"{entry.path}.{key}"
            trailing = current.size == 0 or current.shape[1:] == saved.shape[1:]  # 0: not laid out
            if current.dtype != saved.dtype or current.ndim != saved.ndim or not trailing:
                raise SnapshotError(
                    f"'{where}' is {current.dtype}{list(current.shape)} here,"
                    f" {saved.dtype}{list(saved.shape)} in the file"
                )
            if current.ndim and current.shape[0] == self.fish and saved.shape != current.shape:
                raise SnapshotError(
                    f"'{where}' has {saved.shape[0]} rows, this world {self.fish} fish"
                )
            if current.ndim:
                groups.setdefault(current.shape[0], set()).add(saved.shape[0])
        for lengths in groups.values():
            if len(lengths) > 1:
                raise SnapshotError(
                    f"'{entry.path}': arrays of equal length now differ in the file"
                )


def _current(entry: Entry, key: Any) -> Any:
    obj = entry.obj
    if entry.kind == "obj":
        return getattr(obj, key, None) if isinstance(key, str) else None
    try:
        return obj[key]
    except (KeyError, IndexError, TypeError):
        return None


def restore_payload(payload: bytes, root: Any) -> int:
    """Restore a payload into ``root`` (a session from the same files); its tick."""
    index, arrays = read_payload(payload)
    return _FileRestore(root, index, arrays).run()
