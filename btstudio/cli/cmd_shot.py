"""``btstudio shot OUT.png``: render the aquarium offscreen to a PNG (no display needed).

Runs the aquarium for ``--seconds`` of simulated time at its fixed step, then draws one
frame on a headless EGL context (Mesa's surfaceless platform), with the chosen debug
overlays, from a camera preset or following a fish. ``--window`` renders the whole studio
window instead (through the editor's ``btstudio.ui.window_shot.render_window``).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from btstudio.cli.errors import CliError
from btstudio.yamlio.limits import SEED

VIEWS = ("front", "top", "side", "three_quarter")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("out", metavar="OUT.png", help="where to write the PNG")
    parser.add_argument("--aquarium", metavar="FILE", help="aquarium file (default: community)")
    parser.add_argument("--tree", metavar="FILE", help="behaviour tree the fish run")
    parser.add_argument(
        "--seconds",
        type=float,
        default=3.0,
        metavar="S",
        help="simulated seconds before the shot (default 3)",
    )
    parser.add_argument("--seed", type=int, default=None, metavar="K", help="random seed")
    parser.add_argument(
        "--overlays",
        default="",
        metavar="LIST",
        help="comma list of overlays, or 'all' (radar, feelers, avoidance, bender, "
        "forces, velocity, depth, provenance, target, labels, rest)",
    )
    parser.add_argument(
        "--follow",
        type=int,
        default=None,
        metavar="FISH",
        help="follow fish number FISH (overlays then show that fish only)",
    )
    parser.add_argument("--size", default="1280x720", metavar="WxH", help="image size")
    parser.add_argument("--view", default="front", choices=VIEWS, help="camera preset")
    parser.add_argument("--window", action="store_true", help="render the whole studio window")


def _size(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"(\d+)[xX](\d+)", text.strip())
    if not match:
        raise CliError(f"btstudio shot: --size {text!r}: expected WxH, e.g. 1280x720", 2)
    w, h = int(match.group(1)), int(match.group(2))
    if not (16 <= w <= 8192 and 16 <= h <= 8192):
        raise CliError(f"btstudio shot: --size {text}: width and height must be 16..8192", 2)
    return w, h


def _check_file(option: str, value: str | None) -> None:
    if value is not None and not Path(value).is_file():
        raise CliError(f"{value}: no such file (given as {option})", 1)


def _check_output(out: str) -> None:
    """File problems of the output (exit 1, one line): a folder, or no folder to write in."""
    path = Path(out)
    if path.is_dir():
        raise CliError(f"btstudio shot: {out}: is a directory (give a .png file name)", 1)
    if not path.parent.is_dir():
        raise CliError(f"btstudio shot: {out}: the folder '{path.parent}' does not exist", 1)


def run(args: argparse.Namespace) -> int:
    size = _size(args.size)
    _check_file("--aquarium", args.aquarium)
    _check_file("--tree", args.tree)
    _check_output(args.out)
    if not args.out.lower().endswith(".png"):
        raise CliError(f"btstudio shot: {args.out}: the output must be a .png file", 2)
    if not 0 <= args.seconds <= 24 * 3600:  # also refuses nan
        raise CliError("btstudio shot: --seconds must be between 0 and 86400", 2)
    if args.seed is not None and not SEED.contains(args.seed):
        raise CliError(f"btstudio shot: --seed must be a whole number in {SEED.interval}", 2)
    if args.tree is not None:
        _check_tree(args.tree)
    if args.window:
        _refuse_aquarium_options(args)
        return _window_shot(args, size)
    from btstudio.render.overlays import OverlaySelection

    try:
        overlays = OverlaySelection.parse(args.overlays)
    except ValueError as exc:
        raise CliError(f"btstudio shot: --overlays: {exc}", 2) from exc
    from btstudio.ui.gl.platform import PlatformError, use_egl

    try:
        use_egl()  # before anything imports OpenGL
    except PlatformError as exc:
        raise CliError(f"btstudio shot: {exc}", 1) from exc
    from btstudio.sim.aquarium_file import load_aquarium
    from btstudio.yamlio import LoadError

    if args.aquarium is not None:
        try:
            load_aquarium(Path(args.aquarium))
        except LoadError as exc:
            raise CliError(exc.lines(), 1) from None
    from btstudio.ui.aquarium.offscreen import shot
    from btstudio.ui.gl.egl_context import EglError

    try:
        shot(
            args.out,
            args.aquarium,
            args.seconds,
            args.seed,
            overlays,
            args.follow,
            size,
            args.view,
            tree=args.tree,
        )
    except EglError as exc:
        raise CliError(f"btstudio shot: no headless OpenGL: {exc}", 1) from exc
    except ValueError as exc:
        raise CliError(f"btstudio shot: {exc}", 2) from exc
    except OSError as exc:
        raise CliError(
            f"btstudio shot: cannot write '{args.out}': {exc.strerror or exc}", 1
        ) from None
    return 0


# Options that only shape the aquarium picture, with their defaults.
_AQUARIUM_ONLY = {
    "aquarium": None,
    "seconds": 3.0,
    "seed": None,
    "overlays": "",
    "follow": None,
    "view": "front",
}


def _refuse_aquarium_options(args: argparse.Namespace) -> None:
    """``--window`` renders the studio as it opens; say so rather than ignore options."""
    given = [
        f"--{name}" for name, default in _AQUARIUM_ONLY.items() if getattr(args, name) != default
    ]
    if given:
        raise CliError(
            f"btstudio shot --window: {', '.join(given)} only apply to the aquarium shot "
            "(--window takes --tree and --size)",
            2,
        )


def _window_shot(args: argparse.Namespace, size: tuple[int, int]) -> int:
    """The studio window via the editor's ``render_window``; without a display, under Xvfb.

    Qt's window (and its GL aquarium dock) needs a window system; when there is none and
    ``xvfb-run`` is installed, the command re-runs itself on a private virtual display.
    """
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        xvfb = shutil.which("xvfb-run")
        if xvfb is None:
            raise CliError("btstudio shot --window: no display and no xvfb-run to make one", 1)
        screen = f"-screen 0 {size[0] + 64}x{size[1] + 64}x24"
        argv = [
            xvfb,
            "-a",
            "-s",
            screen,
            sys.executable,
            "-m",
            "btstudio",
            "shot",
            args.out,
            "--window",
            "--size",
            f"{size[0]}x{size[1]}",
        ]
        if args.tree:
            argv += ["--tree", args.tree]
        result = subprocess.run(argv, capture_output=True, text=True, check=False)
        if result.returncode != 0:
            lines = [ln for ln in result.stderr.strip().splitlines() if ln.strip()]
            raise CliError(lines[-1:] or ["btstudio shot --window failed"], result.returncode)
        return 0
    from btstudio.ui.window_shot import render_window

    render_window(args.out, tree_path=args.tree, size=size)
    return 0


def _check_tree(path: str) -> None:
    """Refuse a broken tree file with its located errors."""
    from btstudio.doc.tree_load import load_tree
    from btstudio.engine.node_types import make_registry
    from btstudio.yamlio import LoadError

    try:
        load_tree(path, make_registry())
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
