"""The layering of ARCHITECTURE.md, enforced: import-linter contracts must hold."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_import_contracts_are_kept() -> None:
    lint = Path(sys.executable).with_name("lint-imports")
    result = subprocess.run(
        [str(lint), "--no-cache"], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert "2 kept, 0 broken" in result.stdout


def test_no_core_module_imports_qt_or_gl_even_lazily() -> None:
    offenders = []
    for path in (ROOT / "btstudio").rglob("*.py"):
        rel = path.relative_to(ROOT / "btstudio")
        if rel.parts[0] in ("ui", "cli", "bench"):
            continue
        for line in path.read_text(encoding="utf-8").splitlines():
            stripped = line.strip()
            if stripped.startswith(("import ", "from ")) and any(
                stripped.split()[1].startswith(m) for m in ("PySide6", "pyqtgraph", "OpenGL")
            ):
                offenders.append(f"{rel}: {stripped}")
    assert offenders == []


# Building a world or stepping one: only the engine does (ARCHITECTURE.md "One engine").
_BUILDERS = {"World", "FishWorld", "SteeringSystem", "Locomotion"}
_WORLD_CONSTRUCTORS = {"from_aquarium", "from_arrays"}
_STEPPERS = {"integrate", "advance", "forces"}
# layer benchmarks time a layer on its own, beside the session they are compared with
_LAYER_BENCHMARKS = {"bench/bench_sim.py", "bench/bench_fish.py", "bench/bench_anim.py"}


def _world_calls(tree: ast.AST) -> list[tuple[int, str]]:
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        if isinstance(func, ast.Name) and func.id in _BUILDERS:
            found.append((node.lineno, f"{func.id}(...)"))
        elif isinstance(func, ast.Attribute):
            owner = func.value.id if isinstance(func.value, ast.Name) else None
            if func.attr in _STEPPERS or (owner == "World" and func.attr in _WORLD_CONSTRUCTORS):
                found.append((node.lineno, f".{func.attr}(...)"))
    return found


def test_no_module_outside_the_engine_builds_or_steps_a_world() -> None:
    """The studio, ``btstudio sim`` and ``shot`` drive ``engine.Session`` only: above the
    fish layer nothing but the engine constructs a World (or the systems that step it) or
    calls the calls that advance it."""
    offenders = []
    for path in sorted((ROOT / "btstudio").rglob("*.py")):
        rel = path.relative_to(ROOT / "btstudio").as_posix()
        if rel.split("/")[0] not in ("ui", "cli", "bench", "scenario", "doc", "render"):
            continue  # the engine itself, and the layers it is made of
        if rel in _LAYER_BENCHMARKS:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        offenders += [f"{rel}:{line}: {what}" for line, what in _world_calls(tree)]
    assert offenders == []


def test_the_world_check_sees_a_second_engine() -> None:
    code = "w = World.from_aquarium(a)\nsystem = SteeringSystem(p)\nf, _ = system.forces(w)\n"
    assert [what for _, what in _world_calls(ast.parse(code))] == [
        ".from_aquarium(...)",
        "SteeringSystem(...)",
        ".forces(...)",
    ]
