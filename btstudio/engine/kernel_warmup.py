"""On a cold kernel cache, compile a run's kernels in two processes at once.

numba compiles a kernel on its first call and keeps the machine code in its on-disk
cache (``NUMBA_CACHE_DIR``, else ``__pycache__``), so only the first run after an
install (or an edit of the kernel's module) pays - about 25 s of CPU for
``btstudio sim``, all in one process. One kernel's compilation cannot be split, but two
processes can compile different kernels side by side into the same cache. So, when the
cache is cold, :func:`warm_kernels` starts one child process (``python -m
btstudio.engine.kernel_warmup``) and both work through the same list of compile units
(:func:`units`: a kernel module, or a package whose kernels call each other's), largest
first (:data:`ORDER`): each takes the next unit nobody has claimed yet (a claim is a file
created exclusively in a directory the two share), so whichever is free compiles next and
the two finish close together. The parent then waits for the child; the run afterwards
loads the child's kernels from the cache. On a warm cache it only looks for one cache
index file per kernel and returns.

What is compiled is the manifest (:mod:`.kernel_manifest`): every signature a run
compiles, recorded from runs on an empty cache by ``python -m
btstudio.cli.kernel_manifest_writer`` (``--check`` lists what it lacks). A kernel
missing from it, or a child that fails, costs only time: the run compiles what it
calls, as without the warm-up. Compiling from the manifest is compiling on first call,
ahead of time - the same code, the same cache entries.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from btstudio.engine.kernel_manifest import MANIFEST

Entry = tuple[str, str, str]  # module, function, repr of the argument types

SWITCH = "BTSTUDIO_KERNEL_WARMUP"
"""Environment variable: ``0`` turns the warm-up off (recording the manifest does)."""

JOINED = ("btstudio.steering", "btstudio.anim")
"""Packages whose kernels call the kernels of their other modules: one compile unit each
(a process compiling a kernel compiles its callees)."""

ORDER = (
    "btstudio.sim.radar_kernels",
    "btstudio.steering",
    "btstudio.anim",
    "btstudio.fish.kernels",
    "btstudio.bt.compiled_kernel",
    "btstudio.fish.rivalry_kernels",
    "btstudio.sim.motion_kernels",
    "btstudio.engine.metrics_kernels",
)
"""Compile units, most CPU first (CPU seconds of a cold ``sim --seconds 1`` in one
process, measured at load ~4: radar ~8, steering ~9, the fish's kernels ~7, rivalry ~4,
motion ~2, metrics ~2; the trees' interpreter ~4.5 at load ~5); the animation, compiled
for ``--animate`` and the studio, goes early as the steering's peer; units not named here
come after, in manifest order."""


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
    # a literal argument (a call site passing a constant): ``Literal[int](0)``
    namespace["Literal"] = {int: types.literal}
    namespace["int"] = int
    try:
        sig = eval(text, {"__builtins__": {}}, namespace)  # the manifest's own text
    except (NameError, SyntaxError, TypeError, AttributeError, KeyError):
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


def _unit(module: str) -> str:
    for package in JOINED:
        if module.startswith(package + "."):
            return package
    return module


def units(todo: Sequence[Entry]) -> list[tuple[str, list[Entry]]]:
    """``todo`` as compile units (name, entries in manifest order), in :data:`ORDER`."""
    groups: dict[str, list[Entry]] = {}
    for entry in todo:
        groups.setdefault(_unit(entry[0]), []).append(entry)
    rank = {name: k for k, name in enumerate(ORDER)}
    return sorted(groups.items(), key=lambda unit: rank.get(unit[0], len(ORDER)))


def compile_claimed(todo: Sequence[Entry], claims: Path) -> list[str]:
    """Compile each unit of ``todo`` that this process claims first in the directory
    ``claims`` (the other process skips it); returns the names of the units it took."""
    taken = []
    for name, group in units(todo):
        try:
            os.close(os.open(claims / name, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            continue  # the other process has it
        except OSError:  # the directory is gone: the parent finished without us
            break
        compile_entries(group)
        taken.append(name)
    return taken


def warm_kernels(groups: Sequence[str]) -> bool:
    """Compile the kernels of ``groups`` in this process and a child process at once if
    the cache is cold; returns whether it did (False: warm, nothing to do)."""
    if os.environ.get(SWITCH) == "0":
        return False
    todo = entries(groups)
    if not todo or not is_cold(todo):
        return False
    claims = Path(tempfile.mkdtemp(prefix="btstudio-warmup-"))
    child = None
    command = [sys.executable, "-m", "btstudio.engine.kernel_warmup", str(claims), *groups]
    with contextlib.suppress(OSError):  # no child: this process claims every unit
        child = subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    try:
        compile_claimed(todo, claims)
    finally:
        if child is not None:
            child.wait()
        shutil.rmtree(claims, ignore_errors=True)
    return True


def main(argv: Sequence[str]) -> int:
    """The child: ``argv`` is the claims directory, then the groups."""
    if argv:
        compile_claimed(entries(argv[1:]), Path(argv[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
