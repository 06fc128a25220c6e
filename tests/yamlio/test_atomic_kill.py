"""kill -9 during saves: the file is always whole, and the next process's first save
into the folder removes the temporary files the killed saves left."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from btstudio.yamlio.atomic import TEMP_PATTERN

ROOT = Path(__file__).resolve().parents[2]
SIZE = 4 * 1024 * 1024
SAVER = f"""
import sys
sys.path.insert(0, {str(ROOT)!r})
from btstudio.yamlio.atomic import atomic_write_bytes
target, n = sys.argv[1], 0
while True:
    n += 1
    atomic_write_bytes(target, bytes([n % 250 + 1]) * {SIZE})
    print(n, flush=True)
"""


def _orphans(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if TEMP_PATTERN.fullmatch(p.name))


def _whole(target: Path) -> bool:
    data = target.read_bytes()
    return len(data) == SIZE and data == data[:1] * SIZE


def test_killed_saves_leave_whole_files_and_the_next_process_sweeps(tmp_path: Path) -> None:
    target = tmp_path / "tree.yaml"
    for _attempt in range(30):
        saver = subprocess.Popen(
            [sys.executable, "-c", SAVER, str(target)], stdout=subprocess.PIPE, text=True
        )
        assert saver.stdout is not None
        saver.stdout.readline()  # one whole save done
        time.sleep(0.01 * (_attempt % 7))
        os.kill(saver.pid, signal.SIGKILL)
        saver.wait(30)
        saver.stdout.close()
        assert _whole(target)
        if len(_orphans(tmp_path)) >= 2:
            break
    left = _orphans(tmp_path)
    assert left, "no save was ever killed mid-write"
    # the next process starts later than the last orphan was written (its start time is
    # known to the second: the boot time in /proc/stat is whole seconds, rounded down)
    time.sleep(1.2)
    fresh = subprocess.run(
        [sys.executable, "-c", SAVER.replace("while True:", "for _ in range(1):"), str(target)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert fresh.returncode == 0, fresh.stderr
    assert _orphans(tmp_path) == [] and _whole(target)
