"""The layering of ARCHITECTURE.md, enforced: import-linter contracts must hold."""

from __future__ import annotations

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
