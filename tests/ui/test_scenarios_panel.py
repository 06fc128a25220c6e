"""The studio's Scenarios tab: runs in the background while the GUI stays live, shows
PASS/FAIL with the worst seed, and a failed row opens its recording at the failure."""

from __future__ import annotations

import sys
from pathlib import Path

from PySide6.QtCore import Qt, QTimer

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scenario"))
from scenario_helpers import ONLY_TETRAS, write_scenario

from btstudio.ui.scenarios_panel import FAIL_COLOUR, PASS_COLOUR, ScenariosPanel

BODY = f"""fish: {ONLY_TETRAS}
seconds: 1.5
seeds: [0, 1]
events:
  - {{time: 0.5, type: tap, point: [0.6, 0.3, 0.45], strength: 2}}
expect:
  - {{name: they flee, species: neon_tetra, metric: flee_events, at_least: 1}}
  - {{name: never, species: neon_tetra, metric: food_eaten, at_least: 50}}
"""


def double_click(qtbot, panel: ScenariosPanel, item) -> None:  # type: ignore[no-untyped-def]
    """As a user does: press and release, then the double click on the row."""
    pos = panel.tree.visualItemRect(item).center()
    qtbot.mouseClick(panel.tree.viewport(), Qt.MouseButton.LeftButton, pos=pos)
    qtbot.mouseDClick(panel.tree.viewport(), Qt.MouseButton.LeftButton, pos=pos)


def test_run_results_and_the_failure_recording(qtbot, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    write_scenario(tmp_path, BODY, "flight.yaml")
    (tmp_path / "broken.yaml").write_text("btstudio: scenario/1\nname: b\n", encoding="utf-8")
    opened: list[tuple[Path, int | None]] = []
    panel = ScenariosPanel([tmp_path], lambda p, t: bool(opened.append((p, t))) or True, workers=1)
    qtbot.addWidget(panel)
    panel.show()
    qtbot.waitUntil(lambda: panel.loaded)
    top = [panel.tree.topLevelItem(i) for i in range(panel.tree.topLevelItemCount())]
    assert [t.text(0) for t in top] == ["broken", "flight"]
    assert top[0].text(1) == "invalid" and "missing required key 'expect'" in top[0].toolTip(0)
    flight = top[1]
    assert [flight.child(i).text(0) for i in range(2)] == [
        "they flee: neon_tetra flee_events >= 1 (whole run)",
        "never: neon_tetra food_eaten >= 50 (whole run)",
    ]
    during_run: list[bool] = []  # the GUI thread's timer firing, and whether a run was on
    timer = QTimer()
    timer.timeout.connect(lambda: during_run.append(panel.running))
    timer.start(5)
    panel.tree.setCurrentItem(flight.child(1))
    qtbot.mouseClick(panel.run_selected, Qt.MouseButton.LeftButton)
    assert panel.running and not panel.run_all.isEnabled()
    qtbot.waitUntil(lambda: not panel.running, timeout=300_000)
    timer.stop()
    assert any(during_run)  # the GUI thread kept running its timers while the run went on
    assert flight.text(1) == "FAIL" and flight.foreground(1).color() == FAIL_COLOUR
    good, bad = flight.child(0), flight.child(1)
    assert good.text(1) == "PASS" and good.foreground(1).color() == PASS_COLOUR
    assert good.text(3) == "2/2"
    assert bad.text(1) == "FAIL" and bad.text(2) == "0 (seed 0)" and bad.text(3) == "0/2"
    assert panel.status.text() == "1 passed, 1 failed (1 scenarios, 2 runs)"
    double_click(qtbot, panel, bad)
    assert len(opened) == 1
    path, tick = opened[0]
    assert path.name == "flight-seed0.btrec" and path.exists() and tick == 45
    double_click(qtbot, panel, good)
    assert len(opened) == 1  # a passing row opens nothing
