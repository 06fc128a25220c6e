"""A real install: the wheel built from the repository works in a fresh environment.

The wheel is built from a copy of the sources (so the checkout gets no ``build/``),
installed without its dependencies into a new virtual environment whose dependencies come
from the test's own environment through a ``.pth`` line (keeps the test fast; the
editable install of the checkout is not visible there), and the ``btstudio`` command of
that environment runs from a folder that has no ``trees/`` of its own.
"""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
import venv
from pathlib import Path

import pytest

from btstudio.render.png import decode_png

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ("btstudio", "trees", "species", "resources", "pyproject.toml", "README.md")


def _run(cmd: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    result = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, f"{cmd}\n{result.stdout}\n{result.stderr}"
    return result.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The ``bin`` folder of a fresh virtual environment with the wheel installed."""
    base = tmp_path_factory.mktemp("install")
    src = base / "src"
    src.mkdir()
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(
                ROOT / name, src / name, symlinks=True, ignore=shutil.ignore_patterns("__pycache__")
            )
        else:
            shutil.copy2(ROOT / name, src / name)
    wheels = base / "wheels"
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), "."], src)
    (wheel,) = wheels.glob("btstudio-*.whl")
    env_dir = base / "venv"
    venv.create(env_dir, with_pip=False)
    python = env_dir / "bin" / "python"
    target = _run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"], base
    )
    (Path(target.strip()) / "zz_btstudio_deps.pth").write_text(
        "\n".join(site.getsitepackages()) + "\n", encoding="utf-8"
    )
    _run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps",
          str(wheel)], base)  # fmt: skip
    return env_dir / "bin"


def _env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "PYOPENGL_PLATFORM")}


def test_the_installed_package_and_its_data_come_from_the_wheel(
    installed: Path, tmp_path: Path
) -> None:
    code = "import btstudio.project_files as p; print(p.__file__); print(p.DEFAULT_AQUARIUM)"
    module, aquarium = _run([str(installed / "python"), "-c", code], tmp_path).split()
    venv_dir = str(installed.parent)
    assert module.startswith(venv_dir) and aquarium.startswith(venv_dir)
    assert Path(aquarium).read_bytes() == (ROOT / "resources/aquariums/community.yaml").read_bytes()


def test_validate_sim_and_shot_run_from_the_installed_command(
    installed: Path, tmp_path: Path
) -> None:
    btstudio = str(installed / "btstudio")
    code = "import btstudio.project_files as p; print(p.TREES_DIR, p.SPECIES_DIR, p.AQUARIUMS_DIR)"
    folders = _run([str(installed / "python"), "-c", code], tmp_path).split()
    assert _run([btstudio, "validate", *folders], tmp_path, _env()) == ""
    report = _run([btstudio, "sim", "--seconds", "1"], tmp_path, _env())
    assert '"aquarium": "community"' in report and '"nan_count": 0' in report
    out = tmp_path / "tank.png"
    _run([btstudio, "shot", str(out), "--seconds", "0.5", "--size", "320x180"], tmp_path, _env())
    assert decode_png(out.read_bytes()).shape == (180, 320, 3)
