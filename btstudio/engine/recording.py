"""Recordings: everything needed to re-run a session exactly, in one ``.btrec`` file.

A recording is a zip archive (see the README, "Recordings") holding

* ``recording.yaml`` - the manifest: ``format: btstudio-recording``, ``version: 1``,
  ``seed``, ``dt``, ``fish`` (population override or ``null``), ``radar``,
  ``animate``, ``ticks`` (steps recorded), ``state_hash`` (SHA-256 at the end),
  ``files`` (the members holding the aquarium, species and tree texts, and ``tree``
  when every species ran one tree), ``events`` (``{tick, type, point, strength}`` for
  a tap, ``{tick, type, point, count, kind}`` for a food drop),
  ``reloads`` (``{tick, tree, file}``: a hot reload before step ``tick``) and
  ``snapshots`` (``{tick, file}``);
* the text of every input file as it was run (``aquarium/``, ``species/``, ``trees/``,
  ``reloads/``), so a recording replays after the files on disk changed;
* ``snapshots/<tick>.npz`` - world snapshots (numpy arrays plus a JSON index, no
  pickles; :mod:`btstudio.engine.snapshot_file`).

A recording is a file from someone else: :func:`load_recording` reads only the members
the manifest names, bounds every size and count, parses the manifest with the project's
safe located YAML loader and refuses anything odd with ``file!member:line:col: message``.
"""

from __future__ import annotations

import io
import os
import re
import zipfile
from dataclasses import dataclass, field
from typing import Any

import yaml

from btstudio.engine.user_events import EVENT_TYPES, UserEvent
from btstudio.sim.food import FOOD_KINDS
from btstudio.yamlio import (
    LoadError,
    Located,
    Problem,
    atomic_write_bytes,
    limits,
    loads_located,
)
from btstudio.yamlio.located import MAX_BYTES
from btstudio.yamlio.regular import open_regular

FORMAT = "btstudio-recording"
VERSION = 1
MANIFEST = "recording.yaml"
MAX_LIST = 50_000  # events, reloads, snapshots, species files
MAX_MEMBERS = 200_000
MAX_SNAPSHOT_BYTES = 512 * 1024 * 1024
RADARS = ("kdtree", "grid")
_MEMBER = re.compile(  # trees may sit in sub folders (SubTree files: trees/common/flee.yaml)
    r"^(aquarium|species|trees|reloads|snapshots)/"
    r"(?:[A-Za-z0-9_-][A-Za-z0-9_.-]{0,119}/){0,8}[A-Za-z0-9_.-]{1,120}$"
)


@dataclass(frozen=True)
class SourceFile:
    """One input file as it was run: its member name in the archive and its text."""

    member: str
    text: str

    @property
    def name(self) -> str:
        return self.member.rsplit("/", 1)[-1]


@dataclass(frozen=True)
class Reload:
    """A hot reload of tree ``tree`` to ``text``, applied before step ``tick``."""

    tick: int
    tree: str
    text: str


