"""On a cold kernel cache, compile a run's kernels in two processes at once.

numba compiles a kernel on its first call and keeps the machine code in its on-disk
cache (``NUMBA_CACHE_DIR``, else ``__pycache__``), so only the first run after an
install (or an edit of the kernel's module) pays - about 30 s of CPU for
``btstudio sim``, all in one process. One kernel's compilation cannot be split, but two
processes can compile different kernels side by side into the same cache. So, when the
cache is cold, :func:`warm_kernels` starts one child process (``python -m
btstudio.engine.kernel_warmup``) that compiles the steering and animation kernels,
compiles the others (radar, motion, metrics, the fish's kernels) itself, then waits for
the child; the run afterwards loads the child's kernels from the cache. On a warm cache
it only looks for one cache index file per kernel and returns.

What is compiled is the manifest (:mod:`.kernel_manifest`): every signature a run
compiles, recorded from runs on an empty cache by ``python -m
btstudio.cli.kernel_manifest_writer`` (``--check`` lists what it lacks). A kernel
missing from it, or a child that fails, costs only time: the run compiles what it
calls, as without the warm-up. Compiling from the manifest is compiling on first call,
ahead of time - the same code, the same cache entries.
"""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from btstudio.engine.kernel_manifest import MANIFEST

Entry = tuple[str, str, str]  # module, function, repr of the argument types

SWITCH = "BTSTUDIO_KERNEL_WARMUP"
"""Environment variable: ``0`` turns the warm-up off (recording the manifest does)."""

CHILD_MODULES = ("btstudio.steering.", "btstudio.anim.")
"""Kernels the child compiles (about half of a cold ``sim``); the parent does the rest."""


def entries(groups: Iterable[str]) -> list[Entry]:
    """The manifest entries of ``groups`` (``sim``, ``anim``), each once, in order."""
    seen: dict[Entry, None] = {}
    for group in groups:
        for entry in MANIFEST.get(group, ()):
            seen.setdefault(entry, None)
    return list(seen)


def _dispatcher(module: str, name: str) -> Any:
    """The kernel ``module.name``, None if a stale entry names nothing (any more)."""
    try:
        return getattr(importlib.import_module(module), name, None)
    except ImportError:
        return None


def _signature(text: str) -> tuple[Any, ...] | None:
    """The numba argument types written as ``repr`` gives them, or None if unreadable."""
    from numba.core import types

    namespace = dict(vars(types))
    namespace["bool"] = types.boolean
    try:
        sig = eval(text, {"__builtins__": {}}, namespace)  # the manifest's own text
    except (NameError, SyntaxError, TypeError, AttributeError):
        return None
    return sig if isinstance(sig, tuple) else None


def describe(sig: Sequence[Any]) -> str:
    """numba argument types as manifest text: C-contiguous arrays in numba's short form
    (``float64[:, ::1]``), anything else as its ``repr``; :func:`_signature` reads it."""
    from numba.core import types

    def one(t: Any) -> str:
        if isinstance(t, types.Array) and t.layout == "C" and t.mutable and t.aligned:
            return f"{t.dtype}[{':, ' * (t.ndim - 1)}::1]"
        if isinstance(t, types.UniTuple):
            return f"UniTuple({one(t.dtype)}, {t.count})"
        if isinstance(t, types.Tuple):
            return f"Tuple({many(t.types)})"
        return repr(t)

    def many(ts: Sequence[Any]) -> str:
        parts = [one(t) for t in ts]
        return "(" + ", ".join(parts) + ("," if len(parts) == 1 else "") + ")"

    return many(sig)


def _index_file(dispatcher: Any) -> Path | None:
    """The cache index file of ``dispatcher``, None when it keeps no disk cache."""
    try:
        return Path(dispatcher._cache._cache_file._index_path)
    except AttributeError:  # no cache (NullCache) or another numba layout
        return None


def is_cold(todo: Sequence[Entry]) -> bool:
    """True when some kernel of ``todo`` has no cache index yet (never compiled here)."""
    for module, name, _ in todo:
        index = _index_file(_dispatcher(module, name))
        if index is not None and not index.exists():
            return True
    return False


def compile_entries(todo: Iterable[Entry]) -> int:
    """Compile (or load from the cache) every signature of ``todo``; how many there were."""
    done = 0
    for module, name, text in todo:
        dispatcher, sig = _dispatcher(module, name), _signature(text)
        if dispatcher is None or sig is None or not hasattr(dispatcher, "compile"):
            continue
        dispatcher.compile(sig)
        done += 1
    return done


def _split(todo: Sequence[Entry]) -> tuple[list[Entry], list[Entry]]:
    mine = [e for e in todo if not e[0].startswith(CHILD_MODULES)]
    child = [e for e in todo if e[0].startswith(CHILD_MODULES)]
    return mine, child


def warm_kernels(groups: Sequence[str]) -> bool:
    """Compile the kernels of ``groups`` in this process and a child process at once if
    the cache is cold; returns whether it did (False: warm, nothing to do)."""
    if os.environ.get(SWITCH) == "0":
        return False
    todo = entries(groups)
    if not todo or not is_cold(todo):
        return False
    mine, theirs = _split(todo)
    child = None
    if theirs:
        command = [sys.executable, "-m", "btstudio.engine.kernel_warmup", *groups]
        try:
            child = subprocess.Popen(
                command,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        except OSError:  # no child: this process compiles all of it
            mine = todo
    try:
        compile_entries(mine)
    finally:
        if child is not None:
            child.wait()
    return True


def main(argv: Sequence[str]) -> int:
    """The child: compile its share of the groups ``argv``."""
    compile_entries(_split(entries(argv))[1])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
