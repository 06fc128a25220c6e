"""``btstudio`` / ``btstudio studio [TREE...]``: open the studio window.

With no files it opens the default tree (``trees/schooling_fish.yaml``, else any tree
in ``trees/``, else a new document). Qt is imported only when this command runs.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from btstudio.cli.errors import CliError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trees", nargs="*", metavar="TREE", help="tree files to open in tabs")
    parser.add_argument(
        "--recording",
        metavar="REC",
        default=None,
        help="open a recording (.btrec) in the aquarium, at its focus tick (e.g. a failure)",
    )


def run(args: argparse.Namespace) -> int:
    paths = [Path(p) for p in getattr(args, "trees", []) or []]
    recording = getattr(args, "recording", None)
    missing = [p for p in [*paths, *([Path(recording)] if recording else [])] if not p.is_file()]
    if missing:
        raise CliError([f"{p}:0:0: no such file" for p in missing], 1)
    if _no_display():  # Qt would abort with a multi-line message and exit code 134
        raise CliError(
            "btstudio: no display to open the studio on (set DISPLAY or use xvfb-run; "
            "'btstudio shot --window OUT.png' renders the window offscreen)",
            1,
        )
    try:
        from btstudio.ui.app import run_studio
    except ImportError as exc:  # pragma: no cover - Qt missing from the installation
        raise CliError(f"btstudio: the studio needs Qt (PySide6): {exc}", 1) from None
    return run_studio(paths, recording)


def _no_display() -> bool:
    """On Linux, whether there is neither an X11/Wayland display nor a chosen Qt platform."""
    env = os.environ
    return sys.platform.startswith("linux") and not any(
        env.get(name) for name in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")
    )
