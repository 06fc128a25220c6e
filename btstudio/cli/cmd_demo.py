"""``btstudio demo``: a guided tour of every behaviour, in the studio or headless.

With a display it opens the studio and plays the demo script in the aquarium (the same
as Help ▸ Demo): each chapter announced above the aquarium, the camera following one fish
with a few overlays on it. Without a display, or with ``--out DIR``, it plays the script
headless: it writes ``DIR/demo-report.json`` (per chapter the branches each species spent
its seconds in, the tree nodes that ran, and which of the script's behaviours were seen)
and one render per chapter following the chapter's fish (``--no-renders`` skips them),
and prints where they are. ``--script FILE`` plays another demo script
(:mod:`btstudio.scenario.demo_script`); ``--seed K`` another seed.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from btstudio.cli.errors import CliError

if TYPE_CHECKING:
    from btstudio.engine.session import Session
    from btstudio.scenario.demo_run import Render
    from btstudio.scenario.demo_script import DemoChapter

RENDER_SIZE = (1280, 720)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--script", metavar="FILE", default=None, help="demo script to play")
    parser.add_argument("--seed", type=int, default=None, metavar="K", help="random seed")
    parser.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="play headless and write the report and renders into DIR (default: out/demo)",
    )
    parser.add_argument(
        "--headless", action="store_true", help="play headless even when there is a display"
    )
    parser.add_argument("--no-renders", action="store_true", help="headless: no PNG renders")


def run(args: argparse.Namespace) -> int:
    from btstudio.scenario.demo_script import load_demo
    from btstudio.yamlio import LoadError

    if args.seed is not None and not 0 <= args.seed < 2**63:
        raise CliError("btstudio demo: --seed must be between 0 and 2**63 - 1", 2)
    if args.script is not None and not Path(args.script).is_file():
        raise CliError(f"{args.script}:0:0: no such file (given as --script)", 1)
    try:
        script = load_demo(args.script)
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    from btstudio.cli.cmd_studio import _no_display

    if args.out is None and not args.headless and not _no_display():
        from btstudio.ui.app import run_studio

        return run_studio(demo=script.source)
    out = Path(args.out or "out/demo")
    if out.exists() and not out.is_dir():
        raise CliError(f"btstudio demo: --out {out}: not a directory", 1)
    out.mkdir(parents=True, exist_ok=True)
    return _headless(script.source, out, args.seed, not args.no_renders)


def _headless(script_path: str, out: Path, seed: int | None, renders: bool) -> int:
    from btstudio.engine.session import Session
    from btstudio.scenario.demo_run import run_demo
    from btstudio.scenario.demo_script import load_demo
    from btstudio.yamlio import atomic_write_text

    render = None
    if renders:
        from btstudio.ui.gl.platform import PlatformError, use_egl

        try:
            use_egl()  # before anything imports OpenGL
        except PlatformError as exc:
            raise CliError(f"btstudio demo: {exc} (--no-renders plays without them)", 1) from exc
        render = _renderer(out)
    script = load_demo(script_path)
    kwargs: dict[str, object] = {"animate": True}
    if seed is not None:
        kwargs["seed"] = seed
    session = Session.from_files(script.aquarium_path, **kwargs)  # type: ignore[arg-type]
    report = run_demo(script, session, session.seed, render=render, progress=print)
    path = out / "demo-report.json"
    atomic_write_text(path, json.dumps(report, indent=2) + "\n")
    seen = [b for b, v in report["behaviours"].items() if v["seen"]]
    print(f"behaviours seen: {', '.join(seen) or 'none'}")
    if report["not_seen"]:
        print(f"not seen this run: {', '.join(report['not_seen'])}", file=sys.stderr)
    print(f"wrote {path}")
    for chapter in report["chapters"]:
        if "render" in chapter:
            print(f"wrote {chapter['render']}")
    return 0


def _renderer(out: Path) -> Render:
    """The per-chapter render: the followed fish with the chapter's overlays on it."""
    from btstudio.ui.aquarium.offscreen import shot
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.gl.egl_context import EglError

    def render(session: Session, chapter: DemoChapter, number: int, fish: int | None) -> str:
        slug = re.sub(r"[^a-z0-9]+", "-", chapter.title.lower().split(" - ")[0]).strip("-")
        path = out / f"demo-{number:02d}-{slug}.png"
        try:
            shot(
                path,
                seconds=0.0,
                overlays=frozenset(chapter.overlays) if fish is not None else frozenset(),
                follow=fish,
                size=RENDER_SIZE,
                source=SessionSource(session),
            )
        except EglError as exc:
            raise CliError(f"btstudio demo: no headless OpenGL: {exc}", 1) from exc
        return str(path)

    return render
