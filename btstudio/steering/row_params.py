"""Per-row behaviour parameters, so one call can serve fish of several profiles.

A behaviour receives its parameters as a :class:`RowParams`: each parameter is an array
with one value per fish being computed (``None`` defaults become NaN, booleans 0/1).
When fish under different profiles run the same behaviour at the same priority slot,
the combiner gathers each fish's values from its own profile entry and computes the
behaviour once for all of them. A plain :class:`BehaviourEntry` converts by broadcasting.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray
from btstudio.steering.catalogue import BEHAVIOURS
from btstudio.steering.profile import BehaviourEntry


def _number(value: object) -> float:
    if value is None:
        return float("nan")
    return float(value)  # type: ignore[arg-type]


class RowParams:
    """Parameter arrays of one behaviour type, one value per computed fish.

    Built either from ready ``values``, or from per-profile ``tables`` and each row's
    profile index ``rows``: then a parameter is gathered on first use only, so a
    behaviour pays for the parameters it reads, not for every one in the catalogue.
    """

    __slots__ = ("type", "values", "_tables", "_rows")

    def __init__(
        self,
        type: str,
        values: dict[str, FloatArray] | None = None,
        *,
        tables: dict[str, FloatArray] | None = None,
        rows: IntArray | None = None,
    ) -> None:
        self.type = type
        self.values: dict[str, FloatArray] = {} if values is None else values
        self._tables = tables
        self._rows = rows

    def __getitem__(self, name: str) -> FloatArray:
        try:
            return self.values[name]
        except KeyError:
            if self._tables is None or self._rows is None:
                raise
            v = self._tables[name][self._rows]
            self.values[name] = v
            return v

    def flag(self, name: str) -> np.ndarray:
        """A boolean parameter as a bool array."""
        return self[name] > 0.5

    def uniform(self, name: str) -> float | None:
        """The value if it is the same for every row (else ``None``)."""
        v = self[name]
        if v.size == 0:
            return None
        first = v[0]
        if np.isnan(first):
            return None if not np.isnan(v).all() else float("nan")
        return float(first) if (v == first).all() else None

    @classmethod
    def of(cls, entry: BehaviourEntry | RowParams, m: int) -> RowParams:
        """``entry`` as row parameters for ``m`` fish."""
        if isinstance(entry, RowParams):
            return entry
        spec = BEHAVIOURS[entry.type]
        return cls(
            entry.type, {p.name: np.full(m, _number(entry.param(p.name))) for p in spec.params}
        )

    @staticmethod
    def tables(type_name: str, entries: Sequence[BehaviourEntry | None]) -> dict[str, FloatArray]:
        """Per parameter, the value of each profile's entry (NaN where it has none)."""
        spec = BEHAVIOURS[type_name]
        return {
            p.name: np.array(
                [_number(e.param(p.name)) if e is not None else np.nan for e in entries]
            )
            for p in spec.params
        }

    @classmethod
    def gather(
        cls, type_name: str, entries: Sequence[BehaviourEntry | None], row_profile: IntArray
    ) -> RowParams:
        """Row values from each row's profile entry (``entries[profile_index]``)."""
        tables = cls.tables(type_name, entries)
        return cls(type_name, {k: v[row_profile] for k, v in tables.items()})
