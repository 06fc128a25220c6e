"""Recording a running session and re-running a recording through the one engine.

:class:`Recorder` wraps a :class:`~btstudio.engine.session.Session`: call its
:meth:`~Recorder.step` instead of ``session.step`` (or :meth:`~Recorder.after_step`
after each step) and it captures a snapshot every ``every`` ticks; the session itself
already keeps what happened (``session.events``, ``session.reloads``).
:meth:`Recorder.recording` packs it all, with the texts of the input files, into a
:class:`~btstudio.engine.recording.Recording`.

:func:`session_from_recording` rebuilds the session from the recorded texts (so a
recording replays after the files on disk changed) and :class:`Replayer` steps it,
applying every recorded hot reload before its tick (user events are the session's own
pending events). Same inputs, same steps: the same run, bit for bit.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import weakref
from pathlib import Path

from btstudio.doc.subtree import resolve_file
from btstudio.doc.tree_data import TreeData
from btstudio.doc.tree_load import loads_tree
from btstudio.doc.tree_save import dump_tree
from btstudio.engine.loading import DEFAULT_AQUARIUM, SPECIES_DIR, TREES_DIR, load_session_inputs
from btstudio.engine.node_types import make_registry
from btstudio.engine.recording import Recording, Reload, SourceFile
from btstudio.engine.session import Session
from btstudio.engine.snapshot import Snapshot, capture
from btstudio.engine.snapshot_file import _FileRestore, read_payload, to_payload
from btstudio.engine.state_hash import state_hash
from btstudio.yamlio import LoadError, Problem
from btstudio.yamlio.located import MAX_BYTES
from btstudio.yamlio.regular import read_regular

FILE_SNAPSHOT_EVERY = 60  # ticks between snapshots in a file: <= 59 steps to any tick


def _read(path: Path) -> str:
    raw = read_regular(path, MAX_BYTES)  # a FIFO or device: refused, never a hang
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise LoadError([Problem(str(path), 0, 0, f"cannot read file: {exc}")]) from None


def read_sources(
    aquarium_path: str | os.PathLike[str] | None = None,
    species_dir: str | os.PathLike[str] | None = None,
    trees_dir: str | os.PathLike[str] | None = None,
    tree_path: str | os.PathLike[str] | None = None,
) -> tuple[SourceFile, list[SourceFile], list[SourceFile], str | None]:
    """The texts of the files :func:`load_session_inputs` reads for the same arguments:
    (aquarium, species files, tree files, the tree every species runs or ``None``)."""
    aquarium = Path(aquarium_path or DEFAULT_AQUARIUM)
    species = sorted(Path(species_dir or SPECIES_DIR).glob("*.yaml"))
    if tree_path is not None:  # with the files it includes (SubTree) from its folder down
        base = Path(tree_path).parent
        included = [Path(f) for f in resolve_file(tree_path, make_registry()).files]
        inside = [f for f in included if f.is_relative_to(base.resolve())]
        trees = [Path(tree_path), *(base / f.relative_to(base.resolve()) for f in inside)]
    else:  # sub folders too: the SubTree files the trees include
        base = Path(trees_dir or TREES_DIR)
        trees = sorted(base.rglob("*.yaml"))
    return (
        SourceFile(f"aquarium/{aquarium.name}", _read(aquarium)),
        [SourceFile(f"species/{p.name}", _read(p)) for p in species],
        [SourceFile(f"trees/{p.relative_to(base).as_posix()}", _read(p)) for p in trees],
        f"trees/{trees[0].name}" if tree_path is not None else None,
    )


class Recorder:
    """Keeps snapshots of a session every ``every`` ticks; packs a :class:`Recording`."""

    def __init__(
        self,
        session: Session,
        sources: tuple[SourceFile, list[SourceFile], list[SourceFile], str | None],
        every: int = FILE_SNAPSHOT_EVERY,
    ) -> None:
        if session.tick != 0:
            raise ValueError("a recording starts at tick 0")
        self.session = session
        self.sources = sources
        self.every = max(1, int(every))
        natural = sum(p.count for p in session.aquarium.population)
        n = session.world.fish.n
        self.fish = None if n == natural else n  # the population override (sim --fish)
        self.snapshots: dict[int, Snapshot] = {}
        self._last: Snapshot | None = None

    def step(self) -> None:
        """One session step, then :meth:`after_step`."""
        self.session.step()
        self.after_step()

    def after_step(self) -> None:
        tick = self.session.tick
        if tick % self.every == 0:
            self._last = capture(self.session, previous=self._last)
            self.snapshots[tick] = self._last

    def recording(self, seconds: float | None = None) -> Recording:
        """Everything recorded so far, ready to :meth:`~Recording.save`."""
        s = self.session
        aquarium, species, trees, tree = self.sources
        return Recording(
            seed=s.seed,
            dt=s.world.dt,
            aquarium=aquarium,
            species=list(species),
            trees=list(trees),
            fish=self.fish,
            radar=s.steering.radar.method,
            animate=s.animate,
            tree=tree,
            ticks=s.tick,
            seconds=seconds,
            state_hash=state_hash(s),
            events=sorted([*s.events, *s.pending], key=lambda e: e.tick),
            reloads=[Reload(t, d.name, dump_tree(d)) for t, d in s.reloads],
            snapshots={t: to_payload(snap) for t, snap in self.snapshots.items()},
        )


def _renamed(exc: LoadError, folder: str, archive: str) -> LoadError:
    prefix = folder.rstrip(os.sep) + os.sep
    return LoadError(
        [
            Problem(
                p.file.replace(prefix, f"{archive}!"),
                p.line,
                p.column,
                p.message,
                p.node_id,
                p.field,
            )
            for p in exc.problems
        ]
    )


def session_from_recording(rec: Recording, name: str = "<recording>") -> Session:
    """A fresh session at tick 0 built from the recorded texts (LoadError if bad).

    The texts are written to a private temporary folder that lives as long as the
    session (tree files that include others resolve them there on hot reload)."""
    folder = tempfile.mkdtemp(prefix="btrec-")
    root = Path(folder)
    try:
        for sub in ("aquarium", "species", "trees"):
            (root / sub).mkdir()
        for source in (rec.aquarium, *rec.species, *rec.trees):
            (root / source.member).parent.mkdir(parents=True, exist_ok=True)
            (root / source.member).write_text(source.text, encoding="utf-8")
        tree_path = root / rec.tree if rec.tree else None
        try:
            aquarium, species, trees, tree_for = load_session_inputs(
                root / rec.aquarium.member, root / "species", root / "trees", tree_path
            )
        except LoadError as exc:
            raise _renamed(exc, folder, name) from None
        manifest = f"{name}!recording.yaml"
        if abs(aquarium.dt - rec.dt) > 1e-12:
            message = f"dt {rec.dt} differs from its aquarium's {aquarium.dt}"
            raise LoadError([Problem(manifest, 0, 0, message)])
        try:
            session = Session(
                aquarium,
                species,
                trees,
                seed=rec.seed,
                fish_count=rec.fish,
                tree_for=tree_for or None,
                events=rec.events,
                animate=rec.animate,
                radar_method=rec.radar,
            )
        except KeyError as exc:
            raise LoadError([Problem(manifest, 0, 0, str(exc.args[0]))]) from None
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    weakref.finalize(session, shutil.rmtree, folder, True)
    return session


class Replayer:
    """Steps a session built by :func:`session_from_recording`, re-applying the
    recorded hot reloads before their ticks."""

    def __init__(self, session: Session, rec: Recording, name: str = "<recording>") -> None:
        self.session = session
        self.rec = rec
        self.reloads: list[tuple[int, TreeData]] = []
        self.originals = {name: slot.data.clone() for name, slot in session.trees.items()}
        for i, reload in enumerate(rec.reloads):
            member = f"{name}!reloads/{i:05d}.yaml"
            data = loads_tree(reload.text, session.registry, member)
            if data.name != reload.tree or data.name not in session.trees:
                raise LoadError(
                    [Problem(member, 1, 1, f"reloads tree '{data.name}', which this run lacks")]
                )
            self.reloads.append((reload.tick, data))

    def apply_due_reloads(self) -> None:
        """Hot-reload every recorded edit due before the next step."""
        done = len(self.session.reloads)
        while done < len(self.reloads) and self.reloads[done][0] <= self.session.tick:
            self.session.reload_tree(self.reloads[done][1])
            if len(self.session.reloads) == done:  # deferred (a paused debugger)
                break
            done = len(self.session.reloads)

    def step(self) -> None:
        self.apply_due_reloads()
        self.session.step()

    def restore_payload(self, payload: bytes) -> int:
        """Restore a file snapshot (``Recording.snapshots[tick]``) into the session: the
        trees first get the versions they had then, the recorded events after it become
        pending again. Returns the snapshot's tick (SnapshotError if the payload is bad)."""
        index, arrays = read_payload(payload)
        count = next(
            (len(e[3]) for e in index["entries"] if isinstance(e, list) and e[:1] == ["reloads"]),
            0,
        )
        count = min(count, len(self.reloads))
        versions = dict(self.originals)
        versions.update({data.name: data for _tick, data in self.reloads[:count]})
        for name, slot in self.session.trees.items():
            slot.reload(versions[name])
        tick = _FileRestore(self.session, index, arrays).run()
        self.session.reloads = list(self.reloads[:count])
        self.session.pending = [e for e in self.rec.events if e.tick >= self.session.tick]
        return tick
