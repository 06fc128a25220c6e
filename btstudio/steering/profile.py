"""Steering profiles: priority tables of behaviours that designers edit as data.

A :class:`SteeringProfile` is a combiner, a max-force multiplier and an ordered list of
:class:`BehaviourEntry` (highest priority first). Each entry names a behaviour of the
catalogue, its weight, accumulator (force low-pass, 1 = raw), dithering probability and
its parameters (missing ones take the catalogue defaults). Action leaves switch fish
between profiles through the ``profile`` intent; the file form is in
:mod:`btstudio.steering.profile_file`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from btstudio.steering.catalogue import BEHAVIOURS

COMBINERS = ("running_sum", "weighted_sum", "dithering")
"""``running_sum``: weighted truncated running sum with prioritisation (default);
``weighted_sum``: weighted truncated sum; ``dithering``: prioritised dithering."""


@dataclass(frozen=True)
class BehaviourEntry:
    """One row of a priority table."""

    type: str
    weight: float = 1.0
    accumulator: float = 1.0
    probability: float = 1.0
    params: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def of(cls, type_name: str, **values: Any) -> BehaviourEntry:
        """An entry with catalogue defaults; ``values`` may set weight etc. and params."""
        spec = BEHAVIOURS[type_name]
        weight = float(values.pop("weight", spec.weight))
        acc = float(values.pop("accumulator", spec.accumulator))
        prob = float(values.pop("probability", spec.probability))
        params = spec.defaults()
        for key, value in values.items():
            params[key] = spec.param(key).check(value)
        return cls(type_name, weight, acc, prob, params)

    def param(self, name: str) -> Any:
        """The parameter value (entry's own, else the catalogue default)."""
        if name in self.params:
            return self.params[name]
        return BEHAVIOURS[self.type].param(name).default


@dataclass(frozen=True)
class SteeringProfile:
    """A named priority table (see the module docstring)."""

    name: str
    behaviours: tuple[BehaviourEntry, ...]
    combiner: str = "running_sum"
    max_force: float = 1.0  # multiplier on each fish's max force
    doc: str = ""

    def __post_init__(self) -> None:
        if self.combiner not in COMBINERS:
            raise ValueError(f"unknown combiner '{self.combiner}'")
        seen: set[str] = set()
        for entry in self.behaviours:
            if entry.type not in BEHAVIOURS:
                raise ValueError(f"unknown steering behaviour '{entry.type}'")
            if entry.type in seen:
                raise ValueError(f"behaviour '{entry.type}' appears twice in '{self.name}'")
            seen.add(entry.type)

    def entry(self, type_name: str) -> BehaviourEntry | None:
        for e in self.behaviours:
            if e.type == type_name:
                return e
        return None

    @property
    def uses_neighbours(self) -> bool:
        return any(BEHAVIOURS[e.type].uses_neighbours for e in self.behaviours)

    def neighbour_radius(self) -> float:
        """Largest radius of the profile's flocking behaviours (0 if none)."""
        radii = [
            float(e.param("radius")) for e in self.behaviours if BEHAVIOURS[e.type].uses_neighbours
        ]
        return max(radii, default=0.0)

    def to_data(self) -> dict[str, Any]:
        """Plain data in the file format (only non-default parameters are written)."""
        out: dict[str, Any] = {"combiner": self.combiner}
        if self.max_force != 1.0:
            out["max_force"] = self.max_force
        if self.doc:
            out["doc"] = self.doc
        rows = []
        for e in self.behaviours:
            spec = BEHAVIOURS[e.type]
            row: dict[str, Any] = {"type": e.type, "weight": e.weight, "accumulator": e.accumulator}
            if e.probability != spec.probability or self.combiner == "dithering":
                row["probability"] = e.probability
            for p in spec.params:
                if p.name in e.params and e.params[p.name] != p.default:
                    row[p.name] = e.params[p.name]
            rows.append(row)
        out["behaviours"] = rows
        return out
