"""``btstudio sweep SCENARIO --vary KEY=LO:HI:STEPS [...]``: vary species or steering
parameters over a scenario's seeds.

Keys: ``species.NAME.FIELD`` (e.g. ``species.neon_tetra.max_speed=0.10:0.20:5``) and
``steering.PROFILE.BEHAVIOUR.PARAM`` (e.g. ``steering.school.cohesion.weight=0.5:2:4``);
several ``--vary`` make a grid. Writes ``<name>-sweep.csv`` (one row per run: the
values, the seed, each expectation and every metric) and one PNG plot per expectation
into ``--out`` (default ``out/sweeps``), and prints the best setting per expectation.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from btstudio.cli.cmd_test import add_run_options, check_run_options, progress_bar
from btstudio.cli.errors import CliError
from btstudio.yamlio import LoadError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", metavar="SCENARIO", help="scenario file")
    parser.add_argument(
        "--vary",
        action="append",
        required=True,
        metavar="KEY=LO:HI:STEPS",
        help="a parameter and its range (repeat for a grid)",
    )
    add_run_options(parser)
    parser.add_argument(
        "--out",
        default="out/sweeps",
        metavar="DIR",
        help="folder for the CSV and the plots (default out/sweeps)",
    )


def run(args: argparse.Namespace) -> int:
    import dataclasses

    from btstudio.scenario.overrides import OverrideError, parse_vary
    from btstudio.scenario.scenario_file import load_scenario
    from btstudio.scenario.sweep import run_sweep, write_outputs

    check_run_options(args)
    try:
        varies = [parse_vary(text) for text in args.vary]
    except OverrideError as exc:
        raise CliError(f"btstudio: usage error: {exc}", 2) from None
    try:
        scenario = load_scenario(args.scenario)
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    if args.seeds is not None:
        scenario = dataclasses.replace(scenario, seeds=tuple(range(args.seeds)))
    try:
        sweep = run_sweep(scenario, varies, args.workers, args.scheduler, progress_bar(True))
    except (OverrideError, ValueError) as exc:
        raise CliError(f"btstudio sweep: {exc}", 1) from None
    try:
        written = write_outputs(sweep, Path(args.out))
    except OSError as exc:
        raise CliError(
            f"btstudio sweep: cannot write into '{args.out}': {exc.strerror}", 1
        ) from None
    seeds = len(scenario.seeds)
    for k, exp in enumerate(scenario.expectations):
        point, held, worst = sweep.best(k)
        setting = ", ".join(f"{key}={v:g}" for key, v in zip(sweep.keys, point, strict=True))
        worst_text = "no data" if worst is None else f"{worst:g}"
        print(
            f"best for {exp.describe()}: {setting} ({held}/{seeds} seeds hold, worst {worst_text})"
        )
    for path in written:
        print(f"wrote {path}")
    return 0