@dataclass
class Recording:
    """A recorded run (see the module docstring)."""

    seed: int
    dt: float
    aquarium: SourceFile
    species: list[SourceFile]
    trees: list[SourceFile]
    fish: int | None = None
    radar: str = "kdtree"
    animate: bool = False
    tree: str | None = None  # member of ``trees`` every species ran (``sim --tree``)
    ticks: int = 0
    seconds: float | None = None  # the run length asked for (``sim --seconds``)
    state_hash: str | None = None
    events: list[UserEvent] = field(default_factory=list)
    reloads: list[Reload] = field(default_factory=list)
    snapshots: dict[int, bytes] = field(default_factory=dict)  # tick -> npz payload
    focus_tick: int | None = None  # where a viewer should open (e.g. a scenario failure)
    focus_note: str = ""  # why (e.g. the failed expectation)

    @property
    def duration(self) -> float:
        """Seconds of simulated time recorded: the asked length, else ``ticks * dt``."""
        return self.seconds if self.seconds is not None else round(self.ticks * self.dt, 9)

    # -- writing ----------------------------------------------------------------------

    def manifest(self) -> dict[str, Any]:
        """The ``recording.yaml`` data (member names included)."""
        events: list[dict[str, Any]] = []
        for e in self.events:
            item: dict[str, Any] = {"tick": e.tick, "type": e.type, "point": list(e.point)}
            if e.type == "tap":
                item["strength"] = e.strength
            else:
                item["count"] = e.count
                item["kind"] = e.kind
            events.append(item)
        return {
            "format": FORMAT,
            "version": VERSION,
            "seed": self.seed,
            "dt": self.dt,
            "fish": self.fish,
            "radar": self.radar,
            "animate": self.animate,
            "ticks": self.ticks,
            "seconds": self.seconds,
            "state_hash": self.state_hash,
            "files": {
                "aquarium": self.aquarium.member,
                "species": [s.member for s in self.species],
                "trees": [t.member for t in self.trees],
                "tree": self.tree,
            },
            "events": events,
            "reloads": [
                {"tick": r.tick, "tree": r.tree, "file": f"reloads/{i:05d}.yaml"}
                for i, r in enumerate(self.reloads)
            ],
            "snapshots": [
                {"tick": t, "file": f"snapshots/{t:09d}.npz"} for t in sorted(self.snapshots)
            ],
            **(
                {"focus": {"tick": self.focus_tick, "note": self.focus_note}}
                if self.focus_tick is not None
                else {}
            ),
        }

    def to_bytes(self) -> bytes:
        manifest = self.manifest()
        out = io.BytesIO()
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as archive:
            text = yaml.safe_dump(manifest, sort_keys=False, default_flow_style=None, width=100)
            archive.writestr(MANIFEST, text)
            for source in (self.aquarium, *self.species, *self.trees):
                archive.writestr(source.member, source.text)
            for item, reload in zip(manifest["reloads"], self.reloads, strict=True):
                archive.writestr(item["file"], reload.text)
            for item in manifest["snapshots"]:
                archive.writestr(
                    item["file"], self.snapshots[item["tick"]], compress_type=zipfile.ZIP_STORED
                )
        return out.getvalue()

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the recording atomically (a crash never leaves half a file)."""
        atomic_write_bytes(path, self.to_bytes())


# -- reading ------------------------------------------------------------------------------


class _Archive:
    """Bounded reads of the members of a recording archive."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.name = os.fspath(path)
        handle = open_regular(path, self.name)  # a FIFO or device: refused, never a hang
        try:
            self.zip = zipfile.ZipFile(handle)
        except OSError as exc:
            handle.close()
            raise self.error(f"cannot read file: {exc.strerror or exc}") from None
        except (zipfile.BadZipFile, ValueError, EOFError) as exc:
            handle.close()
            raise self.error(f"not a recording (a zip archive expected; {exc})") from None
        if len(self.zip.infolist()) > MAX_MEMBERS:
            raise self.error(f"archive has more than {MAX_MEMBERS} members")

    def error(self, message: str, member: str | None = None) -> LoadError:
        where = f"{self.name}!{member}" if member else self.name
        return LoadError([Problem(where, 0, 0, message)])

    def read(self, member: str, limit: int) -> bytes:
        try:
            info = self.zip.getinfo(member)
        except KeyError:
            raise self.error("member is missing from the archive", member) from None
        if info.file_size > limit:
            raise self.error(f"member is {info.file_size} bytes; at most {limit}", member)
        try:
            with self.zip.open(info) as handle:
                data = handle.read(limit + 1)
        except (zipfile.BadZipFile, OSError, EOFError, ValueError, NotImplementedError) as exc:
            raise self.error(f"cannot read member (truncated or corrupt: {exc})", member) from None
        if len(data) > limit:
            raise self.error(f"member is larger than {limit} bytes", member)
        return data

    def text(self, member: str) -> str:
        raw = self.read(member, MAX_BYTES)
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError:
            raise self.error("member is not UTF-8 text", member) from None


