"""User events — drop food, tap the glass — recorded with their tick for replay.

The studio's tools and ``btstudio sim --events FILE`` both go through these. An events
file is a YAML (or JSON, which is YAML) list::

    - {time: 5.0, type: drop_food, point: [0.6, 0.45, 0.2]}          # count: 5 pellets
    - {time: 12.0, type: tap, point: [0.3, 0.25, 0.45], strength: 1.5}

``time`` is in simulated seconds (the event happens before the first step at or after
it), ``point`` in tank metres; ``strength`` (tap, default 1) and ``count`` (drop_food,
default 5) are optional. Errors are located (``file:line:col: message``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from btstudio.yamlio import LoadError, Located, Problem, is_number, limits, load_located

EVENT_TYPES = ("drop_food", "tap")
_KEYS = ("time", "type", "point", "strength", "count")


@dataclass(frozen=True)
class UserEvent:
    """One user action; ``tick`` = steps done when it happened (applied before the next)."""

    tick: int
    type: str
    point: tuple[float, float, float]
    strength: float = 1.0
    count: int = 5

    def to_dict(self, dt: float) -> dict[str, object]:
        out: dict[str, object] = {
            "time": round(self.tick * dt, 9),
            "type": self.type,
            "point": list(self.point),
        }
        if self.type == "tap":
            out["strength"] = self.strength
        else:
            out["count"] = self.count
        return out


def parse_events(located: Located, dt: float) -> tuple[list[UserEvent], list[Problem]]:
    """Events of a loaded events document, sorted by tick (stable), and problems."""
    data = located.data
    if not isinstance(data, list):
        return [], [located.problem((), "an events file must be a list of events")]
    if len(data) > limits.EVENTS_MAX:
        return [], [
            located.problem(
                (), f"the file has {len(data)} events; at most {limits.EVENTS_MAX} per file"
            )
        ]
    events: list[UserEvent] = []
    problems: list[Problem] = []
    for i, raw in enumerate(data):
        here = (i,)
        if not isinstance(raw, dict):
            problems.append(located.problem(here, "an event must be a mapping"))
            continue
        bad = [k for k in raw if k not in _KEYS]
        for key in bad:
            problems.append(
                located.problem(
                    (*here, key),
                    f"unknown event key '{key}' (expected: {', '.join(_KEYS)})",
                    key=True,
                )
            )
        kind = raw.get("type")
        if kind not in EVENT_TYPES:
            problems.append(
                located.problem(
                    (*here, "type") if "type" in raw else here,
                    f"event type must be one of {', '.join(EVENT_TYPES)}, got {kind!r}",
                )
            )
            continue
        time = raw.get("time")
        if "time" not in raw:
            problems.append(located.problem(here, "an event needs 'time' (seconds)"))
            continue
        message = limits.check(time, limits.RUN_SECONDS, "event 'time'")
        if message is not None:
            problems.append(located.problem((*here, "time"), message))
            continue
        point = raw.get("point")
        if not (isinstance(point, list) and len(point) == 3 and all(is_number(v) for v in point)):
            problems.append(
                located.problem(
                    (*here, "point") if "point" in raw else here,
                    "event 'point' must be [x, y, z] in metres",
                )
            )
            continue
        far = [j for j, v in enumerate(point) if not limits.POSITION.contains(v)]
        if far:
            what = f"event 'point' {'xyz'[far[0]]}"
            message = limits.check(point[far[0]], limits.POSITION, what)
            problems.append(located.problem((*here, "point", far[0]), str(message)))
            continue
        strength = raw.get("strength", 1.0)
        message = limits.check(strength, limits.TAP_STRENGTH, "'strength'")
        if message is not None:
            problems.append(located.problem((*here, "strength"), message))
            continue
        count = raw.get("count", 5)
        message = limits.check(count, limits.DROP, "'count'")
        if message is not None:
            problems.append(located.problem((*here, "count"), message))
            continue
        # the first step at or after ``time``; the tolerance absorbs a ``dt`` written with
        # ten digits (0.0333333333 * 90 is 2.99999999...: 3 s is tick 90, not 91)
        tick = int(math.ceil(float(time) / dt - 1e-6))  # type: ignore[arg-type]
        events.append(
            UserEvent(
                tick,
                str(kind),
                (float(point[0]), float(point[1]), float(point[2])),
                float(strength),
                count,
            )
        )
    events.sort(key=lambda e: e.tick)
    return events, problems


def load_events(path: str | os.PathLike[str], dt: float) -> list[UserEvent]:
    """Read an events file; raise :class:`LoadError` with located problems."""
    located = load_located(path)
    events, problems = parse_events(located, dt)
    if problems:
        raise LoadError(problems)
    return events
