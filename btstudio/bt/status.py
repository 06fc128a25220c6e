"""Node statuses (FORMATS.md §2) and their compact array encoding.

Statuses travel through the population tick as integer numpy arrays (``intp``, so they
can index the lookup tables below without a cast), one entry per agent;
:data:`NOT_VISITED` (0) marks "this node was not ticked for that agent" in the per-tick
summaries (stored as ``int8``), so a zeroed array means "nothing visited".

The ``IS_*`` / ``NOT_*`` tables turn a status array into a boolean mask with one fancy
index (``IS_RUNNING[statuses]``), much cheaper than a ufunc comparison for the small
arrays of small populations.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum
from typing import Any

import numpy as np
import numpy.typing as npt


class Status(IntEnum):
    """The four results of ticking a node."""

    SUCCESS = 1
    FAILED = 2
    RUNNING = 3
    ERROR = 4

    @classmethod
    def parse(cls, name: str) -> Status:
        """The status called ``name`` (``"SUCCESS"`` ...); ``KeyError`` otherwise."""
        return cls[name]


NOT_VISITED = 0
STATUS_DTYPE = np.intp
SUMMARY_DTYPE = np.int8
SUCCESS = np.intp(Status.SUCCESS)
FAILED = np.intp(Status.FAILED)
RUNNING = np.intp(Status.RUNNING)
ERROR = np.intp(Status.ERROR)

StatusArray = npt.NDArray[np.intp]

try:  # numpy's C count_nonzero without the Python-level dispatch wrapper (hot path)
    from numpy._core._multiarray_umath import count_nonzero as count_true
except ImportError:  # pragma: no cover - other numpy layouts
    count_true = np.count_nonzero


def _table(*members: Status) -> npt.NDArray[np.bool_]:
    table = np.zeros(len(Status) + 1, dtype=bool)
    for member in members:
        table[int(member)] = True
    table.flags.writeable = False
    return table


IS_SUCCESS = _table(Status.SUCCESS)
IS_FAILED = _table(Status.FAILED)
IS_RUNNING = _table(Status.RUNNING)
IS_ERROR = _table(Status.ERROR)
NOT_SUCCESS = _table(Status.FAILED, Status.RUNNING, Status.ERROR)
NOT_FAILED = _table(Status.SUCCESS, Status.RUNNING, Status.ERROR)
FINISHED = _table(Status.SUCCESS, Status.FAILED, Status.ERROR)


def mapping(**changes: Status) -> npt.NDArray[np.intp]:
    """A table mapping each status to itself except ``changes`` (``FAILED=RUNNING``)."""
    table = np.arange(len(Status) + 1, dtype=STATUS_DTYPE)
    for name, target in changes.items():
        table[int(Status.parse(name))] = int(target)
    table.flags.writeable = False
    return table


_SINGLE = [np.array([v], dtype=STATUS_DTYPE) for v in range(-1, len(Status) + 1)]  # -1 .. 4
_NAMES = {int(s): s.name for s in Status}
_NAMES[NOT_VISITED] = "NONE"


def status_name(value: int) -> str:
    """The name of an encoded status (``"NONE"`` for :data:`NOT_VISITED`)."""
    return _NAMES[int(value)]


TEMPLATE_MAX = 256  # up to this many agents, fresh arrays are copies of a kept template
_TEMPLATES: dict[tuple[int, int], StatusArray] = {}


def filled(count: int, status: int | np.integer[Any]) -> StatusArray:
    """A fresh array of ``count`` copies of ``status``."""
    if count == 1:
        return _SINGLE[int(status) + 1].copy()
    if count <= TEMPLATE_MAX:  # copying a template beats empty + fill on small arrays
        key = (count, int(status))
        template = _TEMPLATES.get(key)
        if template is None:
            template = _TEMPLATES[key] = np.full(count, status, dtype=STATUS_DTYPE)
            template.flags.writeable = False
        return template.copy()
    out = np.empty(count, dtype=STATUS_DTYPE)
    out.fill(status)
    return out


def _kept(cache: list[np.ndarray], count: int, make: Callable[[int], np.ndarray]) -> np.ndarray:
    """``make(count)``; for small counts built once, read-only, and kept in ``cache``."""
    if count > TEMPLATE_MAX:
        return make(count)
    while len(cache) <= count:
        made = make(len(cache))
        made.flags.writeable = False
        cache.append(made)
    return cache[count]


def _zeros_intp(count: int) -> np.ndarray:
    return np.zeros(count, dtype=STATUS_DTYPE)


def _falses(count: int) -> np.ndarray:
    return np.zeros(count, dtype=bool)


def _trues(count: int) -> np.ndarray:
    return np.ones(count, dtype=bool)


_RANGES: list[np.ndarray] = []
_ZEROS: list[np.ndarray] = []
_NOBODY: list[np.ndarray] = []
_TRUES: list[np.ndarray] = []


def positions(count: int) -> np.ndarray:
    """``np.arange(count)``, read-only (kept for small counts): index positions that a
    caller only reads."""
    return _kept(_RANGES, count, np.arange)


def zeros(count: int) -> np.ndarray:
    """``np.zeros(count, dtype=intp)``, read-only (kept for small counts): child
    indices that a caller only reads."""
    return _kept(_ZEROS, count, _zeros_intp)


def nobody(count: int) -> np.ndarray:
    """A read-only boolean array of ``count`` False values (kept for small counts)."""
    return _kept(_NOBODY, count, _falses)


def all_true(count: int) -> np.ndarray:
    """A fresh boolean array of ``count`` True values."""
    mask = _kept(_TRUES, count, _trues)
    return mask.copy() if count <= TEMPLATE_MAX else mask


_FROM_BOOL = np.array([FAILED, SUCCESS], dtype=STATUS_DTYPE)  # a condition's answer
_VALID = np.array([False, True, True, True, True, False])  # index clipped to 0..5
_INTP, _BOOL = np.dtype(STATUS_DTYPE), np.dtype(np.bool_)


def as_statuses(result: Any, count: int) -> StatusArray:
    """Normalise what a leaf returned into a status array of length ``count``.

    Accepts a :class:`Status` (or its int) for every agent, a boolean array (a
    condition: True is SUCCESS, False is FAILED) or an array of encoded statuses.
    Raises ``ValueError`` for anything else (wrong length, not a status). Lookup tables,
    not ufuncs: this runs for every leaf visit.
    """
    if type(result) is np.ndarray:
        arr = result
        if arr.dtype is _INTP and arr.shape == (count,):  # the common answer: check, done
            if count_true(_VALID.take(arr, mode="clip")) != count:
                raise ValueError("a leaf returned a value that is not a status")
            return arr
        if arr.dtype is _BOOL and arr.shape == (count,):  # a condition's answer
            return _FROM_BOOL[arr.astype(_INTP)]  # (an intp index: uint8 indices cast slowly)
    elif isinstance(result, int | np.integer) and not isinstance(result, bool | np.bool_):
        if not 1 <= int(result) <= 4:
            raise ValueError(f"a leaf returned {result!r}, which is not a status")
        return filled(count, int(result))
    else:
        arr = np.asarray(result)
    kind = arr.dtype.kind
    if kind == "b":
        out = _FROM_BOOL[arr.astype(_INTP)] if arr.ndim else _FROM_BOOL[int(arr)]
    elif kind in "iu":
        out = arr.astype(STATUS_DTYPE, copy=False)
        if out.ndim and count_true(_VALID.take(out, mode="clip")) != out.size:
            raise ValueError("a leaf returned a value that is not a status")
    else:
        raise ValueError(f"a leaf returned {arr.dtype} values, not statuses")
    if out.shape != (count,):
        if out.ndim == 0:
            value = int(out)
            if not 1 <= value <= 4:
                raise ValueError(f"a leaf returned {value!r}, which is not a status")
            return filled(count, value)
        raise ValueError(
            f"a leaf returned {out.shape[0] if out.ndim else 0} statuses for {count} agents"
        )
    return out
