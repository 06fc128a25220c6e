"""Playing a demo script on an engine session: the director and what the report says.

:class:`DemoDirector` is the script's hand on a running :class:`Session` - call
:meth:`DemoDirector.before_step` before each step: it sets the time of day (the fast
clock), applies the chapter's events through the session's user-event API (so they are
recorded and replayable) and knows the chapter announced now. :class:`DemoTracker`
watches the steps (call :meth:`DemoTracker.after_step`): per chapter and species the
seconds per fish in each top-level branch and every tree node that was active, from
which the report checks off the script's behaviours. The studio's Help ▸ Demo and
``btstudio demo`` both play a script through these two; :func:`run_demo` is the
headless run.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from btstudio.bt.status import RUNNING, SUCCESS
from btstudio.engine.session import Session
from btstudio.scenario.demo_script import DemoChapter, DemoScript

FOLLOW_CHECK_TICKS = 30  # how often the director checks that the followed fish still shows


class DemoDirector:
    """Plays ``script`` on a session from its current tick (see the module docstring)."""

    def __init__(self, script: DemoScript, session: Session) -> None:
        self.script = script
        self.dt = session.world.dt
        self.start_tick = session.tick
        ends: list[int] = []
        total = 0
        for chapter in script.chapters:
            total += max(1, int(round(chapter.seconds / self.dt)))
            ends.append(total)
        self.chapter_ends = ends  # in ticks from the start
        self.index = 0  # the chapter playing (len(chapters) once done)
        self.followed: int | None = None  # the fish the chapter follows now

    @property
    def ticks(self) -> int:
        return self.chapter_ends[-1] if self.chapter_ends else 0

    @property
    def done(self) -> bool:
        return self.index >= len(self.script.chapters)

    @property
    def chapter(self) -> DemoChapter | None:
        return None if self.done else self.script.chapters[self.index]

    def chapter_start(self, index: int) -> int:
        """The chapter's first tick, counted from the demo's start."""
        return self.chapter_ends[index - 1] if index > 0 else 0

    def announcement(self) -> str:
        """What the aquarium header says now."""
        chapter = self.chapter
        if chapter is None:
            return f"Demo '{self.script.name}' finished"
        n = len(self.script.chapters)
        return f"Demo {self.index + 1}/{n}: {chapter.title}"

    def before_step(self, session: Session) -> bool:
        """Prepare the coming step; returns whether a new chapter begins with it."""
        elapsed = session.tick - self.start_tick
        began = False
        while not self.done and elapsed >= self.chapter_ends[self.index]:
            self.index += 1
            began = True
        chapter = self.chapter
        if chapter is None:
            return began
        first = self.chapter_start(self.index)
        into = elapsed - first
        began = began or into == 0
        length = self.chapter_ends[self.index] - first
        session.set_time_of_day(chapter.hour_at(into / length))
        for event in chapter.events:
            if event.tick == into:
                if event.type == "tap":
                    session.tap_glass(np.asarray(event.point), event.strength)
                else:
                    session.drop_food(np.asarray(event.point), event.count, event.kind)
        if began or into % FOLLOW_CHECK_TICKS == 0:
            self._refresh_followed(session, began)
        return began

    def _refresh_followed(self, session: Session, began: bool) -> None:
        """Keep the followed fish while it shows the chapter's behaviour, else pick one
        that does (a new chapter always picks afresh)."""
        chapter = self.chapter
        current = None if began else self.followed
        if chapter is None or (current is not None and self._shows_now(session, current)):
            return
        self.followed = self.followed_fish(session)

    def _shows_now(self, session: Session, fish: int) -> bool:
        chapter = self.chapter
        if chapter is None or chapter.follow is None or session.steering_only:
            return False
        ids = [i for b in chapter.shows for i in self.script.behaviours.get(b, ())]
        slot, agent = session.slot_of_fish(fish)
        return shows({chapter.follow: set(slot.runner.running_path(agent))}, ids)

    def followed_fish(self, session: Session) -> int | None:
        """The fish the chapter follows: of its species, the first one whose running path
        shows one of the chapter's behaviours (else the first of the species)."""
        chapter = self.chapter
        if chapter is None or chapter.follow is None:
            return None
        names = session.world.species_names()
        if chapter.follow not in names:
            return None
        rows = np.flatnonzero(session.world.fish.species == names.index(chapter.follow))
        if not rows.size:
            return None
        for fish in rows.tolist():
            if self._shows_now(session, fish):
                return int(fish)
        return int(rows[0])


def shows(nodes: dict[str, set[str]], ids: tuple[str, ...] | list[str]) -> bool:
    """Whether the active ``nodes`` (per species) include one of ``ids``; an id
    ``species:node`` counts only for that species' fish."""
    for ident in ids:
        species, _, node = ident.rpartition(":")
        if species:
            if node in nodes.get(species, ()):
                return True
        elif any(node in seen for seen in nodes.values()):
            return True
    return False


