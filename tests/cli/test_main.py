"""The ``btstudio`` dispatcher: ``--debug`` works before or after the command name."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.cli.main import main


@pytest.mark.parametrize("where", ["before", "after", "absent"])
def test_debug_option_shows_the_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], where: str
) -> None:
    missing = str(tmp_path / "none.yaml")
    argv = {
        "before": ["--debug", "trace", missing],
        "after": ["trace", missing, "--debug"],
        "absent": ["trace", missing],
    }[where]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.endswith(f"{missing}:0:0: cannot read file: No such file or directory\n")
    assert ("Traceback" in err) == (where != "absent")
