"""``btstudio validate``: one located line per problem on stdout, summary on stderr,
exit 0 / 1 / 2, dispatch on the format tag, hostile files refused without running."""

from __future__ import annotations

import shutil
import subprocess
import sys
import types
from pathlib import Path

import pytest
import yaml

from btstudio.cli import cmd_validate
from btstudio.cli.main import main
from btstudio.yamlio import Problem

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "trees"
GOOD = "btstudio: tree/1\nname: t\nroot: {id: a, type: Mock, params: {statuses: [SUCCESS]}}\n"


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["validate", *args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def work(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_valid_files_exit_0_silently(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(
        capsys, str(ROOT / "trees" / "example_patrol.yaml"), str(DATA / "valid_all_builtins.yaml")
    )
    assert (code, out, err) == (0, "", "")


def test_problems_on_stdout_summary_on_stderr(
    capsys: pytest.CaptureFixture[str], work: Path
) -> None:
    (work / "good.yaml").write_text(GOOD)
    (work / "bad.yaml").write_text(
        "btstudio: tree/1\nname: t\nroot:\n  id: r\n  type: Retry\n  children: []\n"
    )
    code, out, err = _run(capsys, "good.yaml", "bad.yaml")
    assert code == 1
    assert out == (
        "bad.yaml:4:3: [node 'r'] missing required parameter 'attempts' (int)\n"
        "bad.yaml:6:3: [node 'r'] Retry takes exactly 1 child, has none\n"
    )
    assert err == "btstudio validate: 2 problems in 1 of 2 files\n"


def test_directory_stands_for_its_yaml_files(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, str(DATA))
    assert code == 1
    files = {line.split(":")[0] for line in out.splitlines()}
    assert files == {
        str(DATA / f"{name}.yaml")
        for name in (
            "bad_arity",
            "bad_duplicate_id",
            "bad_id",
            "bad_missing_root",
            "bad_params",
            "bad_unknown_key",
            "bad_unknown_type",
            "bad_version",
        )
    }
    count = len(list(DATA.glob("*.yaml")))
    assert err == f"btstudio validate: {len(out.splitlines())} problems in 8 of {count} files\n"


def test_unknown_missing_and_bad_format_tags(
    capsys: pytest.CaptureFixture[str], work: Path
) -> None:
    (work / "a.yaml").write_text("# aquarium?\nbtstudio: pond/1\n")
    (work / "b.yaml").write_text("name: t\n")
    (work / "c.yaml").write_text("- 1\n")
    (work / "d.yaml").write_text("btstudio: true\n")
    code, out, _ = _run(capsys, "a.yaml", "b.yaml", "c.yaml", "d.yaml")
    known = ", ".join(sorted(cmd_validate.FORMATS))
    assert code == 1
    assert out.splitlines() == [
        f"a.yaml:2:11: unknown format tag 'pond/1' (known formats: {known})",
        f"b.yaml:1:1: file has no 'btstudio:' format tag (known formats: {known})",
        f"c.yaml:1:1: file is not a mapping; it has no 'btstudio:' format tag "
        f"(known formats: {known})",
        f"d.yaml:1:11: unknown format tag true (known formats: {known})",
    ]


@pytest.mark.skipif(not yaml.__with_libyaml__, reason="the message text is libyaml's")
def test_unreadable_and_broken_yaml(capsys: pytest.CaptureFixture[str], work: Path) -> None:
    (work / "enc.yaml").write_bytes(b"btstudio: tree/1\nname: caf\xe9\n")
    (work / "syn.yaml").write_text("btstudio: tree/1\nname: [t\n")
    code, out, err = _run(capsys, "missing.yaml", "enc.yaml", "syn.yaml")
    assert code == 1
    assert out.splitlines() == [
        "missing.yaml:0:0: cannot read file: No such file or directory",
        "enc.yaml:2:10: invalid UTF-8 byte 0xe9; files must be UTF-8",
        "syn.yaml:3:1: invalid YAML: did not find expected ',' or ']' "
        "(while parsing a flow sequence)",
    ]
    assert err == "btstudio validate: 3 problems in 3 of 3 files\n"


def test_no_files_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["validate"])
    assert info.value.code == 2
    _, err = capsys.readouterr()
    assert err == "btstudio: usage error: the following arguments are required: FILE\n"


def test_a_folder_without_yaml_files_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    (tmp_path / "notes.txt").write_text("not a tree\n", encoding="utf-8")
    assert _run(capsys, str(tmp_path)) == (
        1,
        "",
        f"{tmp_path}: the folder has no .yaml files to check\n",
    )


def test_a_new_format_is_one_table_line(
    capsys: pytest.CaptureFixture[str], work: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    fake = types.ModuleType("fake_species_format")

    def check(path: str, registry: object) -> list[Problem]:
        return [Problem(path, 1, 1, "fins missing")]

    fake.check = check  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "fake_species_format", fake)
    monkeypatch.setitem(cmd_validate.FORMATS, "species/1", "fake_species_format:check")
    (work / "s.yaml").write_text("btstudio: species/1\n")
    (work / "t.yaml").write_text(GOOD)
    code, out, _ = _run(capsys, "s.yaml", "t.yaml")
    assert (code, out) == (1, "s.yaml:1:1: fins missing\n")


def test_hostile_file_is_refused_and_nothing_runs(
    capsys: pytest.CaptureFixture[str], work: Path
) -> None:
    marker = work / "executed"
    (work / "evil.yaml").write_text(
        "btstudio: tree/1\nname: t\nroot:\n  id: r\n  type: Mock\n"
        f"  x-boom: !!python/object/apply:os.system ['touch {marker}']\n"
    )
    code, out, _ = _run(capsys, "evil.yaml")
    assert code == 1
    assert out == (
        "evil.yaml:6:11: tag '!!python/object/apply:os.system' is not allowed "
        "(plain YAML data only)\n"
    )
    assert not marker.exists()


def test_real_process_exit_codes_and_no_traceback(tmp_path: Path) -> None:
    exe = shutil.which("btstudio", path=str(Path(sys.executable).parent))
    command = [exe] if exe else [sys.executable, "-m", "btstudio"]
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text("btstudio: tree/1\nname: t\nroot: " + "[" * 3000 + "\n")
    result = subprocess.run(
        [*command, "validate", str(bomb)], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 1
    # libyaml's scanner stops at its own limit (1000 levels) before we see level 128.
    column = 1006 if yaml.__with_libyaml__ else 135
    assert result.stdout == f"{bomb}:3:{column}: nesting deeper than 128 levels\n"
    assert "Traceback" not in result.stderr
    result = subprocess.run([*command, "validate"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 2


def test_every_shipped_file_is_valid(capsys: pytest.CaptureFixture[str]) -> None:
    folders = [ROOT / "trees", ROOT / "species", ROOT / "resources" / "aquariums"]
    code, out, err = _run(capsys, *[str(f) for f in folders if f.is_dir()])
    assert (code, out, err) == (0, "", "")
