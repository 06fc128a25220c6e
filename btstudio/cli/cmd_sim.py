"""``btstudio sim``: run an aquarium headless and print a JSON metrics report.

Options: ``--aquarium FILE`` (default: the shipped community aquarium), ``--seconds S``
(simulated time, default 60), ``--seed K`` (default: the aquarium's seed), ``--fish N``
(scales the population to N fish, keeping the species mix), ``--json OUT`` (also write
the report there), ``--species DIR`` (species files; default the project's ``species/``
folder), ``--radar`` (``kdtree`` or ``grid``). The report fields are documented in
:mod:`btstudio.engine.run_metrics`; the same inputs give the same report except
``wall_s``, ``ticks_per_s`` and ``us_per_fish_tick``.

By default the fish run their behaviour trees through the engine session (each species
its file's ``tree:``, else ``community_fish``); ``--tree FILE`` makes every
species run that tree, ``--events FILE`` replays user events (a YAML/JSON list of
``{time, type: drop_food|tap, point, strength}``), ``--animate`` also runs the
locomotion, ``--log FILE`` writes the trees' ``Log`` records as JSON lines
``{tick, time, fish, tree, node, status, level, message}``, ``--record OUT`` also
writes a recording that ``btstudio replay`` re-runs (:mod:`btstudio.engine.recording`),
and ``--steering-only`` runs the session without trees: every fish swims under its
species' default steering profile. With trees the report adds per species
``branches``, ``food_eaten``, ``flee_events``, ``chases`` (and ``feints``); every report
ends with ``state_hash``; see :mod:`btstudio.engine.sim_report`.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from btstudio.cli.errors import CliError
from btstudio.project_files import DEFAULT_AQUARIUM
from btstudio.sim.radar import METHODS
from btstudio.yamlio import LoadError, atomic_write_text, limits

if TYPE_CHECKING:
    from btstudio.engine.session import Session


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--aquarium",
        metavar="FILE",
        default=str(DEFAULT_AQUARIUM),
        help="aquarium file (default: the community aquarium)",
    )
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds")
    parser.add_argument("--seed", type=int, default=None, help="random seed (default: file's)")
    parser.add_argument(
        "--fish", type=int, default=None, metavar="N", help="scale the population to N fish"
    )
    parser.add_argument("--json", metavar="OUT", default=None, help="also write the report")
    parser.add_argument(
        "--species",
        metavar="DIR",
        default=None,
        help="folder of species files (default: ./species if present)",
    )
    parser.add_argument("--radar", choices=METHODS, default="kdtree", help="radar index")
    parser.add_argument(
        "--tree",
        metavar="FILE",
        default=None,
        help="tree file every species runs (default: each species' own)",
    )
    parser.add_argument(
        "--events", metavar="FILE", default=None, help="user events to replay (YAML or JSON list)"
    )
    parser.add_argument("--animate", action="store_true", help="also run the locomotion")
    parser.add_argument(
        "--record", metavar="OUT", default=None, help="also write a recording (.btrec) of the run"
    )
    parser.add_argument(
        "--log",
        metavar="FILE",
        default=None,
        help="write the trees' Log records there, one JSON object per line",
    )
    parser.add_argument(
        "--steering-only",
        action="store_true",
        help="no trees: every fish under its species' default profile",
    )


def _emit(report: dict[str, object], json_path: str | None) -> int:
    """Print the report as JSON (and write it to ``json_path`` when given)."""
    text = json.dumps(report, indent=2) + "\n"
    if json_path:
        try:
            atomic_write_text(json_path, text)
        except OSError as exc:
            raise CliError(f"btstudio sim: cannot write '{json_path}': {exc.strerror}", 1) from None
    print(text, end="")
    return 0


def usage_check(value: object, item: limits.Limit, option: str) -> None:
    """Refuse an option value outside its documented limit: a usage error (exit 2)."""
    message = limits.check(value, item, option)
    if message is not None:
        raise CliError(f"btstudio: usage error: {message}", 2)


def check_run_length(seconds: float, dt: float) -> None:
    """A run is at most :data:`~btstudio.yamlio.limits.RUN_TICKS_MAX` steps of ``dt``."""
    steps = round(seconds / dt)  # as the run counts them (run_metrics.timed_run)
    if steps > limits.RUN_TICKS_MAX:
        raise CliError(
            f"btstudio: usage error: --seconds {seconds:g} is {steps} steps of {dt:g} s;"
            f" a run is at most {limits.RUN_TICKS_MAX} steps",
            2,
        )


def run(args: argparse.Namespace) -> int:
    usage_check(args.seconds, limits.RUN_SECONDS, "--seconds")
    if args.fish is not None:
        usage_check(args.fish, limits.FISH, "--fish")
    if args.seed is not None:
        usage_check(args.seed, limits.SEED, "--seed")
    if args.steering_only and args.record:
        raise CliError("btstudio: usage error: --record needs the trees (not --steering-only)", 2)
    return _run_session(args)


def _run_session(args: argparse.Namespace) -> int:
    """Run the engine session (behaviour trees drive the fish unless ``--steering-only``)."""
    from btstudio.doc.tree_data import TreeData
    from btstudio.engine.kernel_warmup import warm_kernels
    from btstudio.engine.loading import load_session_inputs, load_world_inputs
    from btstudio.engine.session import Session
    from btstudio.engine.user_events import load_events

    if args.species and not Path(args.species).is_dir():
        raise CliError(f"btstudio sim: species folder '{args.species}' does not exist", 1)
    try:
        if args.steering_only:
            aquarium, species = load_world_inputs(args.aquarium, args.species or None)
            trees: dict[str, TreeData] = {}
            tree_for: dict[str, str] = {}
        else:
            aquarium, species, trees, tree_for = load_session_inputs(
                args.aquarium, args.species or None, None, args.tree
            )
        check_run_length(args.seconds, aquarium.dt)
        events = load_events(args.events, aquarium.dt) if args.events else []
        warm_kernels(["sim", "anim"] if args.animate else ["sim"])  # cold cache: 2 processes
        session = Session(
            aquarium,
            species,
            trees,
            seed=args.seed,
            fish_count=args.fish,
            tree_for=tree_for or None,
            events=events,
            animate=args.animate,
            radar_method=args.radar,
            steering_only=args.steering_only,
        )
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    except KeyError as exc:
        raise CliError(f"btstudio sim: {exc.args[0]}", 1) from None
    if not args.log:
        return _emit(_report(args, session), args.json)
    from btstudio.engine.tree_log import JsonLinesWriter

    try:
        with open(args.log, "w", encoding="utf-8") as stream:
            session.log.sinks.append(JsonLinesWriter(stream))
            report = _report(args, session)
    except OSError as exc:
        raise CliError(f"btstudio sim: cannot write '{args.log}': {exc.strerror}", 1) from None
    return _emit(report, args.json)


def _report(args: argparse.Namespace, session: Session) -> dict[str, Any]:
    """Run ``session`` for the report (through a recorder with ``--record``)."""
    from btstudio.engine.sim_report import run_session_report

    if not args.record:
        return run_session_report(session, args.seconds)
    from btstudio.cli.cmd_replay import record_run

    return record_run(args, session)
