"""Only regular files are read: a FIFO, device or folder is refused in one line, never hangs.

Every read runs under a timeout guard: should a loader block on a FIFO, the guard opens
the FIFO's write end to free it and the test fails instead of hanging the suite.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from btstudio.doc.tree_file import load_tree
from btstudio.engine.node_types import make_registry
from btstudio.engine.recording import load_recording
from btstudio.engine.user_events import load_events
from btstudio.fish.species import load_species_dir
from btstudio.scenario.scenario_file import load_scenario
from btstudio.sim.aquarium_file import load_aquarium
from btstudio.yamlio import LoadError, load_located
from btstudio.yamlio.regular import read_regular

ROOT = Path(__file__).resolve().parents[2]
GUARD_S = 20.0


def _release(fifo: Path) -> None:
    """Unblock a reader stuck on ``fifo`` by opening (and closing) its write end."""
    try:
        fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
    except OSError:
        return
    os.close(fd)


def guarded(fn: Callable[[], Any], fifo: Path | None = None) -> BaseException | None:
    """Run ``fn`` in a thread; the exception it raised, or fail when it blocks."""
    caught: list[BaseException | None] = [None]

    def body() -> None:
        try:
            fn()
        except BaseException as exc:  # noqa: BLE001 - handed back to the test
            caught[0] = exc

    thread = threading.Thread(target=body, daemon=True)
    thread.start()
    thread.join(GUARD_S)
    if thread.is_alive():
        if fifo is not None:
            _release(fifo)
        thread.join(5)
        pytest.fail(f"reading blocked for more than {GUARD_S} s")
    return caught[0]


@pytest.fixture
def fifo(tmp_path: Path) -> Path:
    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs on this system")
    path = tmp_path / "pipe.yaml"
    os.mkfifo(path)
    return path


def _one_line(exc: BaseException | None) -> str:
    assert isinstance(exc, LoadError), f"expected a LoadError, got {exc!r}"
    assert len(exc.lines()) == 1
    return exc.lines()[0]


LOADERS: dict[str, Callable[[Path], Any]] = {
    "yaml": load_located,
    "tree": lambda p: load_tree(p, make_registry()),
    "aquarium": load_aquarium,
    "events": lambda p: load_events(p, 1 / 60),
    "recording": load_recording,
    "scenario": load_scenario,
}


@pytest.mark.parametrize("kind", sorted(LOADERS))
def test_fifo_is_refused_by_every_loader(kind: str, fifo: Path) -> None:
    line = _one_line(guarded(lambda: LOADERS[kind](fifo), fifo))
    assert line == (
        f"{fifo}:0:0: cannot read file: it is a FIFO (named pipe); only regular files are read"
    )


@pytest.mark.parametrize("kind", sorted(LOADERS))
def test_device_is_refused_by_every_loader(kind: str) -> None:
    line = _one_line(guarded(lambda: LOADERS[kind](Path("/dev/zero"))))
    assert line == (
        "/dev/zero:0:0: cannot read file: it is a character device; only regular files are read"
    )


@pytest.mark.parametrize("kind", sorted(LOADERS))
def test_directory_is_refused_by_every_loader(kind: str, tmp_path: Path) -> None:
    line = _one_line(guarded(lambda: LOADERS[kind](tmp_path)))
    assert line == f"{tmp_path}:0:0: cannot read file: it is a directory"


def test_symlink_to_a_regular_file_is_read(tmp_path: Path) -> None:
    (tmp_path / "real.yaml").write_text("a: 1\n")
    (tmp_path / "link.yaml").symlink_to("real.yaml")
    assert read_regular(tmp_path / "link.yaml", 100) == b"a: 1\n"


def test_symlink_to_a_fifo_is_refused(tmp_path: Path, fifo: Path) -> None:
    link = tmp_path / "link.yaml"
    link.symlink_to(fifo)
    assert "it is a FIFO" in _one_line(guarded(lambda: load_located(link), fifo))


def test_fifo_in_the_species_folder_is_refused_not_waited_for(tmp_path: Path) -> None:
    species = tmp_path / "species"
    shutil.copytree(ROOT / "species", species)
    pipe = species / "zz_pipe.yaml"
    os.mkfifo(pipe)
    line = _one_line(guarded(lambda: load_species_dir(species), pipe))
    assert line.startswith(f"{pipe}:0:0: cannot read file: it is a FIFO")


def _cli(*args: str, timeout: float = 240) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "btstudio", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def test_validate_refuses_a_fifo_and_checks_the_other_files(fifo: Path) -> None:
    tree = ROOT / "trees" / "community_fish.yaml"
    done = _cli("validate", str(fifo), str(tree))
    assert done.returncode == 1
    assert done.stdout == (
        f"{fifo}:0:0: cannot read file: it is a FIFO (named pipe); only regular files are read\n"
    )


def test_sim_with_a_fifo_in_the_species_folder_refuses_it(tmp_path: Path) -> None:
    species = tmp_path / "species"
    shutil.copytree(ROOT / "species", species)
    os.mkfifo(species / "pipe.yaml")
    done = _cli("sim", "--seconds", "0.1", "--species", str(species))
    assert done.returncode == 1
    assert done.stderr.strip().splitlines() == [
        f"{species / 'pipe.yaml'}:0:0: cannot read file: it is a FIFO (named pipe); "
        "only regular files are read"
    ]


def test_validate_reads_each_file_once(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from btstudio.cli import cmd_validate
    from btstudio.yamlio import regular

    files = {
        "tree": ROOT / "trees" / "community_fish.yaml",
        "species": ROOT / "species" / "neon_tetra.yaml",
        "aquarium": ROOT / "resources" / "aquariums" / "community.yaml",
    }
    scenarios = sorted((ROOT / "resources" / "scenarios").glob("*.yaml"))
    if scenarios:
        files["scenario"] = scenarios[0]
    opened: list[str] = []
    real = regular.open_regular

    def counting(path: str | os.PathLike[str], name: str | None = None) -> Any:
        opened.append(os.path.realpath(path))
        return real(path, name)

    monkeypatch.setattr(regular, "open_regular", counting)
    registry = make_registry()
    for kind, path in files.items():
        opened.clear()
        assert cmd_validate.validate_file(str(path), registry) == [], kind
        assert opened.count(os.path.realpath(path)) == 1, (kind, opened)
