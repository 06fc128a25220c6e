"""Who stays in a corner zone, doing what: the diagnostics behind a soak run's
``max_corner_stuck_s`` (issue 15).

``python -m btstudio.engine.soak_debug [RUN] [--seconds S] [--top N] [--over S]`` steps
:data:`~btstudio.engine.soak.SOAK_RUNS` ``[RUN]`` (or its first ``S`` seconds) and prints
the ``N`` longest stays in a corner zone longer than ``--over`` seconds: the fish, its
species, and every half second of the stay its running leaf, position and speed. The
corner zone is the run report's (:meth:`~btstudio.sim.tank.Tank.in_corner` with half a
body length), so the longest stay printed is the report's figure.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, TextIO

import numpy as np

from btstudio.engine.soak import SOAK_RUNS, SoakRun, soak_session

if TYPE_CHECKING:
    from btstudio.engine.session import Session

SAMPLE_S = 0.5  # seconds between two samples of a stay


@dataclass
class Stay:
    """One fish's continuous stay in a corner zone."""

    fish: int
    species: str
    start_tick: int
    ticks: int = 0
    samples: list[tuple[int, str | None, tuple[float, float, float], float]] = field(
        default_factory=list
    )


def corner_stays(session: Session, seconds: float, over_s: float = 2.0) -> list[Stay]:
    """Every stay longer than ``over_s`` seconds while ``session`` runs ``seconds``,
    longest first; each stay is sampled every :data:`SAMPLE_S` (tick, leaf, position,
    speed)."""
    world = session.world
    every = max(1, int(round(SAMPLE_S / world.dt)))
    open_stays: dict[int, Stay] = {}
    done: list[Stay] = []
    ticks = int(round(seconds / world.dt))
    for tick in range(1, ticks + 1):
        session.step()
        fish = world.fish
        inside = world.tank.in_corner(fish.position, fish.radius, 0.5 * fish.body_length)
        for i in list(open_stays):
            if not inside[i]:
                ended = open_stays.pop(i)
                if ended.ticks * world.dt > over_s:
                    done.append(ended)
        for i in np.flatnonzero(inside).tolist():
            if i not in open_stays:
                name = world.species[int(fish.species[i])].name
                open_stays[i] = Stay(i, name, tick)
            stay = open_stays[i]
            if stay.ticks % every == 0:
                p = fish.position[i]
                speed = float(np.linalg.norm(fish.velocity[i]))
                stay.samples.append(
                    (tick, session.action_of(i), (float(p[0]), float(p[1]), float(p[2])), speed)
                )
            stay.ticks += 1
    done.extend(s for s in open_stays.values() if s.ticks * world.dt > over_s)
    done.sort(key=lambda s: -s.ticks)
    return done


def print_stays(stays: list[Stay], dt: float, top: int, stream: TextIO) -> None:
    """The ``top`` longest ``stays``, one line per sample, consecutive equal leaves merged."""
    print(f"{len(stays)} stays over the threshold", file=stream)
    for stay in stays[:top]:
        print(
            f"fish {stay.fish} ({stay.species}): {stay.ticks * dt:.1f} s from "
            f"t = {stay.start_tick * dt:.1f} s",
            file=stream,
        )
        last: str | None = ""
        for tick, leaf, (x, y, z), speed in stay.samples:
            shown = leaf if leaf != last else '"'
            last = leaf
            print(
                f"  t {tick * dt:8.1f}  {shown:<24} x {x:.3f} y {y:.3f} z {z:.3f} "
                f"speed {speed:.3f}",
                file=stream,
            )


def main(argv: list[str] | None = None, stream: TextIO = sys.stdout) -> int:
    """Parse the options, run the soak run and print its longest corner stays."""
    parser = argparse.ArgumentParser(prog="python -m btstudio.engine.soak_debug")
    parser.add_argument("run", nargs="?", type=int, default=0, choices=range(len(SOAK_RUNS)))
    parser.add_argument("--seconds", type=float, default=None)
    parser.add_argument("--top", type=int, default=5)
    parser.add_argument("--over", type=float, default=2.0)
    parser.add_argument("--seed", type=int, default=None)
    args = parser.parse_args(argv)
    base = SOAK_RUNS[args.run]
    run = SoakRun(
        base.name,
        base.seconds if args.seconds is None else args.seconds,
        base.fish,
        base.seed if args.seed is None else args.seed,
    )
    session = soak_session(run)
    stays = corner_stays(session, run.seconds, args.over)
    print_stays(stays, session.world.dt, args.top, stream)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
