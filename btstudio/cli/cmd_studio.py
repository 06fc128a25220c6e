"""``btstudio`` / ``btstudio studio [TREE...]``: open the studio window.

With no files it opens the default tree (``trees/community_fish.yaml``, else any tree
in ``trees/``, else a new document). Qt is imported only when this command runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from btstudio.cli.errors import CliError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trees", nargs="*", metavar="TREE", help="tree files to open in tabs")


def run(args: argparse.Namespace) -> int:
    paths = [Path(p) for p in getattr(args, "trees", []) or []]
    missing = [p for p in paths if not p.is_file()]
    if missing:
        raise CliError([f"{p}:0:0: no such file" for p in missing], 1)
    try:
        from btstudio.ui.app import run_studio
    except ImportError as exc:  # pragma: no cover - Qt missing from the installation
        raise CliError(f"btstudio: the studio needs Qt (PySide6): {exc}", 1) from None
    return run_studio(paths)
