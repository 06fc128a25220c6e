"""Node statuses (FORMATS.md §2) and their compact array encoding.

Statuses travel through the population tick as ``int8`` numpy arrays, one entry per
agent; :data:`NOT_VISITED` (0) marks "this node was not ticked for that agent" in the
per-tick summaries, so a freshly zeroed array means "nothing visited".
"""

from __future__ import annotations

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
STATUS_DTYPE = np.int8
SUCCESS = np.int8(Status.SUCCESS)
FAILED = np.int8(Status.FAILED)
RUNNING = np.int8(Status.RUNNING)
ERROR = np.int8(Status.ERROR)

StatusArray = npt.NDArray[np.int8]

_NAMES = {int(s): s.name for s in Status}
_NAMES[NOT_VISITED] = "NONE"


def status_name(value: int) -> str:
    """The name of an encoded status (``"NONE"`` for :data:`NOT_VISITED`)."""
    return _NAMES[int(value)]


def filled(count: int, status: int) -> StatusArray:
    """An array of ``count`` copies of ``status``."""
    return np.full(count, status, dtype=STATUS_DTYPE)


def as_statuses(result: Any, count: int) -> StatusArray:
    """Normalise what a leaf returned into a status array of length ``count``.

    Accepts a :class:`Status` (or its int) for every agent, a boolean array (a
    condition: True is SUCCESS, False is FAILED) or an array of encoded statuses.
    """
    if isinstance(result, Status | int | np.integer) and not isinstance(result, bool | np.bool_):
        return filled(count, int(result))
    arr = np.asarray(result)
    if arr.dtype == np.bool_:
        out = np.where(arr, SUCCESS, FAILED).astype(STATUS_DTYPE, copy=False)
    else:
        out = arr.astype(STATUS_DTYPE, copy=False)
    if out.shape != (count,):
        if out.ndim == 0:
            return filled(count, int(out))
        raise ValueError(f"a leaf returned {out.shape[0] if out.ndim else 0} statuses for "
                         f"{count} agents")
    if count and (out.min() < Status.SUCCESS or out.max() > Status.ERROR):
        raise ValueError("a leaf returned a value that is not a status")
    return out
