"""Record the kernel manifest of the cold-start warm-up (:mod:`btstudio.engine.kernel_warmup`).

``python -m btstudio.cli.kernel_manifest_writer`` runs :data:`RECORDED_RUNS` in a fresh
interpreter on an empty ``NUMBA_CACHE_DIR`` (the warm-up switched off) and rewrites
``btstudio/engine/kernel_manifest.py`` with every kernel signature each run compiled
first, callees included. Run it after adding a kernel or changing a kernel's arguments;
``--check`` only lists the signatures the manifest lacks (exit status 1 if any).
"""

from __future__ import annotations

import argparse
import ast
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from btstudio.engine.kernel_warmup import SWITCH, Entry, describe

RECORDED_RUNS = {
    "sim": ["sim", "--seconds", "1"],
    "anim": ["sim", "--seconds", "1", "--animate"],
}
"""Group -> ``btstudio`` command; a group holds what its run compiled beyond the earlier."""

MANIFEST_PATH = Path(__file__).resolve().parents[1] / "engine" / "kernel_manifest.py"


def record(groups: dict[str, Sequence[str]]) -> dict[str, list[Entry]]:
    """Run ``btstudio`` commands (group -> argv) in this process, one after the other,
    and return the kernel signatures each compiled first (callees included)."""
    import contextlib
    import gc
    import io

    from numba.core.dispatcher import Dispatcher

    from btstudio.cli.main import main

    known: set[Entry] = set()
    out: dict[str, list[Entry]] = {}
    for group, argv in groups.items():
        with contextlib.redirect_stdout(io.StringIO()):
            main(list(argv))
        found = []
        for obj in gc.get_objects():
            if isinstance(obj, Dispatcher) and obj.py_func.__module__.startswith("btstudio."):
                for sig in obj.signatures:
                    entry = (obj.py_func.__module__, obj.py_func.__name__, describe(sig))
                    if entry not in known:
                        known.add(entry)
                        found.append(entry)
        out[group] = sorted(found)
    return out


def _record_cold() -> dict[str, list[Entry]]:
    """:func:`record` of :data:`RECORDED_RUNS` in a child on an empty cache."""
    import tempfile

    with tempfile.TemporaryDirectory(prefix="btstudio-kernels-") as cache:
        code = (
            "from btstudio.cli.kernel_manifest_writer import record, RECORDED_RUNS\n"
            "print(repr(record(RECORDED_RUNS)))\n"
        )
        env = {**os.environ, "NUMBA_CACHE_DIR": cache, SWITCH: "0"}
        result = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
        )
    # the child prints a literal (dict of lists of string tuples): read it, never run it
    recorded: dict[str, list[Entry]] = ast.literal_eval(result.stdout.strip().splitlines()[-1])
    return recorded


def _write_manifest(path: Path, recorded: dict[str, list[Entry]]) -> None:
    """Write the manifest module of ``recorded`` to ``path``."""
    from btstudio.yamlio import atomic_write_text

    lines = [
        '"""Every kernel signature a run compiles (written by ``python -m',
        "btstudio.cli.kernel_manifest_writer``; read by :mod:`.kernel_warmup`).",
        "",
        "``sim``: ``btstudio sim``; ``anim``: what ``--animate`` adds. Entries are (module,",
        'kernel, repr of the numba argument types)."""',
        "",
        "# fmt: off",
        "MANIFEST: dict[str, list[tuple[str, str, str]]] = {",
    ]
    for group, found in recorded.items():
        lines.append(f'    "{group}": [')
        for module, name, text in found:
            lines += ["        (", f'            "{module}",', f'            "{name}",']
            lines += [f'            "{chunk}"' for chunk in _chunks(text)]
            lines[-1] += ","
            lines.append("        ),")
        lines.append("    ],")
    lines += ["}", "# fmt: on", ""]
    atomic_write_text(path, "\n".join(lines))


def _chunks(text: str, width: int = 80) -> list[str]:
    """``text`` cut after ", " into pieces of at most about ``width`` characters."""
    pieces, line = [], ""
    for part in text.split(", "):
        piece = part if not line else ", " + part
        if line and len(line) + len(piece) > width:
            pieces.append(line + ", ")
            line = part
        else:
            line += piece
    return [*pieces, line]


def main(argv: Sequence[str]) -> int:
    """Rewrite the manifest; with ``--check`` list what it lacks instead (exit 1 if any)."""
    parser = argparse.ArgumentParser(
        prog="python -m btstudio.cli.kernel_manifest_writer",
        description="record the kernels a cold 'btstudio sim' compiles into"
        " btstudio/engine/kernel_manifest.py",
    )
    parser.add_argument(
        "--check", action="store_true", help="only list what the manifest lacks (exit 1 if any)"
    )
    args = parser.parse_args(list(argv))
    recorded = _record_cold()
    if not args.check:
        _write_manifest(MANIFEST_PATH, recorded)
        return 0
    from btstudio.engine.kernel_manifest import MANIFEST
    from btstudio.engine.kernel_warmup import entries

    listed = set(entries(MANIFEST))
    missing = [e for group in recorded.values() for e in group if e not in listed]
    for module, name, text in missing:
        sys.stdout.write(f"missing: {module}.{name}{text}\n")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
