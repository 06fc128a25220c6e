"""User events — drop food, tap the glass — recorded with their tick for replay.

The studio's tools and ``btstudio sim --events FILE`` both go through these. An events
file is a YAML (or JSON, which is YAML) list::

    - {time: 5.0, type: drop_food, point: [0.6, 0.45, 0.2]}          # count: 5 pellets
    - {time: 8.0, type: drop_food, point: [0.3, 0.5, 0.2], kind: flakes, count: 8}
    - {time: 12.0, type: tap, point: [0.3, 0.25, 0.45], strength: 1.5}

``time`` is in simulated seconds (the event happens before the first step at or after
it), ``point`` in tank metres; ``strength`` (tap, default 1), ``count`` (drop_food,
default 5) and ``kind`` (drop_food: ``flakes`` float on the surface above the point,
``pellets`` sink from it; default pellets) are optional. At most ``limits.FOOD_ALIVE_MAX``
food items may be alive at once: a drop that, with everything dropped in the
``FOOD_LIFETIME_S`` (+1 s) before it, passes that number is refused (uneaten food lives
that long). Errors are located (``file:line:col: message``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from btstudio.sim.food import FOOD_KINDS, FOOD_LIFETIME_S
from btstudio.yamlio import LoadError, Located, Problem, is_number, limits, load_located

EVENT_TYPES = ("drop_food", "tap")
_KEYS = ("time", "type", "point", "strength", "count", "kind")


@dataclass(frozen=True)
class UserEvent:
    """One user action; ``tick`` = steps done when it happened (applied before the next)."""

    tick: int
    type: str
    point: tuple[float, float, float]
    strength: float = 1.0
    count: int = 5
    kind: str = "pellets"  # drop_food: flakes | pellets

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
            out["kind"] = self.kind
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
    rows: list[int] = []  # each event's item in the list (for located messages)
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
        kind_name = raw.get("kind", "pellets")
        if kind_name not in FOOD_KINDS:
            problems.append(
                located.problem(
                    (*here, "kind"),
                    f"food 'kind' must be one of {', '.join(FOOD_KINDS)}, got {kind_name!r}",
                )
            )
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
                str(kind_name),
            )
        )
        rows.append(i)
    order = sorted(range(len(events)), key=lambda k: events[k].tick)
    problems.extend(
        _food_limit_problems(located, [events[k] for k in order], [rows[k] for k in order], dt)
    )
    events.sort(key=lambda e: e.tick)
    return events, problems


def _food_limit_problems(
    located: Located, events: list[UserEvent], rows: list[int], dt: float
) -> list[Problem]:
    """Drops that could take the live food past ``limits.FOOD_ALIVE_MAX`` (events in tick order).

    Uneaten food lives ``FOOD_LIFETIME_S``, so what a drop adds to is at most everything
    dropped in the window before it; fish eating food only leaves more room.
    """
    window = (FOOD_LIFETIME_S + 1.0) / dt
    drops = [(e, row) for e, row in zip(events, rows, strict=True) if e.type == "drop_food"]
    problems: list[Problem] = []
    first, total = 0, 0
    for event, row in drops:
        total += event.count
        while drops[first][0].tick < event.tick - window:
            total -= drops[first][0].count
            first += 1
        if total > limits.FOOD_ALIVE_MAX:
            problems.append(
                located.problem(
                    (row, "count") if "count" in located.data[row] else (row,),
                    f"this drop makes {total} food items dropped within "
                    f"{FOOD_LIFETIME_S:g} s; at most {limits.FOOD_ALIVE_MAX} may be alive at once",
                )
            )
            total -= event.count  # a refused drop adds nothing
    return problems


def load_events(path: str | os.PathLike[str], dt: float) -> list[UserEvent]:
    """Read an events file; raise :class:`LoadError` with located problems."""
    located = load_located(path)
    events, problems = parse_events(located, dt)
    if problems:
        raise LoadError(problems)
    return events
