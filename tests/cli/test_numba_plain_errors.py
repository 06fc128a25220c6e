"""The ``btstudio`` command leaves numba's typing errors uncoloured (a cold compile formats
thousands of them; colouring each re-wraps stdout and stderr), unless the user chose."""

from __future__ import annotations

import os

import pytest

from btstudio.cli import main as cli


def test_main_turns_numba_error_colours_off_before_a_command(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv(cli.NUMBA_PLAIN_ERRORS, raising=False)
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    capsys.readouterr()
    assert os.environ[cli.NUMBA_PLAIN_ERRORS] == "1"


def test_a_users_own_setting_is_kept(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv(cli.NUMBA_PLAIN_ERRORS, "")
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    capsys.readouterr()
    assert os.environ[cli.NUMBA_PLAIN_ERRORS] == ""
