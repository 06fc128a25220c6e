"""``btstudio trace``: exact output bytes, defaults, options and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from btstudio.cli.main import main

TREE = """\
btstudio: tree/1
name: demo
root:
  id: root
  type: PrioritySelector
  children:
    - id: guard
      type: Mock
      params: {statuses: [FAILED, FAILED, SUCCESS], by: tick}
    - id: seq
      type: Sequence
      children:
        - {id: a, type: Mock, params: {statuses: [SUCCESS]}}
        - {id: b, type: Mock, params: {statuses: [RUNNING]}}
"""

EXPECTED = (
    '{"tick": 1, "time": 0.1, "status": "RUNNING", "visited": [["root", "RUNNING"], '
    '["guard", "FAILED"], ["seq", "RUNNING"], ["a", "SUCCESS"], ["b", "RUNNING"]], '
    '"aborted": []}\n'
    '{"tick": 2, "time": 0.2, "status": "RUNNING", "visited": [["root", "RUNNING"], '
    '["guard", "FAILED"], ["seq", "RUNNING"], ["b", "RUNNING"]], "aborted": []}\n'
    '{"tick": 3, "time": 0.3, "status": "SUCCESS", "visited": [["root", "SUCCESS"], '
    '["guard", "SUCCESS"]], "aborted": ["b", "seq"]}\n'
)


@pytest.fixture
def tree_file(tmp_path: Path) -> Path:
    path = tmp_path / "demo.yaml"
    path.write_text(TREE, encoding="utf-8")
    return path


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["trace", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def _sorted_aborts(text: str) -> str:
    lines = []
    for line in text.splitlines():
        record = json.loads(line)
        record["aborted"] = sorted(record["aborted"])
        lines.append(json.dumps(record))
    return "\n".join(lines) + "\n"


def test_output_is_one_json_object_per_tick(tree_file: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    code, out, err = _run(capsys, str(tree_file), "--ticks", "3")
    assert (code, err) == (0, "")
    assert _sorted_aborts(out) == EXPECTED
    assert [list(json.loads(line)) for line in out.splitlines()] == [
        ["tick", "time", "status", "visited", "aborted"]
    ] * 3


def test_defaults_are_ten_ticks_dt_point_one(tree_file: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    code, out, _ = _run(capsys, str(tree_file))
    times = [json.loads(line)["time"] for line in out.splitlines()]
    assert code == 0
    assert times == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    assert '"time": 0.30000000000000004' not in out


def test_dt_scales_time(tree_file: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    _, out, _ = _run(capsys, str(tree_file), "--ticks", "3", "--dt", "0.7")
    assert [json.loads(line)["time"] for line in out.splitlines()] == [0.7, 1.4, 2.1]


def test_seed_drives_random_selectors_and_world_leaves_fail(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "r.yaml"
    path.write_text(
        "btstudio: tree/1\nname: r\nroot:\n  id: r\n  type: RandomSelector\n  children:\n"
        + "".join(
            f"    - {{id: c{i}, type: Mock, params: {{statuses: [SUCCESS]}}}}\n" for i in range(4)
        ),
        encoding="utf-8",
    )
    picks = {}
    for seed in ("0", "1", "0"):
        _, out, _ = _run(capsys, str(path), "--ticks", "8", "--seed", seed)
        chosen = [json.loads(x)["visited"][1][0] for x in out.splitlines()]
        picks.setdefault(seed, []).append(chosen)
    assert picks["0"][0] == picks["0"][1]
    assert picks["0"][0] != picks["1"][0]
    from btstudio.engine.node_types import make_registry

    needs_world = next(  # any shipped leaf that needs a world (a fish condition)
        s.type_name
        for s in make_registry()
        if s.kind.is_leaf and not s.extra.get("world_free") and not s.params
    )
    world = tmp_path / "w.yaml"
    world.write_text(
        f"btstudio: tree/1\nname: w\nroot:\n  id: h\n  type: {needs_world}\n", encoding="utf-8"
    )
    code, out, _ = _run(capsys, str(world), "--ticks", "1")
    assert code == 0
    assert json.loads(out)["visited"] == [["h", "FAILED"]]


def test_invalid_file_prints_located_lines_and_exits_1(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    bad = tmp_path / "bad.yaml"
    bad.write_text("btstudio: tree/1\nname: x\nroot:\n  id: r\n  type: Sequenz\n", encoding="utf-8")
    code, out, err = _run(capsys, str(bad))
    assert (code, out) == (1, "")
    assert err == f"{bad}:5:9: [node 'r'] unknown node type 'Sequenz'; did you mean 'Sequence'?\n"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--ticks", "-1"],
            "argument --ticks: must be a whole number in [0, 10000000] ticks, got -1",
        ),
        (["--ticks", "x"], "argument --ticks: expected a whole number, got 'x'"),
        (["--dt", "0"], "argument --dt: must be a number in [1e-06, 3600] s, got 0"),
        (["--dt", "nan"], "argument --dt: must be a number in [1e-06, 3600] s, got nan"),
        (["--seed", "1.5"], "argument --seed: expected a whole number, got '1.5'"),
        (
            ["--seed", "-3"],
            "argument --seed: must be a whole number in [0, 9223372036854775807], got -3",
        ),
        (["--dt", "1e308"], "argument --dt: must be a number in [1e-06, 3600] s, got 1e+308"),
        (["--dt", "inf"], "argument --dt: must be a number in [1e-06, 3600] s, got inf"),
        (["--dt", "-0.1"], "argument --dt: must be a number in [1e-06, 3600] s, got -0.1"),
        (
            ["--ticks", "10000001"],
            "argument --ticks: must be a whole number in [0, 10000000] ticks, got 10000001",
        ),
        (
            ["--ticks", "9" * 400],
            "argument --ticks: must be a whole number in [0, 10000000] ticks, got a 400-digit"
            " number",
        ),
    ],
)
def test_usage_errors_exit_2(tree_file: Path, capsys, argv, message) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(SystemExit) as exc:
        main(["trace", str(tree_file), *argv])
    assert exc.value.code == 2
    assert capsys.readouterr().err == f"btstudio: usage error: {message}\n"


def test_real_process_bytes_and_no_traceback(tree_file: Path, tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "btstudio", "trace", str(tree_file), "--ticks", "3"],
        capture_output=True,
        check=False,
    )
    assert done.returncode == 0 and done.stderr == b""
    assert _sorted_aborts(done.stdout.decode()).encode() == EXPECTED.encode()
    missing = subprocess.run(
        [sys.executable, "-m", "btstudio", "trace", str(tmp_path / "none.yaml")],
        capture_output=True,
        check=False,
    )
    assert missing.returncode == 1
    assert b"Traceback" not in missing.stderr and missing.stderr.count(b"\n") == 1


def test_help_imports_only_the_chosen_command() -> None:
    import subprocess
    import sys

    code = (
        "import sys; from btstudio.cli.main import build_parser, _chosen_command;"
        "build_parser(only=_chosen_command(['trace', 'x.yaml']));"
        "print(sorted(m for m in sys.modules if m.startswith('btstudio.cli.cmd_')))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == "['btstudio.cli.cmd_trace']"


def test_a_long_trace_streams_its_lines_while_it_runs(tree_file: Path) -> None:
    """10 million ticks take minutes: the first lines must arrive long before the end."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "btstudio", "trace", str(tree_file), "--ticks", "10000000"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    try:
        assert proc.stdout is not None
        first = [json.loads(proc.stdout.readline()) for _ in range(200)]
        assert [r["tick"] for r in first] == list(range(1, 201))
        assert proc.poll() is None  # still running: the lines were not held until the end
    finally:
        proc.kill()
        proc.wait(timeout=30)


def test_a_reader_that_leaves_early_is_no_error(tree_file: Path) -> None:
    """``btstudio trace T --ticks 100000 | head -n 3``: exit 0, nothing on stderr."""
    done = subprocess.run(
        f"{sys.executable} -m btstudio trace {tree_file} --ticks 100000 | head -n 3",
        shell=True,
        capture_output=True,
        check=False,
    )
    assert done.stdout.count(b"\n") == 3 and done.stderr == b""
