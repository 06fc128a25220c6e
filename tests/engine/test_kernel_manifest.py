"""The cold-start warm-up: its manifest parses, its units and claims, compiling into an
empty cache.

Whether the manifest is complete (every kernel a run compiles) is not a test: a kernel
missing from it only compiles in the run, as without the warm-up, and kernels are added
all the time. ``python -m btstudio.cli.kernel_manifest_writer --check`` lists what is
missing; ``btstudio bench --only cli.sim_cold`` shows what it costs.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from btstudio.engine import kernel_warmup as kw
from btstudio.engine.kernel_manifest import MANIFEST


def _run(code: str, **env: str) -> str:
    result = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        timeout=900,
        check=False,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def test_every_entry_names_a_kernel_and_parses() -> None:
    for module, name, text in kw.entries(MANIFEST):
        dispatcher = kw._dispatcher(module, name)
        assert hasattr(dispatcher, "compile"), (module, name)
        sig = kw._signature(text)
        assert sig is not None and len(sig) == dispatcher.py_func.__code__.co_argcount, text


def test_units_keep_packages_whose_kernels_call_each_other_together() -> None:
    named = kw.units(kw.entries(["sim", "anim"]))
    names = [name for name, _ in named]
    assert len(names) == len(set(names))
    assert names[:3] == ["btstudio.sim.radar_kernels", "btstudio.steering", "btstudio.anim"]
    by_name = dict(named)
    assert {n for _, n, _ in by_name["btstudio.steering"]} >= {"steer_all", "containment"}
    assert {n for _, n, _ in by_name["btstudio.anim"]} >= {"update_frame", "bend"}
    assert sum(len(group) for group in by_name.values()) == len(kw.entries(["sim", "anim"]))


def test_a_unit_claimed_by_the_other_process_is_skipped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    compiled: list[str] = []
    monkeypatch.setattr(kw, "compile_entries", lambda group: compiled.extend(e[0] for e in group))
    todo = kw.entries(["sim"])
    (tmp_path / "btstudio.steering").touch()  # the child took steering
    taken = kw.compile_claimed(todo, tmp_path)
    assert "btstudio.steering" not in taken
    assert taken[0] == "btstudio.sim.radar_kernels"
    assert not any(m.startswith("btstudio.steering.") for m in compiled)
    assert set(compiled) == {m for m, _, _ in todo} - {
        m for m, _, _ in todo if m.startswith("btstudio.steering.")
    }
    assert kw.compile_claimed(todo, tmp_path) == []  # all claimed now: nothing twice
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(n for n, _ in kw.units(todo))


def test_compiling_an_entry_fills_an_empty_cache(tmp_path: Path) -> None:
    entry = ("btstudio.steering.behaviour_kernels", "norm3", "(float64, float64, float64)")
    code = textwrap.dedent(
        f"""
        from btstudio.engine import kernel_warmup as kw
        entry = {entry!r}
        print(kw.is_cold([entry]), kw.compile_entries([entry]), kw.is_cold([entry]))
        """
    )
    first = _run(code, NUMBA_CACHE_DIR=str(tmp_path)).split()
    assert first == ["True", "1", "False"]
    assert list(tmp_path.rglob("*norm3*.nbi")), "no cache index written"
    again = _run(code, NUMBA_CACHE_DIR=str(tmp_path)).split()
    assert again == ["False", "1", "False"]  # a warm cache: loaded, not cold


def test_switched_off_it_does_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(kw.SWITCH, "0")
    assert kw.warm_kernels(["sim"]) is False


def test_stale_entries_are_skipped() -> None:
    stale = [
        ("btstudio.no_such_module", "kernel", "(float64,)"),
        ("btstudio.steering.behaviour_kernels", "no_such_kernel", "(float64,)"),
        ("btstudio.steering.behaviour_kernels", "norm3", "(NoSuchType,)"),
    ]
    assert kw.is_cold(stale) is False
    assert kw.compile_entries(stale) == 0


def test_the_writer_answers_help_without_rewriting_the_manifest(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from btstudio.cli import kernel_manifest_writer as writer

    before = writer.MANIFEST_PATH.read_bytes(), writer.MANIFEST_PATH.stat().st_mtime_ns
    with pytest.raises(SystemExit) as done:
        writer.main(["--help"])
    assert done.value.code == 0
    assert "--check" in capsys.readouterr().out
    with pytest.raises(SystemExit) as done:
        writer.main(["--chek"])
    assert done.value.code == 2
    assert (writer.MANIFEST_PATH.read_bytes(), writer.MANIFEST_PATH.stat().st_mtime_ns) == before


def test_a_literal_argument_type_parses_as_numba_writes_it() -> None:
    from numba.core import types

    sig = kw._signature("(int64[::1], Literal[int](0), int64)")
    assert sig is not None
    assert sig[1] == types.literal(0) and sig[2] == types.int64
    assert kw.describe(sig) == "(int64[::1], Literal[int](0), int64)"
    assert kw._signature("(Literal[str]('x'),)") is None  # not a kind kernels get
