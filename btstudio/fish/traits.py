"""Per-fish parameter arrays gathered from the species of each fish.

Leaves and the needs model are vectorised over fish, so every species parameter they read
is one float array indexed by fish: ``traits["needs.hunger_rate"][fish]``. The table is
rebuilt when fish are added or removed (cheap: one ``take`` per parameter).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from btstudio.fish.species import SECTIONS, Species

FloatArray = np.ndarray


def _species_columns(species: Sequence[Species]) -> dict[str, np.ndarray]:
    columns: dict[str, list[float]] = {}
    if not species:  # an empty population: every name still answers (an empty array)
        for section, specs in SECTIONS.items():
            columns.update({f"{section}.{p.name}": [] for p in specs})
        for key in ("physics.radius", "band.low", "band.high", "schedule.start", "schedule.end"):
            columns[key] = []
    for sp in species:
        row: dict[str, float] = {}
        for section in SECTIONS:
            if section == "rest":
                continue
            for key, value in getattr(sp, section).items():
                if isinstance(value, bool | int | float):
                    row[f"{section}.{key}"] = float(value)
        row["physics.radius"] = sp.radius
        row["band.low"], row["band.high"] = sp.depth_band
        row["schedule.start"], row["schedule.end"] = sp.active_hours
        for key, value in row.items():
            columns.setdefault(key, []).append(value)
    return {key: np.asarray(values, dtype=float) for key, values in columns.items()}


class Traits:
    """Species parameters broadcast to fish: ``traits[name]`` is an array of shape (fish,).

    Names are ``section.key`` as in the species file (``"panic.threshold"``), plus
    ``physics.radius`` (resolved default), ``band.low``/``band.high`` (fractions of tank
    height) and ``schedule.start``/``schedule.end`` (hours).
    """

    def __init__(self, species: Sequence[Species], species_index: np.ndarray) -> None:
        self.species = tuple(species)
        self.species_index = np.asarray(species_index, dtype=np.int64)
        self._by_species = _species_columns(self.species)
        self._per_fish = {k: v[self.species_index] for k, v in self._by_species.items()}
        self._flags: dict[str, np.ndarray] = {}
        self._active: tuple[float, np.ndarray] | None = None

    def __getitem__(self, name: str) -> FloatArray:
        return self._per_fish[name]

    def names(self) -> list[str]:
        return sorted(self._per_fish)

    def of_species(self, name: str) -> FloatArray:
        """The parameter per species (shape (species,))."""
        return self._by_species[name]

    def flag(self, name: str) -> np.ndarray:
        """A boolean parameter per fish (``schooling.schools`` ...), computed once."""
        found = self._flags.get(name)
        if found is None:
            found = self._flags[name] = self._per_fish[name] > 0.5
        return found

    def active_hours(self, hour: float) -> np.ndarray:
        """True for each fish whose species is active at ``hour`` (0..24, wrapping).

        The answer for the last hour asked is kept: leaves ask it many times per step.
        Do not write into the returned array.
        """
        if self._active is not None and self._active[0] == hour:
            return self._active[1]
        start, end = self._per_fish["schedule.start"], self._per_fish["schedule.end"]
        h = hour % 24.0
        inside = (start <= h) & (h < end)
        wrapped = (h >= start) | (h < end)
        active = np.where(start <= end, inside, wrapped)
        self._active = (hour, active)
        return active
