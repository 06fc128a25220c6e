"""The corner-stay diagnostics behind ``make soak``'s corner figure (issue 15)."""

from __future__ import annotations

import io

import numpy as np
import pytest

from btstudio.engine.session import Session
from btstudio.engine.sim_report import run_session_report
from btstudio.engine.soak import SoakRun, soak_session
from btstudio.engine.soak_debug import corner_stays, main, print_stays


def _cornered(run: SoakRun) -> Session:
    """``run``'s session with fish 0 put deep into the back-left corner, at rest, above
    the plants."""
    session = soak_session(run)
    f = session.world.fish
    f.position[0] = [f.radius[0] + 0.005, 0.4, f.radius[0] + 0.005]
    f.velocity[0] = 0.0
    return session


def test_the_longest_stay_found_is_the_run_reports_corner_figure() -> None:
    run = SoakRun("8 s", 8.0, 35)
    session = _cornered(run)
    dt = session.world.dt
    stays = corner_stays(session, run.seconds, over_s=0.0)
    report = run_session_report(_cornered(run), run.seconds)
    assert stays and report["max_corner_stuck_s"] > 0.0
    assert round(stays[0].ticks * dt, 4) == report["max_corner_stuck_s"]
    worst = stays[0]
    assert (worst.fish, worst.start_tick) == (0, 1)
    assert worst.species == session.world.species[int(session.world.fish.species[0])].name
    # sampled every half second from the first tick of the stay, with the running leaf
    assert [s[0] for s in worst.samples] == list(range(1, worst.ticks + 1, 15))
    assert all(leaf for _, leaf, _, _ in worst.samples)
    assert np.allclose(worst.samples[0][2][1], 0.4, atol=0.01)
    out = io.StringIO()
    print_stays(stays, dt, 1, out)
    lines = out.getvalue().splitlines()
    assert lines[0] == f"{len(stays)} stays over the threshold"
    assert lines[1] == (f"fish 0 ({worst.species}): {worst.ticks * dt:.1f} s from t = {dt:.1f} s")
    assert len(lines) == 2 + len(worst.samples)


def test_the_command_line_refuses_an_unknown_run(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["7"])
    assert stop.value.code == 2
    assert "invalid choice: 7" in capsys.readouterr().err
