"""Every documented limit of btstudio's inputs, in one place.

A *limit* is the accepted range of a number in a file or on the command line, or the
documented maximum of a count (fish per aquarium, events per file, ticks per trace, …).
The loaders and the command line check their values against these (through
:class:`~btstudio.yamlio.fields.FieldChecker` and :func:`check`), the property test walks
them, and ``docs/formats.md`` lists them (generated from :data:`LIMITS` by
``btstudio schema --docs docs``). Every value is also finite (the one number rule of
:mod:`btstudio.yamlio.fields`), so a range here never has to say it.

To add a limit: ``NAME = limit("key", low, high, unit, "where it applies")`` (or
:func:`count` for a whole-number maximum), then ``NAME_MAX = int(NAME.high)`` if code
needs the bare number. Why each bound is what it is stays in the ``why`` text, which
the documentation prints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

LIMITS: dict[str, Limit] = {}


@dataclass(frozen=True)
class Limit:
    """The accepted range ``[low, high]`` (``(low, high]`` when ``low_open``) of a value."""

    key: str  # stable identifier (the documentation's row, tests)
    low: float
    high: float
    unit: str  # "m", "s", "fish", "" …
    where: str  # the fields / options it applies to
    why: str = ""
    low_open: bool = False
    whole: bool = False  # a count: whole numbers only

    @property
    def interval(self) -> str:
        """``[0.1, 100]`` or ``(0, 1]`` for messages and documentation."""
        left = "(" if self.low_open else "["
        return f"{left}{_num(self.low)}, {_num(self.high)}]"

    def contains(self, value: Any) -> bool:
        """``value`` is a finite number (a whole one for counts) inside the range."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            return False
        if self.whole and not isinstance(value, int):
            return False
        if isinstance(value, float) and not math.isfinite(value):
            return False
        if value < self.low or (self.low_open and value == self.low):
            return False
        return value <= self.high

    def problem(self, value: Any, what: str) -> str | None:
        """``None`` when ``value`` is accepted, else the message ``what must be …, got …``."""
        if self.contains(value):
            return None
        kind = "a whole number" if self.whole else "a number"
        return f"{what} must be {kind} in {self.interval}{_unit(self.unit)}, got {shown(value)}"


