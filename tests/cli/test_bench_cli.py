"""``btstudio bench`` option errors: one line, before any benchmark runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.cli.main import main


def test_unwritable_json_target_is_refused_up_front(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["bench", "--only", "no.such.bench", "--json", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert err == f"btstudio bench: cannot write '{tmp_path}': is a folder\n"
    missing = tmp_path / "none" / "out.json"
    assert main(["bench", "--only", "no.such.bench", "--json", str(missing)]) == 1
    err = capsys.readouterr().err
    assert err == f"btstudio bench: cannot write '{missing}': its folder does not exist\n"
