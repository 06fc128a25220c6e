"""``btstudio demo`` headless: the report, one render per chapter, one-line errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from btstudio.project_files import DEFAULT_AQUARIUM
from btstudio.render.png import decode_png

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = f"""\
btstudio: demo/1
name: two
aquarium: {DEFAULT_AQUARIUM}
behaviours:
  flee: [flee]
chapters:
  - title: Calm - nothing happens
    hour: 10
    seconds: 0.5
    follow: neon_tetra
    overlays: [velocity]
  - title: A tap - the tetras flee
    hour: 10
    seconds: 1
    follow: neon_tetra
    shows: [flee]
    overlays: [feelers, velocity]
    events:
      - {{time: 0.1, type: tap, point: [0.6, 0.25, 0.45], strength: 3}}
"""


def _demo(*args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "PYOPENGL_PLATFORM")}
    return subprocess.run(
        [sys.executable, "-m", "btstudio", "demo", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_headless_demo_writes_its_report_and_a_render_per_chapter(tmp_path: Path) -> None:
    script = tmp_path / "two.yaml"
    script.write_text(SCRIPT)
    out = tmp_path / "out"
    result = _demo("--script", str(script), "--out", str(out), "--seed", "2")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[:2] == ["Demo 1/2: Calm - nothing happens", "Demo 2/2: A tap - the tetras flee"]
    assert "behaviours seen: flee" in lines
    report = json.loads((out / "demo-report.json").read_text())
    assert f"wrote {out / 'demo-report.json'}" in lines
    assert report["seed"] == 2 and report["not_seen"] == []
    renders = [c["render"] for c in report["chapters"]]
    assert [Path(r).name for r in renders] == ["demo-01-calm.png", "demo-02-a-tap.png"]
    for render in renders:
        assert f"wrote {render}" in lines
        image = decode_png(Path(render).read_bytes())
        assert image.shape == (720, 1280, 3) and image.std() > 10
    assert isinstance(report["chapters"][1]["followed_fish"], int)


def test_demo_errors_are_one_line(tmp_path: Path) -> None:
    missing = _demo("--script", str(tmp_path / "nope.yaml"), "--out", str(tmp_path))
    assert missing.returncode == 1
    assert (
        missing.stderr.strip() == f"{tmp_path / 'nope.yaml'}:0:0: no such file (given as --script)"
    )
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCRIPT.replace("hour: 10\n    seconds: 1", "hour: 30\n    seconds: 1"))
    refused = _demo("--script", str(bad), "--out", str(tmp_path / "o"), "--no-renders")
    assert refused.returncode == 1
    assert refused.stderr.strip() == f"{bad}:13:11: 'hour' must be <= 24, got 30"
    file = tmp_path / "file"
    file.write_text("x")
    good = tmp_path / "two.yaml"
    good.write_text(SCRIPT)
    clash = _demo("--script", str(good), "--out", str(file), "--no-renders")
    assert clash.returncode == 1
    assert clash.stderr.strip() == f"btstudio demo: --out {file}: not a directory"