def _num(value: float) -> str:
    if float(value).is_integer() and abs(value) < 1e19:
        return str(int(value))
    return f"{value:g}"


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def shown(value: Any) -> str:
    """A value for a message: short even for a 400-digit number."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int) and abs(value) > 10**15:
        return f"a {len(str(abs(value)))}-digit number"
    if isinstance(value, float):
        return f"{value:g}"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def limit(
    key: str,
    low: float,
    high: float,
    unit: str,
    where: str,
    why: str = "",
    low_open: bool = False,
) -> Limit:
    """Declare (and register) the range of a number."""
    found = Limit(key, float(low), float(high), unit, where, why, low_open)
    return _register(found)


def count(key: str, high: int, unit: str, where: str, why: str = "", low: int = 0) -> Limit:
    """Declare (and register) a whole-number count ``low .. high``."""
    return _register(Limit(key, low, high, unit, where, why, whole=True))


def _register(item: Limit) -> Limit:
    if item.key in LIMITS:
        raise ValueError(f"limit {item.key!r} declared twice")
    LIMITS[item.key] = item
    return item


def check(value: Any, item: Limit, what: str) -> str | None:
    """The message for a refused value (``None`` if accepted); for options and events."""
    return item.problem(value, what)


# -- counts -----------------------------------------------------------------------------

FISH = count(
    "fish",
    10_000,
    "fish",
    "all `population:` entries of an aquarium together; `sim --fish`; a recording's `fish`",
    "twice the largest population benchmarked (5,000); memory grows with it",
)
FISH_MAX = int(FISH.high)
EVENTS = count(
    "events",
    5_000,
    "events",
    "the events of one events file (`sim --events`), scenario or recording",
    "an event a second for 83 minutes; a file also holds at most 100,000 YAML nodes",
)
EVENTS_MAX = int(EVENTS.high)
DROP = count(
    "drop_count",
    1_000,
    "pellets",
    "`count:` of one `drop_food` event",
    "a generous handful; the live food is capped separately (`food_alive`)",
    low=1,
)
DROP_MAX = int(DROP.high)
FOOD_ALIVE = count(
    "food_alive",
    1_000,
    "items",
    "flakes and pellets alive in the water at once: a studio drop past it is refused with a "
    "message, an events file whose drops within the food's 600 s lifetime pass it gets a "
    "located error",
    "drops are amortised O(1) and dead food is compacted, but every living item is "
    "moved and looked at each step; uneaten food rots 600 s after its drop",
)
FOOD_ALIVE_MAX = int(FOOD_ALIVE.high)
RUN_TICKS = count(
    "run_ticks",
    100_000_000,
    "steps",
    "steps of one run (`sim --seconds` / the aquarium's `dt`); a recording's `ticks`",
    "about five weeks at 30 steps a second",
)
RUN_TICKS_MAX = int(RUN_TICKS.high)
TRACE_TICKS = count(
    "trace_ticks",
    10_000_000,
    "ticks",
    "`trace --ticks`",
    "the lines stream out as they are made; 10 million lines are about 1 GB",
)
TRACE_TICKS_MAX = int(TRACE_TICKS.high)
SEED = count(
    "seed",
    2**63 - 1,
    "",
    "`seed:` of aquariums, recordings and scenario seed lists; `--seed` options",
    "a 64-bit seed",
)
SEED_MAX = int(SEED.high)

# -- ranges -----------------------------------------------------------------------------

RUN_SECONDS = limit(
    "run_seconds",
    0.0,
    10_000_000.0,
    "s",
    "`sim --seconds`; an event's `time:`; a recording's `seconds`",
    "about 115 days of simulated time; a run is also at most `run_ticks` steps",
)
DT = limit(
    "dt",
    1e-4,
    1.0,
    "s",
    "an aquarium's `dt:` (the fixed step)",
    "below 0.1 ms the step count of any run explodes; above 1 s fish jump through walls",
)
TRACE_DT = limit(
    "trace_dt",
    1e-6,
    3600.0,
    "s",
    "`trace --dt`",
    "seconds per tick of a world-free dry run",
    low_open=False,
)
TANK_SIZE = limit(
    "tank_size",
    0.1,
    100.0,
    "m",
    "an aquarium's `tank:` `width`, `height` and `depth`",
    "below 10 cm no fish fits; the navigation grid coarsens on big tanks (`nav_cells`)",
)
NAV_CELLS = count(
    "nav_cells",
    100_000,
    "cells",
    "cells of a tank's navigation grid (2.5 cm cells, larger on big tanks to stay below)",
    "about 200 MB and 1 s of CPU per flow field; the community tank has 17,280 cells",
)
NAV_CELLS_MAX = int(NAV_CELLS.high)
DAY_LENGTH = limit(
    "day_length",
    1.0,
    10_000_000.0,
    "s",
    "an aquarium's `clock: day_length` (seconds per simulated 24 h)",
    low_open=False,
)
OBSTACLE_RADIUS = limit(
    "obstacle_radius",
    0.0,
    10.0,
    "m",
    "a decoration sphere's `radius` and a rest place's `radius`",
    low_open=True,
)
TAP_STRENGTH = limit(
    "tap_strength",
    0.0,
    10.0,
    "",
    "`strength:` of a `tap` event (1 = a firm knock; the studio taps 0.4, 1 and 2)",
    "a knock ten times a firm one already sends every fish in reach into flight",
    low_open=True,
)
POSITION = limit(
    "position",
    -1000.0,
    1000.0,
    "m",
    "each coordinate of an event's `point:` (points outside the tank are clamped)",
)
PARAM_MAGNITUDE = limit(
    "param_magnitude",
    -1e9,
    1e9,
    "",
    "any node, steering or species parameter without a maximum (or minimum) of its own",
    "31 years in seconds, a billion repetitions: beyond it a value is a typo or an attack",
)
THRESHOLD = limit(
    "threshold",
    -1e9,
    1e9,
    "",
    "a scenario expectation's `at_least`, `at_most` or `equals` (a metric's value)",
    "every metric (counts, seconds, fractions, distances) is far inside it",
)
