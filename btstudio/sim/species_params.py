"""Physical parameters of a fish species, with built-in defaults for five species.

:class:`SpeciesPhysics` is what the simulation needs to create and move a fish. The fish
layer fills it from species files (``species/*.yaml``); until a species file exists the
built-in table :data:`BUILTIN_SPECIES` is used, so ``btstudio sim`` runs on its own.

Units: metres, seconds, kilograms, newtons. ``max_force`` is the largest steering force;
water drag is scaled so that under ``max_force`` the terminal speed is ``max_speed``.
The depth band is given as fractions of the tank height (0 = bottom, 1 = surface).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SpeciesPhysics:
    """Size, mass, speed, force, comfort depth band and default steering profile."""

    name: str
    body_length: float  # m, snout to tail tip
    radius: float  # m, collision sphere around the fish's centre
    mass: float  # kg
    max_speed: float  # m/s, terminal speed under max_force
    max_force: float  # N
    band_low: float = 0.0  # fraction of tank height
    band_high: float = 1.0
    default_profile: str = "roam"
    rest_kind: str = "plants"  # preferred rest place kind (see decoration.REST_KINDS)
    nocturnal: bool = False
    schooling: bool = False

    def __post_init__(self) -> None:
        checks = {
            "body_length": self.body_length,
            "radius": self.radius,
            "mass": self.mass,
            "max_speed": self.max_speed,
            "max_force": self.max_force,
        }
        for key, value in checks.items():
            if not value > 0:
                raise ValueError(f"species '{self.name}': {key} must be > 0, got {value}")
        if not 0.0 <= self.band_low <= self.band_high <= 1.0:
            raise ValueError(
                f"species '{self.name}': need 0 <= band_low <= band_high <= 1, "
                f"got {self.band_low}..{self.band_high}"
            )


def _accel(mass: float, accel: float) -> float:
    return mass * accel


BUILTIN_SPECIES: dict[str, SpeciesPhysics] = {
    s.name: s
    for s in (
        SpeciesPhysics(
            "neon_tetra",
            body_length=0.035,
            radius=0.007,
            mass=0.0006,
            max_speed=0.16,
            max_force=_accel(0.0006, 1.2),
            band_low=0.4,
            band_high=0.9,
            default_profile="school",
            rest_kind="plants",
            schooling=True,
        ),
        SpeciesPhysics(
            "kuhli_loach",
            body_length=0.08,
            radius=0.008,
            mass=0.002,
            max_speed=0.10,
            max_force=_accel(0.002, 0.8),
            band_low=0.0,
            band_high=0.15,
            default_profile="bottom",
            rest_kind="crevice",
        ),
        SpeciesPhysics(
            "bristlenose_pleco",
            body_length=0.11,
            radius=0.018,
            mass=0.012,
            max_speed=0.08,
            max_force=_accel(0.012, 0.5),
            band_low=0.0,
            band_high=0.3,
            default_profile="bottom",
            rest_kind="crevice",
            nocturnal=True,
        ),
        SpeciesPhysics(
            "ram_cichlid",
            body_length=0.06,
            radius=0.014,
            mass=0.004,
            max_speed=0.14,
            max_force=_accel(0.004, 1.0),
            band_low=0.1,
            band_high=0.5,
            default_profile="territorial",
            rest_kind="shade",
        ),
        SpeciesPhysics(
            "dwarf_gourami",
            body_length=0.07,
            radius=0.016,
            mass=0.005,
            max_speed=0.10,
            max_force=_accel(0.005, 0.7),
            band_low=0.6,
            band_high=1.0,
            default_profile="roam",
            rest_kind="plants",
        ),
    )
}
