"""Autosave recovery files: unsaved work written aside, offered back after a crash.

Each open document with unsaved changes is written (atomically) to
``<folder>/<key>.yaml`` with a ``<key>.json`` note naming the original file. A clean
save or close removes both; whatever is left at start-up is what a crash lost. Files
are keyed by their path; an untitled tree by its document (not its name), so renaming
it, or Save As, never leaves an entry behind to be offered at the next start. The
writes are atomic (:mod:`btstudio.yamlio.atomic`): temporary files a killed autosave
left here are swept by the studio at start.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

from btstudio.yamlio import atomic_write_text


@dataclass(frozen=True)
class RecoveryEntry:
    """One recoverable document: its key, the file it belongs to and when it was written."""

    key: str
    original: Path | None
    title: str
    saved_at: float
    text_path: Path

    def text(self) -> str:
        return self.text_path.read_text(encoding="utf-8")


class RecoveryStore:
    """The recovery folder of a studio (one per user; tests use a temporary one)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)

    @staticmethod
    def key_for(original: Path | None, fallback: str) -> str:
        """Stable key: a hash of the file path, or of ``fallback`` for unsaved documents."""
        source = str(original.resolve()) if original is not None else f"untitled:{fallback}"
        return hashlib.sha1(source.encode("utf-8")).hexdigest()[:16]

    def write(self, key: str, original: Path | None, title: str, text: str) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self.folder / f"{key}.yaml", text)
        note = {
            "original": str(original) if original else None,
            "title": title,
            "saved_at": time.time(),
        }
        atomic_write_text(self.folder / f"{key}.json", json.dumps(note))

    def discard(self, key: str) -> None:
        for suffix in (".yaml", ".json"):
            (self.folder / f"{key}{suffix}").unlink(missing_ok=True)

    def entries(self) -> list[RecoveryEntry]:
        """Every complete recovery file, oldest first (broken notes are skipped)."""
        out: list[RecoveryEntry] = []
        if not self.folder.is_dir():
            return out
        for note_path in sorted(self.folder.glob("*.json")):
            text_path = note_path.with_suffix(".yaml")
            try:
                note = json.loads(note_path.read_text(encoding="utf-8"))
                original = Path(note["original"]) if note.get("original") else None
                entry = RecoveryEntry(
                    note_path.stem,
                    original,
                    str(note.get("title", "")),
                    float(note.get("saved_at", 0.0)),
                    text_path,
                )
            except (OSError, ValueError, KeyError, TypeError):
                continue
            if text_path.is_file():
                out.append(entry)
        return sorted(out, key=lambda e: e.saved_at)