@dataclass
class ChapterRecord:
    """What happened in one chapter: per species, branch fish-ticks and active nodes."""

    title: str
    first_tick: int
    branch_ticks: dict[str, dict[str, int]] = field(default_factory=dict)
    nodes: dict[str, set[str]] = field(default_factory=dict)
    events: int = 0
    ticks: int = 0
    render: str | None = None
    followed: int | None = None


class DemoTracker:
    """Records every step of a demo (see the module docstring)."""

    def __init__(self, director: DemoDirector, session: Session) -> None:
        self.director = director
        self.session = session
        self.records: list[ChapterRecord] = []
        self._species = session.world.species_names()

    def after_step(self) -> None:
        """Count the step into the chapter it belonged to."""
        director, session = self.director, self.session
        index = min(director.index, len(director.script.chapters) - 1)
        while len(self.records) <= index:
            k = len(self.records)
            self.records.append(
                ChapterRecord(director.script.chapters[k].title, director.chapter_start(k))
            )
        record = self.records[index]
        record.ticks += 1
        if session.steering_only:
            return
        species_of = session.world.fish.species
        for slot in session.trees.values():
            summary = slot.runner.last_summary
            if summary is None or not len(summary.agents):
                continue
            status = summary.node_status[:, summary.agents]
            active = (status == SUCCESS) | (status == RUNNING)
            fish_species = species_of[slot.fish[summary.agents]]
            branch_rows = [n.index for n in slot.branch_nodes()]
            branch_ids = [n.id for n in slot.branch_nodes()]
            ids = [n.id for n in slot.tree.nodes]
            for s in np.unique(fish_species).tolist():
                name = self._species[s]
                cols = active[:, fish_species == s]
                seen = record.nodes.setdefault(name, set())
                seen.update(ids[i] for i in np.flatnonzero(cols.any(axis=1)).tolist())
                counts = record.branch_ticks.setdefault(name, {})
                branch = cols[branch_rows]
                which = np.where(branch.any(axis=0), np.argmax(branch, axis=0), -1)
                for w in which.tolist():
                    label = branch_ids[w] if w >= 0 else "none"
                    counts[label] = counts.get(label, 0) + 1


def demo_report(tracker: DemoTracker, seed: int) -> dict[str, Any]:
    """The demo's JSON report: chapters, seconds per branch, the behaviours seen."""
    director, session = tracker.director, tracker.session
    script, dt = director.script, session.world.dt
    names = session.world.species_names()
    counts = {n: int((session.world.fish.species == k).sum()) for k, n in enumerate(names)}
    chapters: list[dict[str, Any]] = []
    seen_in: dict[str, list[int]] = {b: [] for b in script.behaviours}
    for i, record in enumerate(tracker.records):
        chapter = script.chapters[i]
        species: dict[str, Any] = {}
        for name in sorted(record.branch_ticks):
            per_fish = dt / max(counts.get(name, 0), 1)
            species[name] = {
                "branch_seconds": {
                    k: round(v * per_fish, 2) for k, v in sorted(record.branch_ticks[name].items())
                },
                "nodes": sorted(record.nodes.get(name, ())),
            }
        shown = [b for b, ids in script.behaviours.items() if shows(record.nodes, ids)]
        for b in shown:
            seen_in[b].append(i + 1)
        entry: dict[str, Any] = {
            "chapter": i + 1,
            "title": record.title,
            "from_s": round(record.first_tick * dt, 3),
            "seconds": round(record.ticks * dt, 3),
            "hour": chapter.hour,
            "behaviours": shown,
            "missing": [b for b in chapter.shows if b not in shown],
            "species": species,
        }
        if chapter.to_hour is not None:
            entry["to_hour"] = chapter.to_hour
        if record.followed is not None:
            entry["followed_fish"] = record.followed
        if record.render is not None:
            entry["render"] = record.render
        chapters.append(entry)
    return {
        "demo": script.name,
        "source": script.source,
        "seed": seed,
        "seconds": round(sum(r.ticks for r in tracker.records) * dt, 3),
        "fish": session.world.fish.n,
        "behaviours": {b: {"seen": bool(c), "chapters": c} for b, c in seen_in.items()},
        "not_seen": [b for b, c in seen_in.items() if not c],
        "events": len(session.events),
        "chapters": chapters,
    }


Render = Callable[[Session, DemoChapter, int, int | None], str | None]


def run_demo(
    script: DemoScript,
    session: Session,
    seed: int,
    render: Render | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Play the whole script on ``session`` headless and return the report.

    ``render(session, chapter, number, fish)`` is called at the end of each chapter (the
    followed fish, if any) and returns the file it wrote; ``progress`` gets each
    chapter's announcement as it begins.
    """
    director = DemoDirector(script, session)
    tracker = DemoTracker(director, session)
    for _ in range(director.ticks):
        if director.before_step(session) and progress is not None:
            progress(director.announcement())
        session.step()
        tracker.after_step()
        index = director.index
        if session.tick - director.start_tick == director.chapter_ends[index]:
            record = tracker.records[index]
            record.followed = director.followed_fish(session)
            director.followed = record.followed
            if render is not None:
                record.render = render(session, script.chapters[index], index + 1, record.followed)
    director.index = len(script.chapters)
    return demo_report(tracker, seed)
