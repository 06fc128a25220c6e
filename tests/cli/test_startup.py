"""Commands import only what they use: ``validate`` loads neither numba nor scipy (nor
Qt), ``--help`` not even numpy.

What is imported is checked (not how long it takes; the times are ``cli.*`` figures of
``btstudio bench``).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from btstudio.bench import bench_cli
from btstudio.bench.harness import BenchContext, discover
from btstudio.project_files import DEFAULT_AQUARIUM, SPECIES_DIR, TREES_DIR

PROBE = """
import json, sys
from btstudio.cli.main import main
try:
    code = main({argv!r})
except SystemExit as exc:
    code = exc.code
print(json.dumps([code, sorted(sys.modules)]))
"""


def _modules_after(argv: list[str]) -> tuple[int, list[str]]:
    result = subprocess.run(
        [sys.executable, "-c", PROBE.format(argv=argv)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    code, modules = json.loads(result.stdout.splitlines()[-1])
    return code, modules


def _roots(modules: list[str]) -> set[str]:
    return {name.split(".")[0] for name in modules}


def test_validate_imports_neither_numba_nor_scipy_nor_qt() -> None:
    files = [TREES_DIR / "community_fish.yaml", SPECIES_DIR, DEFAULT_AQUARIUM]
    code, modules = _modules_after(["validate", *map(str, files)])
    assert code == 0
    assert _roots(modules).isdisjoint({"numba", "scipy", "PySide6", "OpenGL", "pyqtgraph"})
    assert "btstudio.engine.node_types" in modules  # it did check the tree


def test_help_imports_no_numpy_and_no_command_but_its_own() -> None:
    code, modules = _modules_after(["--help"])
    assert code == 0
    assert "numpy" not in _roots(modules)
    commands = [m for m in modules if m.startswith("btstudio.cli.cmd_")]
    assert commands == ["btstudio.cli.cmd_studio"]


def test_startup_figures_are_whole_process_medians_with_a_baseline() -> None:
    assert "cli.startup" in discover()
    bare = ("bare python", [sys.executable, "-c", "pass"])
    record = bench_cli._figure(BenchContext(quick=True), "cli.help", ["--help"], bare, "goal")
    assert record.name == "cli.help" and record.unit == "ms" and record.baseline == "bare python"
    assert record.value > 0 and record.baseline_value is not None and record.baseline_value > 0
    assert record.ratio == pytest.approx(record.baseline_value / record.value)


def test_cold_start_figure_times_the_child_process_cpu() -> None:
    assert "cli.sim_cold" in discover()
    wall, cpu = bench_cli._timed([sys.executable, "-c", "sum(range(10_000_000))"])
    assert cpu > 0.05  # the child's own CPU time (RUSAGE_CHILDREN), not this process's
    assert wall > 0
