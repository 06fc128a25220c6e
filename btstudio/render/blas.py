"""Limiting BLAS threads: many small matrix products (skinning) are slower multithreaded.

On a busy machine with few cores, OpenBLAS's thread hand-off costs more than the small
products the renderer does per frame (measured: 30 ms → 6 ms per frame of 35 fish). The
frame loop therefore runs under :func:`blas_threads` (1 thread), which restores the
previous setting afterwards. Works with the OpenBLAS that numpy/scipy wheels bundle;
does nothing when no OpenBLAS is loaded.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache

_SETTERS = (
    "scipy_openblas_set_num_threads64_",
    "openblas_set_num_threads64_",
    "openblas_set_num_threads",
)
_GETTERS = (
    "scipy_openblas_get_num_threads64_",
    "openblas_get_num_threads64_",
    "openblas_get_num_threads",
)


@cache
def _libraries() -> tuple[tuple[object, object], ...]:
    """(setter, getter) of every OpenBLAS loaded into this process."""
    found = []
    try:
        with open("/proc/self/maps", encoding="utf-8") as maps:
            paths = {
                line.split()[-1] for line in maps if "openblas" in line.lower() and "/" in line
            }
    except OSError:
        return ()
    for path in sorted(paths):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        setter = next((getattr(lib, n) for n in _SETTERS if hasattr(lib, n)), None)
        getter = next((getattr(lib, n) for n in _GETTERS if hasattr(lib, n)), None)
        if setter is not None and getter is not None:
            found.append((setter, getter))
    return tuple(found)


def set_blas_threads(count: int) -> list[int]:
    """Set the thread count of every loaded OpenBLAS; returns the previous counts.

    A library already at ``count`` is left alone: OpenBLAS's setter takes its thread
    pool's lock and reconfigures it, and the view asks for 1 thread every frame while the
    simulation thread already holds the count at 1."""
    import numpy  # noqa: F401 - make sure numpy's BLAS is loaded before looking

    previous = []
    for setter, getter in _libraries():
        previous.append(int(getter()))  # type: ignore[operator]
        if previous[-1] != count:
            setter(ctypes.c_int(count))  # type: ignore[operator]
    return previous


@contextmanager
def blas_threads(count: int = 1) -> Iterator[None]:
    """Run the block with ``count`` BLAS threads, then restore the previous setting."""
    previous = set_blas_threads(count)
    try:
        yield
    finally:
        for (setter, _), n in zip(_libraries(), previous, strict=False):
            if n != count:
                setter(ctypes.c_int(n))  # type: ignore[operator]
