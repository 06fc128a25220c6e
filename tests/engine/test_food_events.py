"""Food in events files and sessions: ``kind: flakes|pellets``, the live-food limit as a
located error in a file and as a refusal message for a drop in the studio."""

from __future__ import annotations

from pathlib import Path

import pytest
from scenarios import build_session

from btstudio.cli.main import main
from btstudio.engine.user_events import load_events
from btstudio.sim.food import FLAKES, PELLETS
from btstudio.yamlio import LoadError
from btstudio.yamlio.limits import FOOD_ALIVE_MAX


def test_drop_food_events_name_the_kind_and_default_to_pellets(tmp_path: Path) -> None:
    path = tmp_path / "e.yaml"
    path.write_text(
        "- {time: 1.0, type: drop_food, point: [0.5, 0.5, 0.2], kind: flakes, count: 4}\n"
        "- {time: 2.0, type: drop_food, point: [0.5, 0.4, 0.2]}\n",
        encoding="utf-8",
    )
    events = load_events(path, dt=0.05)
    assert [(e.kind, e.count) for e in events] == [("flakes", 4), ("pellets", 5)]
    assert events[0].to_dict(0.05)["kind"] == "flakes"
    s = build_session([("neon_tetra", 2)], seed=1, events=events)
    for _ in range(45):
        s.step()
    assert s.world.food.kind.tolist() == [FLAKES] * 4 + [PELLETS] * 5
    assert [e.kind for e in s.events] == ["flakes", "pellets"]


def test_an_unknown_food_kind_is_a_located_error(tmp_path: Path) -> None:
    path = tmp_path / "e.yaml"
    path.write_text(
        "- {time: 1.0, type: drop_food, point: [0.5, 0.5, 0.2], kind: worms}\n", encoding="utf-8"
    )
    with pytest.raises(LoadError) as err:
        load_events(path, dt=0.05)
    assert [str(p) for p in err.value.problems] == [
        f"{path}:1:62: food 'kind' must be one of flakes, pellets, got 'worms'"
    ]


def test_drops_past_the_live_food_limit_are_located_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "e.yaml"
    lines = [
        f"- {{time: {t}, type: drop_food, point: [0.5, 0.4, 0.2], count: 400}}" for t in (0, 10)
    ]
    lines.append("- {time: 20, type: drop_food, point: [0.5, 0.4, 0.2], count: 201}")
    lines.append("- {time: 30, type: drop_food, point: [0.5, 0.4, 0.2], count: 200}")
    lines.append("- {time: 631, type: drop_food, point: [0.5, 0.4, 0.2], count: 1000}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(LoadError) as err:
        load_events(path, dt=0.05)
    assert [str(p) for p in err.value.problems] == [
        f"{path}:3:62: this drop makes 1001 food items dropped within 600 s; "
        f"at most {FOOD_ALIVE_MAX} may be alive at once"
    ]  # the fourth fits (the refused third adds nothing), the fifth comes 601 s later
    assert main(["sim", "--seconds", "1", "--events", str(path)]) == 1
    assert capsys.readouterr().err.strip().splitlines() == [str(err.value.problems[0])]


def test_a_studio_drop_past_the_limit_is_refused_with_a_message() -> None:
    s = build_session([("neon_tetra", 2)], seed=1)
    assert s.drop_food([0.5, 0.45, 0.2], FOOD_ALIVE_MAX - 2, "flakes") is None
    why = s.drop_food([0.5, 0.45, 0.2], 5)
    assert why == (
        f"food refused: at most {FOOD_ALIVE_MAX} items may be in the water at once "
        f"({FOOD_ALIVE_MAX - 2} now, 5 more asked)"
    )
    assert s.world.food.alive_count == FOOD_ALIVE_MAX - 2 and len(s.events) == 1
    s.step()
    assert s.drop_food([0.5, 0.45, 0.2], 2) is None
    assert s.world.food.alive_count == FOOD_ALIVE_MAX
