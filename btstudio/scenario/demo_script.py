"""Demo scripts (``btstudio: demo/1``): a guided tour of the aquarium's behaviours.

A demo is a list of chapters played one after the other on one engine session. Each
chapter sets the time of day (optionally running the clock fast from ``hour`` to
``to_hour`` over the chapter: the accelerated clock that brings dusk, night and dawn
into two minutes), applies its scripted user events (the ``--events`` format, times
relative to the chapter's start) and is announced by its ``title`` while it plays::

    btstudio: demo/1
    name: tour
    description: every behaviour of the community aquarium in about two minutes
    aquarium: ../aquariums/community.yaml      # optional, relative to this file
    behaviours:                                # what the report checks off:
      feed: [feed]                             #   a name -> tree node ids that show it
      school: [school_roam]
    chapters:
      - title: Feeding - flakes float, pellets sink
        hour: 9.5                              # hour of day at the chapter's start
        to_hour: 10                            # optional: the clock runs to this hour
        seconds: 20
        follow: neon_tetra                     # the species the camera / render follows
        shows: [feed]                          # behaviours this chapter is there to show
        overlays: [target, velocity]           # overlays on the followed fish
        events:
          - {time: 1, type: drop_food, point: [0.6, 0.48, 0.2], count: 10}

Every problem is reported located (``file:line:col: message``), all of them at once.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from btstudio.engine.user_events import UserEvent, parse_events
from btstudio.project_files import DEFAULT_AQUARIUM, RESOURCES_DIR
from btstudio.render.overlays import OVERLAYS
from btstudio.sim.aquarium import Aquarium
from btstudio.sim.aquarium_file import load_aquarium
from btstudio.yamlio import FieldChecker, LoadError, Located, Problem, is_number, load_located

FORMAT_TAG = "demo/1"
DEFAULT_DEMO = RESOURCES_DIR / "demo" / "tour.yaml"
MAX_CHAPTERS = 50
MAX_CHAPTER_SECONDS = 3_600.0
DEFAULT_OVERLAYS = ("target", "velocity")
_TOP_KEYS = ("btstudio", "name", "description", "aquarium", "behaviours", "chapters")
_CHAPTER_KEYS = ("title", "hour", "to_hour", "seconds", "follow", "shows", "overlays", "events")


@dataclass(frozen=True)
class DemoChapter:
    """One announced part of the demo; ``events`` ticks count from the chapter's start."""

    title: str
    hour: float
    seconds: float
    to_hour: float | None = None
    follow: str | None = None
    shows: tuple[str, ...] = ()
    overlays: tuple[str, ...] = DEFAULT_OVERLAYS
    events: tuple[UserEvent, ...] = ()

    def hour_at(self, fraction: float) -> float:
        """The time of day ``fraction`` (0..1) through the chapter (the fast clock)."""
        if self.to_hour is None:
            return self.hour
        span = (self.to_hour - self.hour) % 24.0
        return (self.hour + span * min(max(fraction, 0.0), 1.0)) % 24.0


@dataclass(frozen=True)
class DemoScript:
    """A loaded demo: the aquarium it plays in, the behaviours it checks, its chapters."""

    name: str
    source: str
    aquarium: Aquarium
    aquarium_path: str
    behaviours: dict[str, tuple[str, ...]]
    chapters: tuple[DemoChapter, ...]
    description: str = ""

    @property
    def seconds(self) -> float:
        return sum(c.seconds for c in self.chapters)


def load_demo(path: str | os.PathLike[str] | None = None) -> DemoScript:
    """Read a demo script (default: the shipped tour); :class:`LoadError` if it is bad."""
    file = Path(path) if path is not None else DEFAULT_DEMO
    located = load_located(file)
    script, problems = parse_demo(located, file)
    if script is None:
        raise LoadError(problems)
    return script


def parse_demo(located: Located, path: Path) -> tuple[DemoScript | None, list[Problem]]:
    """The demo of a loaded document and every problem in it."""
    ck = FieldChecker(located)
    top = ck.mapping(
        (), "a demo file", required=("btstudio", "name", "chapters"), optional=_TOP_KEYS
    )
    if top is None:
        return None, ck.problems
    if "btstudio" in top and top["btstudio"] != FORMAT_TAG:
        ck.fail(("btstudio",), f"expected format tag '{FORMAT_TAG}', got {top['btstudio']!r}")
    name = ck.text(("name",), "'name'") if "name" in top else None
    aquarium_path = str(DEFAULT_AQUARIUM)
    if "aquarium" in top:
        text = ck.text(("aquarium",), "'aquarium'")
        if text is not None:
            aquarium_path = str((path.parent / text).resolve())
    try:
        aquarium = load_aquarium(aquarium_path)
    except LoadError as exc:
        ck.fail(("aquarium",), f"the aquarium cannot be loaded: {exc.problems[0]}")
        return None, ck.problems
    behaviours = _behaviours(ck, top)
    chapters = _chapters(ck, located, top, aquarium, behaviours)
    if ck.problems or name is None:
        return None, ck.problems
    description = top.get("description")
    script = DemoScript(
        name=name,
        source=located.file,
        aquarium=aquarium,
        aquarium_path=aquarium_path,
        behaviours=behaviours,
        chapters=tuple(chapters),
        description=description if isinstance(description, str) else "",
    )
    return script, []


