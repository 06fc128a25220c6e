"""Hunger, stress and fatigue per fish: levels in [0, 1] that rise and fall over time.

One :class:`Needs` holds three arrays over all fish and advances them once per step
(vectorised; rates come from :class:`~btstudio.fish.traits.Traits`):

* **hunger** rises at ``needs.hunger_rate`` per second; eating a pellet removes
  ``needs.pellet_satiation`` (:meth:`eat`).
* **stress** rises with the perceived threat ``θ`` (a tap nearby, a chasing rival):
  ``stress += stress_gain · θ · dt``, and decays exponentially
  (``stress *= exp(-stress_decay · dt)``) — so it falls back once the threat is gone.
  High stress amplifies perceived threat in the panic check (jumpier fish).
* **fatigue** follows the species' activity schedule over the day/night cycle: while
  active and awake it rises slowly (``fatigue_rate``, more at speed); outside the active
  hours an awake fish gets sleepy fast (``sleepiness_rate``); a resting fish recovers at
  ``recovery_rate``. So every fish is tired at its rest time and rested again by its
  active time, and long active spells also call for short rests.
"""

from __future__ import annotations

import numpy as np

from btstudio.fish.traits import Traits

# Fish start ready for food (an aquarium is watched to see them fed): hungry enough that
# food dropped in the first minute is noticed across a good part of the tank.
START_HUNGER = (0.35, 0.75)


_KEEP: list[tuple[np.ndarray, float, np.ndarray]] = []


def _stress_keep(decay: np.ndarray, dt: float) -> np.ndarray:
    """``exp(-decay * dt)``, computed again only for another decay array or step (the
    traits' arrays are fixed; the last answer is kept, so a step costs no numpy call)."""
    cached = _KEEP[0] if _KEEP else None  # read once: another thread may replace it
    if cached is None or cached[0] is not decay or cached[1] != dt:
        cached = (decay, dt, np.exp(-decay * dt))
        _KEEP[:] = [cached]
    return cached[2]


class Needs:
    """The three need levels of every fish, plus whether each fish is resting now."""

    def __init__(self, count: int, rng: np.random.Generator | None = None) -> None:
        rng = rng or np.random.default_rng(0)
        self.hunger = rng.uniform(START_HUNGER[0], START_HUNGER[1], count)
        self.stress = np.zeros(count)
        self.fatigue = rng.uniform(0.0, 0.2, count)
        self.resting = np.zeros(count, dtype=bool)

    def __len__(self) -> int:
        return int(self.hunger.shape[0])

    def resize(self, count: int) -> None:
        """Grow (new fish start hungry, calm and rested) or shrink the arrays."""
        old = len(self)
        hungry = sum(START_HUNGER) / 2.0
        for name, fill in (("hunger", hungry), ("stress", 0.0), ("fatigue", 0.1)):
            arr = getattr(self, name)
            setattr(self, name, np.concatenate([arr[:count], np.full(max(0, count - old), fill)]))
        self.resting = np.concatenate(
            [self.resting[:count], np.zeros(max(0, count - old), dtype=bool)]
        )

    def step(
        self,
        dt: float,
        traits: Traits,
        active: np.ndarray,
        threat: np.ndarray,
        speed_fraction: np.ndarray,
    ) -> None:
        """Advance all levels by ``dt`` seconds.

        ``active``: fish inside their species' active hours; ``threat``: perceived threat
        in [0, 1] per fish this step; ``speed_fraction``: speed / max speed per fish.
        One compiled pass (:func:`btstudio.fish.kernels.needs_step`).
        """
        from btstudio.fish.kernels import needs_step

        needs_step(
            self.hunger,
            self.stress,
            self.fatigue,
            self.resting,
            np.asarray(active, dtype=bool),
            np.asarray(threat, dtype=float),
            np.asarray(speed_fraction, dtype=float),
            traits["needs.hunger_rate"],
            traits["needs.stress_gain"],
            _stress_keep(traits["needs.stress_decay"], dt),
            traits["needs.fatigue_rate"],
            traits["needs.sleepiness_rate"],
            traits["needs.recovery_rate"],
            float(dt),
        )

    def eat(self, fish: np.ndarray, traits: Traits, nutrition: np.ndarray | float = 1.0) -> None:
        """Each fish in ``fish`` ate ``nutrition`` pellets' worth (a flake is half a
        pellet): its hunger drops by its satiation times that."""
        fish = np.asarray(fish, dtype=np.int64)
        amount = traits["needs.pellet_satiation"][fish] * nutrition
        np.subtract.at(self.hunger, fish, amount)
        np.clip(self.hunger, 0.0, 1.0, out=self.hunger)

    def add_stress(self, fish: np.ndarray, amount: np.ndarray | float) -> None:
        """A sudden fright: raise stress at once (taps add their strength)."""
        self.stress[fish] = np.clip(self.stress[fish] + amount, 0.0, 1.0)
