"""An empty population in the studio (issue 15): the window opens with the aquarium
docked, the run steps, the tools act, the tank is drawn and 0 fish are shown."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtGui import QImage

ROOT = Path(__file__).resolve().parents[3]


def test_the_studio_opens_and_runs_an_empty_aquarium(make_window, qtbot, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource

    community = ROOT / "resources" / "aquariums" / "community.yaml"
    empty = tmp_path / "empty.yaml"
    text = community.read_text(encoding="utf-8").split("population:")[0]
    empty.write_text(text + "population: []\n", encoding="utf-8")
    window = make_window()
    source = SessionSource.from_files(empty, seed=2)
    assert source.problem is None
    panel = install(window, source, threaded=False)
    panel.view.pause()
    window.resize(1280, 800)
    qtbot.waitUntil(lambda: panel.view.renderer is not None, timeout=10000)
    for tool, where in (("feed", 0.5), ("tap", 0.5), ("select", 0.5)):
        panel.view.set_tool(tool)
        panel.view.click(panel.view.width() * where, panel.view.height() * where)
    for _ in range(10):
        panel.view.step_once()
    assert source.world.fish.n == 0 and source.time > 0.3
    assert np.isfinite(source.world.fish.position).all()
    panel.view.update()
    image = panel.view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB888)
    pixels = np.frombuffer(image.constBits(), np.uint8, count=image.sizeInBytes())
    assert pixels.std() > 20  # the tank, sand and decoration are drawn
    image.save(str(tmp_path / "empty_studio.png"))