def _behaviours(ck: FieldChecker, top: dict[str, Any]) -> dict[str, tuple[str, ...]]:
    if "behaviours" not in top:
        return {}
    given = top["behaviours"]
    names = list(given) if isinstance(given, dict) else []  # a non-mapping is reported
    data = ck.mapping(("behaviours",), "'behaviours'", optional=names)
    out: dict[str, tuple[str, ...]] = {}
    for key, ids in (data or {}).items():
        where = ("behaviours", key)
        if not isinstance(ids, list) or not ids or not all(isinstance(i, str) for i in ids):
            ck.fail(where, f"behaviour '{key}' must list the tree node ids that show it")
            continue
        out[str(key)] = tuple(ids)
    return out


def _chapters(
    ck: FieldChecker,
    located: Located,
    top: dict[str, Any],
    aquarium: Aquarium,
    behaviours: dict[str, tuple[str, ...]],
) -> list[DemoChapter]:
    items = ck.sequence(("chapters",), "'chapters'") if "chapters" in top else None
    if items is None:
        return []
    if not items:
        ck.fail(("chapters",), "a demo needs at least one chapter")
    if len(items) > MAX_CHAPTERS:
        ck.fail(("chapters",), f"a demo has at most {MAX_CHAPTERS} chapters, got {len(items)}")
        return []
    species = {entry.species for entry in aquarium.population}
    chapters: list[DemoChapter] = []
    for i in range(len(items)):
        chapter = _chapter(ck, located, ("chapters", i), aquarium.dt, species, behaviours)
        if chapter is not None:
            chapters.append(chapter)
    return chapters


def _chapter(
    ck: FieldChecker,
    located: Located,
    here: tuple[str | int, ...],
    dt: float,
    species: set[str],
    behaviours: dict[str, tuple[str, ...]],
) -> DemoChapter | None:
    raw = ck.mapping(
        here, "a chapter", required=("title", "hour", "seconds"), optional=_CHAPTER_KEYS
    )
    if raw is None:
        return None
    before = len(ck.problems)
    title = ck.text((*here, "title"), "'title'") if "title" in raw else None
    hour = ck.number((*here, "hour"), "'hour'", 0.0, 24.0) if "hour" in raw else None
    to_hour = ck.number((*here, "to_hour"), "'to_hour'", 0.0, 24.0) if "to_hour" in raw else None
    seconds = (
        ck.number((*here, "seconds"), "'seconds'", 0.0, MAX_CHAPTER_SECONDS, exclusive_min=True)
        if "seconds" in raw
        else None
    )
    follow = None
    if "follow" in raw:
        follow = ck.text((*here, "follow"), "'follow'", choices=sorted(species))
    shows = _names(ck, raw, here, "shows", sorted(behaviours), "a behaviour of 'behaviours'")
    overlays = _names(ck, raw, here, "overlays", sorted(OVERLAYS), "an overlay")
    events: list[UserEvent] = []
    if "events" in raw:
        events, more = parse_events(located.sub((*here, "events")), dt)
        ck.problems.extend(more)
        listed = raw["events"] if isinstance(raw["events"], list) else []
        for j, ev in enumerate(listed):
            time: Any = ev.get("time") if isinstance(ev, dict) else None
            if seconds is not None and is_number(time) and float(time) > seconds:
                where = (*here, "events", j, "time")
                ck.fail(where, f"event at {time:g} s is after the chapter's end ({seconds:g} s)")
    if len(ck.problems) > before or title is None or hour is None or seconds is None:
        return None
    return DemoChapter(
        title=title,
        hour=hour,
        seconds=seconds,
        to_hour=to_hour,
        follow=follow,
        shows=shows,
        overlays=overlays if "overlays" in raw else DEFAULT_OVERLAYS,
        events=tuple(events),
    )


def _names(
    ck: FieldChecker,
    raw: dict[str, Any],
    here: tuple[str | int, ...],
    key: str,
    choices: list[str],
    what: str,
) -> tuple[str, ...]:
    if key not in raw:
        return ()
    items = ck.sequence((*here, key), f"'{key}'")
    out: list[str] = []
    for j, item in enumerate(items or []):
        if item not in choices:
            ck.fail((*here, key, j), f"'{key}': {item!r} is not {what} ({', '.join(choices)})")
        else:
            out.append(str(item))
    return tuple(out)
