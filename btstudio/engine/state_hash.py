"""``state_hash``: one SHA-256 over a session's evolving state.

It digests exactly what a :class:`~btstudio.engine.snapshot.Snapshot` holds (fish
arrays, needs, threats, food, clock, every random generator's state, the trees'
per-agent state and random streams, steering and animation state, statistics), walked
in the snapshot's deterministic order, so two sessions with the same inputs stepped to
the same tick hash the same - in another process too - and any drift, even one bit of
one float, changes it. Static configuration is not hashed (it is an input), nor are the
events still pending (an input, not state), the optional steering debug record or an
attached debugger.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

import numpy as np

from btstudio.engine.snapshot import WIRING, Enc, Snapshot, capture

# Not state: inputs (pending events; the files a tree includes and their edited texts,
# named by absolute path, which differs between a run and its replay), the debugger and
# the optional debug record, and lazily built caches (their keys are id()s, which differ
# between identical sessions); the radar's index ``method`` (both give the same lists, so
# the same run: tests/engine/test_radar_methods.py).
HASH_SKIP = WIRING | {
    "method",
    "pending",
    "last_debug",
    "_facts_key",
    "_obstacle_key",
    "_obstacle_tree",
    "_mate_groups",
    "_all",
    "_intruders",
    "_species_order",
    "_small",
    "_everyone",
    "_slot_species",
    "_last_line",
    "_anim_direct",
    "includes",
    "overrides",
}


def _value(h: Any, value: Any) -> None:
    if isinstance(value, np.generic):
        h.update(f"g{value.dtype.str}".encode())
        h.update(value.tobytes())
    elif isinstance(value, float):
        h.update(b"f" + value.hex().encode())
    else:
        h.update(f"{type(value).__name__}:{value!r}".encode())


def _encoding(h: Any, snap: Snapshot, enc: Enc) -> None:
    kind = enc[0]
    h.update(kind.encode())
    if kind == "v":
        _value(h, enc[1])
    elif kind == "a":
        array = snap.arrays[enc[1]]
        h.update(f"{array.dtype.str}{array.shape}".encode())
        h.update(np.ascontiguousarray(array).tobytes())
    elif kind == "r":
        h.update(json.dumps(enc[2], sort_keys=True, default=str).encode())
    elif kind == "o":
        h.update(snap.entries[enc[1]].path.encode())
    elif kind == "t":
        h.update(str(len(enc[2])).encode())
        for item in enc[2]:
            _encoding(h, snap, item)
    elif kind == "x":
        h.update(repr(sorted(repr(v) for v in enc[2])).encode())


def snapshot_hash(snap: Snapshot) -> str:
    """Hex SHA-256 of a snapshot (static references are left out)."""
    h = hashlib.sha256()
    for entry in snap.entries:
        h.update(f"\x00{entry.kind}:{entry.path}".encode())
        for key, enc in entry.items:
            if enc[0] == "s":
                continue
            h.update(f"\x01{key!r}".encode())
            _encoding(h, snap, enc)
    return h.hexdigest()


def state_hash(root: Any) -> str:
    """Hex SHA-256 of ``root``'s state now (a Session, or a bare World)."""
    return snapshot_hash(capture(root, HASH_SKIP))
