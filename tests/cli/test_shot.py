"""``btstudio shot``: offscreen PNGs without a display, and one-line errors."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from btstudio.render.png import decode_png

ROOT = Path(__file__).resolve().parents[2]


def _shot(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "PYOPENGL_PLATFORM")}
    return subprocess.run(
        [sys.executable, "-m", "btstudio", "shot", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_shot_writes_a_png_without_a_display(tmp_path: Path) -> None:
    out = tmp_path / "tank.png"
    result = _shot(str(out), "--seconds", "0.5", "--seed", "3", "--size", "320x180")
    assert result.returncode == 0, result.stderr
    image = decode_png(out.read_bytes())
    assert image.shape == (180, 320, 3)
    assert image.std() > 15


def test_overlays_and_follow_change_the_picture(tmp_path: Path) -> None:
    plain, over = tmp_path / "a.png", tmp_path / "b.png"
    args = ["--seconds", "0.2", "--seed", "3", "--size", "240x135", "--follow", "2"]
    assert _shot(str(plain), *args).returncode == 0
    result = _shot(str(over), *args, "--overlays", "forces,velocity,feelers")
    assert result.returncode == 0, result.stderr
    a, b = decode_png(plain.read_bytes()), decode_png(over.read_bytes())
    assert np.any(a != b)
    again = tmp_path / "c.png"
    assert _shot(str(again), *args).returncode == 0
    assert again.read_bytes() == plain.read_bytes()  # same seed, same picture


IDLE_TREE = """btstudio: tree/1
name: idle
root:
  id: root
  type: PrioritySelector
  children:
    - id: idle
      type: Mock
      params: {statuses: [RUNNING]}
"""


def test_tree_option_is_the_tree_the_fish_run(tmp_path: Path) -> None:
    idle = tmp_path / "idle.yaml"
    idle.write_text(IDLE_TREE, encoding="utf-8")
    args = ["--seconds", "1", "--seed", "3", "--size", "240x135"]
    default, idling = tmp_path / "a.png", tmp_path / "b.png"
    assert _shot(str(default), *args).returncode == 0
    result = _shot(str(idling), *args, "--tree", str(idle))
    assert result.returncode == 0, result.stderr
    assert default.read_bytes() != idling.read_bytes()


@pytest.mark.parametrize(
    ("args", "code", "message"),
    [
        (["--size", "big"], 2, "btstudio shot: --size 'big': expected WxH, e.g. 1280x720"),
        (["--overlays", "radar,fog"], 2, "btstudio shot: --overlays: unknown overlay 'fog'"),
        (["--aquarium", "missing.yaml"], 1, "missing.yaml: no such file (given as --aquarium)"),
        (["--seconds", "nan"], 2, "btstudio shot: --seconds must be between 0 and 86400"),
        (
            ["--seed", "-1"],
            2,
            "btstudio shot: --seed must be a whole number in [0, 9223372036854775807]",
        ),
    ],
)
def test_bad_arguments_fail_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], code: int, message: str
) -> None:
    from btstudio.cli.main import main

    assert main(["shot", str(tmp_path / "x.png"), "--seconds", "0", *args]) == code
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(message), lines
    assert not (tmp_path / "x.png").exists()


def test_follow_of_a_missing_fish_fails_in_one_line(tmp_path: Path) -> None:
    result = _shot(str(tmp_path / "x.png"), "--seconds", "0", "--follow", "999")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines == ["btstudio shot: --follow 999: there are 35 fish (0..34)"], result.stderr
    assert not (tmp_path / "x.png").exists()


def test_broken_aquarium_file_is_refused_with_its_location(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "btstudio: aquarium/1\nname: x\ntank: {width: -1, height: 0.5, depth: 0.4}\n",
        encoding="utf-8",
    )
    result = _shot(str(tmp_path / "x.png"), "--aquarium", str(bad))
    assert result.returncode == 1
    assert result.stderr.startswith(f"{bad}:3:")
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("window", [False, True])
def test_broken_tree_file_is_refused_with_its_location(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], window: bool
) -> None:
    from btstudio.cli.main import main

    bad = tmp_path / "bad.yaml"
    bad.write_text("btstudio: tree/1\nname: x\nroot:\n  id: r\n  type: Nope\n", encoding="utf-8")
    argv = ["shot", str(tmp_path / "x.png"), "--tree", str(bad)] + (["--window"] if window else [])
    assert main(argv) == 1
    message = f"{bad}:5:9: [node 'r'] unknown node type 'Nope' (not in the node registry)\n"
    assert capsys.readouterr().err == message
    assert not (tmp_path / "x.png").exists()


def test_window_refuses_options_it_would_ignore(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from btstudio.cli.main import main

    out = tmp_path / "w.png"
    assert main(["shot", str(out), "--window", "--seconds", "9", "--view", "top"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "btstudio shot --window: --seconds, --view only apply to the aquarium shot "
        "(--window takes --tree and --size)"
    ]
    assert not out.exists()
