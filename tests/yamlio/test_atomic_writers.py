"""Every writer saves through the one atomic helper: links kept, and as a normal user
the group is kept where the user may keep it."""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from btstudio.doc.recovery import RecoveryStore
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import save_tree
from btstudio.render.png import decode_png, write_png

ROOT = Path(__file__).resolve().parents[2]
TREE = TreeData("t", NodeData("a", "Mock", params={"statuses": ["SUCCESS"]}))


def _sidecar(path: Path) -> None:
    from btstudio.engine.stop_conditions import StudioBreakpoint
    from btstudio.ui.breakpoints import save_sidecar, sidecar_path

    real = sidecar_path(path)
    save_sidecar(path, {"a": StudioBreakpoint("a", None, "tick > 3")})
    assert "tick > 3" in real.read_text()


WRITERS: dict[str, tuple[str, Callable[[Path], None]]] = {
    "tree": ("t.yaml", lambda p: save_tree(p, TREE)),
    "png": ("s.png", lambda p: write_png(p, np.zeros((2, 3, 3), dtype=np.uint8))),
    "recovery": (
        "0123456789abcdef.yaml",
        lambda p: RecoveryStore(p.parent).write(p.stem, None, "t", "btstudio: tree/1\n"),
    ),
}


@pytest.mark.parametrize("kind", sorted(WRITERS))
def test_writer_saves_through_a_symlink(kind: str, tmp_path: Path) -> None:
    name, write = WRITERS[kind]
    real = tmp_path / "real" / name
    real.parent.mkdir()
    real.write_bytes(b"old")
    (tmp_path / "link").mkdir()
    link = tmp_path / "link" / name
    link.symlink_to(real)
    write(link)
    assert link.is_symlink() and real.read_bytes() != b"old"
    if kind == "png":
        assert decode_png(real.read_bytes()).shape == (2, 3, 3)


def test_breakpoint_sidecar_saves_through_a_symlink(tmp_path: Path) -> None:
    tree = tmp_path / "t.yaml"
    save_tree(tree, TREE)
    real = tmp_path / "elsewhere.btsession"
    real.write_text("old")
    (tmp_path / "t.yaml.btsession").symlink_to(real.name)
    _sidecar(tree)
    assert (tmp_path / "t.yaml.btsession").is_symlink()


@pytest.fixture
def shared_dir() -> Iterator[Path]:
    """A folder under /tmp a dropped-privilege process can write to."""
    folder = Path(tempfile.mkdtemp(prefix="btsave-user-"))
    folder.chmod(0o777)
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


@pytest.mark.skipif(
    os.geteuid() != 0 or shutil.which("setpriv") is None,
    reason="running a save as another user needs root and setpriv",
)
def test_normal_user_keeps_the_group_it_belongs_to_not_the_owner(shared_dir: Path) -> None:
    target = shared_dir / "team.yaml"
    target.write_text("old\n")
    os.chown(target, 4321, 5555)  # someone else's file, of a group the saver is in
    target.chmod(0o664 | stat.S_IWOTH)
    script = (
        "import sys; sys.path.insert(0, sys.argv[1]);"
        "from btstudio.yamlio.atomic import atomic_write_text;"
        "atomic_write_text(sys.argv[2], 'new\\n')"
    )
    done = subprocess.run(
        ["setpriv", "--reuid=65534", "--regid=65534", "--groups=5555", "--"]
        + [sys.executable, "-c", script, str(ROOT), str(target)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    info = target.stat()
    assert target.read_text() == "new\n"
    assert (info.st_uid, info.st_gid) == (65534, 5555)  # the owner could not be kept
    assert stat.S_IMODE(info.st_mode) == 0o666