class _Manifest:
    """Located checks of ``recording.yaml``; collects problems, never raises."""

    def __init__(self, located: Located) -> None:
        self.loc = located
        self.problems: list[Problem] = []

    def fail(self, path: tuple[Any, ...], message: str, key: bool = False) -> None:
        self.problems.append(self.loc.problem(path, message, key=key))

    def get(self, data: dict[str, Any], path: tuple[Any, ...], key: str) -> Any:
        if key not in data:
            self.fail(path, f"missing required key '{key}'")
        return data.get(key)

    def tick(self, value: Any, path: tuple[Any, ...], ticks: int) -> int | None:
        """A step of the recorded run: a whole number in ``0 .. ticks``."""
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= ticks:
            self.fail(
                path,
                f"'tick' must be a step of the recording, a whole number in [0, {ticks}]"
                f" ('ticks'), got {limits.shown(value)}",
            )
            return None
        return value

    def limited(self, value: Any, path: tuple[Any, ...], item: limits.Limit) -> Any:
        """``value`` inside the documented limit ``item``, else a problem and ``None``."""
        message = item.problem(value, f"'{path[-1]}'")
        if message is not None:
            self.fail(path, message)
            return None
        return int(value) if item.whole else float(value)

    def member(self, value: Any, path: tuple[Any, ...], folder: str) -> str | None:
        if not isinstance(value, str) or not _MEMBER.match(value) or not value.startswith(folder):
            self.fail(
                path, f"must name a member '{folder}/<name>', got {self.loc.as_written(path)}"
            )
            return None
        return value

    def listing(self, value: Any, path: tuple[Any, ...]) -> list[Any]:
        if not isinstance(value, list):
            self.fail(path, "must be a list")
            return []
        if len(value) > MAX_LIST:
            self.fail(path, f"has {len(value)} items; at most {MAX_LIST}")
            return []
        return value

    def event(self, raw: Any, path: tuple[Any, ...], ticks: int) -> UserEvent | None:
        if not isinstance(raw, dict):
            self.fail(path, "an event must be a mapping")
            return None
        kind = self.get(raw, path, "type")
        if kind not in EVENT_TYPES:
            self.fail((*path, "type"), f"event type must be one of {', '.join(EVENT_TYPES)}")
            return None
        tick = self.tick(self.get(raw, path, "tick"), (*path, "tick"), ticks)
        point = raw.get("point")
        if not (isinstance(point, list) and len(point) == 3):
            self.fail((*path, "point"), "event 'point' must be [x, y, z] in metres")
            return None
        xyz = [self.limited(v, (*path, "point", i), limits.POSITION) for i, v in enumerate(point)]
        strength = self.limited(raw.get("strength", 1.0), (*path, "strength"), limits.TAP_STRENGTH)
        count = self.limited(raw.get("count", 5), (*path, "count"), limits.DROP)
        food = raw.get("kind", "pellets")  # recordings before food kinds dropped pellets
        if food not in FOOD_KINDS:
            self.fail((*path, "kind"), f"food 'kind' must be one of {', '.join(FOOD_KINDS)}")
            return None
        if tick is None or strength is None or count is None or None in xyz:
            return None
        p = (float(xyz[0] or 0.0), float(xyz[1] or 0.0), float(xyz[2] or 0.0))
        return UserEvent(tick, str(kind), p, strength, count, str(food))


def load_recording(path: str | os.PathLike[str], with_snapshots: bool = True) -> Recording:
    """Read a ``.btrec`` file; raise :class:`LoadError` with one located problem."""
    archive = _Archive(path)
    name = f"{archive.name}!{MANIFEST}"
    located = loads_located(archive.text(MANIFEST), name)
    m = _Manifest(located)
    data = located.data
    if not isinstance(data, dict):
        raise LoadError([located.problem((), "a recording manifest must be a mapping")])
    if data.get("format") != FORMAT:
        m.fail(("format",), f"not a recording: 'format' must be '{FORMAT}'")
        raise LoadError(m.problems)
    version = data.get("version")
    if version != VERSION:
        m.fail(
            ("version",),
            f"unsupported recording version {located.as_written(('version',))}"
            f" (this btstudio reads version {VERSION})",
        )
        raise LoadError(m.problems)
    known = {"format", "version", "seed", "dt", "fish", "radar", "animate", "ticks", "seconds",
             "state_hash", "files", "events", "reloads", "snapshots", "focus"}  # fmt: skip
    for key in data:
        if key not in known:
            m.fail((key,), f"unknown key '{key}' in a recording manifest", key=True)
    seed = m.limited(m.get(data, (), "seed"), ("seed",), limits.SEED)
    dt = m.limited(m.get(data, (), "dt"), ("dt",), limits.DT)
    ticks = m.limited(m.get(data, (), "ticks"), ("ticks",), limits.RUN_TICKS) or 0
    seconds = data.get("seconds")
    if seconds is not None:
        seconds = m.limited(seconds, ("seconds",), limits.RUN_SECONDS)
    fish = data.get("fish")
    if fish is not None:
        fish = m.limited(fish, ("fish",), limits.FISH)
    radar = data.get("radar", "kdtree")
    if radar not in RADARS:
        m.fail(("radar",), f"'radar' must be one of {', '.join(RADARS)}")
    animate = data.get("animate", False)
    if not isinstance(animate, bool):
        m.fail(("animate",), "'animate' must be true or false")
    digest = data.get("state_hash")
    if digest is not None and not (
        isinstance(digest, str) and re.fullmatch(r"[0-9a-f]{64}", digest)
    ):
        m.fail(("state_hash",), "'state_hash' must be 64 hex digits or null")
    files = data.get("files")
    if not isinstance(files, dict):
        m.fail(("files",), "'files' must be a mapping")
        raise LoadError(m.problems[:1])
    aq = m.member(m.get(files, ("files",), "aquarium"), ("files", "aquarium"), "aquarium")
    species_list = m.listing(files.get("species"), ("files", "species"))
    species = [m.member(v, ("files", "species", i), "species") for i, v in enumerate(species_list)]
    tree_list = m.listing(files.get("trees"), ("files", "trees"))
    trees = [m.member(v, ("files", "trees", i), "trees") for i, v in enumerate(tree_list)]
    tree = files.get("tree")
    if tree is not None and tree not in trees:
        m.fail(("files", "tree"), "'tree' must be one of the recorded tree files or null")
    event_list = m.listing(data.get("events", []), ("events",))
    if len(event_list) > limits.EVENTS_MAX:
        m.fail(("events",), f"has {len(event_list)} events; at most {limits.EVENTS_MAX}")
    events = [m.event(raw, ("events", i), ticks) for i, raw in enumerate(event_list)]
    reload_items = []
    for i, raw in enumerate(m.listing(data.get("reloads", []), ("reloads",))):
        here = ("reloads", i)
        if not isinstance(raw, dict):
            m.fail(here, "a reload must be a mapping {tick, tree, file}")
            continue
        tick = m.tick(m.get(raw, here, "tick"), (*here, "tick"), ticks)
        tree_name = m.get(raw, here, "tree")
        if not isinstance(tree_name, str):
            m.fail((*here, "tree"), "'tree' must be a tree name")
        member = m.member(m.get(raw, here, "file"), (*here, "file"), "reloads")
        reload_items.append((tick, tree_name, member))
    snapshot_items = []
    for i, raw in enumerate(m.listing(data.get("snapshots", []), ("snapshots",))):
        here = ("snapshots", i)
        if not isinstance(raw, dict):
            m.fail(here, "a snapshot must be a mapping {tick, file}")
            continue
        tick = m.tick(m.get(raw, here, "tick"), (*here, "tick"), ticks)
        member = m.member(m.get(raw, here, "file"), (*here, "file"), "snapshots")
        snapshot_items.append((tick, member))
    focus_tick, focus_note = _focus(m, data.get("focus"), ticks)
    if m.problems:
        raise LoadError(m.problems[:1])
    assert seed is not None and dt is not None and aq is not None
    reloads = [Reload(t or 0, str(tn), archive.text(str(mb))) for t, tn, mb in reload_items]
    snapshots: dict[int, bytes] = {}
    if with_snapshots:
        for tick, member in snapshot_items:
            snapshots[tick or 0] = archive.read(str(member), MAX_SNAPSHOT_BYTES)
    return Recording(
        seed=seed,
        dt=dt,
        aquarium=SourceFile(aq, archive.text(aq)),
        species=[SourceFile(str(s), archive.text(str(s))) for s in species],
        trees=[SourceFile(str(t), archive.text(str(t))) for t in trees],
        fish=fish,
        radar=str(radar),
        animate=bool(animate),
        tree=tree,
        ticks=ticks,
        seconds=seconds,
        state_hash=digest,
        events=sorted((e for e in events if e is not None), key=lambda e: e.tick),
        reloads=sorted(reloads, key=lambda r: r.tick),
        snapshots=snapshots,
        focus_tick=focus_tick,
        focus_note=focus_note,
    )


def _focus(m: _Manifest, raw: Any, ticks: int) -> tuple[int | None, str]:
    """The optional ``focus: {tick, note}``: where a viewer opens the recording."""
    if raw is None:
        return None, ""
    if not isinstance(raw, dict) or set(raw) - {"tick", "note"}:
        m.fail(("focus",), "'focus' must be a mapping {tick, note}")
        return None, ""
    tick = m.tick(m.get(raw, ("focus",), "tick"), ("focus", "tick"), ticks)
    note = raw.get("note", "")
    if not isinstance(note, str) or len(note) > 1000:
        m.fail(("focus", "note"), "'note' must be a text of at most 1000 characters")
        note = ""
    return tick, note
