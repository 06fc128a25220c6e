"""The behaviour catalogue: every steering behaviour's parameters, as data.

The steering-table editor builds its editors from :data:`BEHAVIOURS`, the profile
validator checks entries against it, and the runtime reads parameter defaults from it.
Each :class:`BehaviourSpec` lists the behaviour's own parameters as
:class:`~btstudio.registry.ParamSpec` (type, default, range, doc) plus the defaults of the
three per-entry settings every behaviour has in a profile: ``weight``, ``accumulator``
(the per-steering force low-pass, 1 = raw) and ``probability`` (used by dithering).
``rank`` is the default priority of thesis 5.5.5 (0 = highest), so an editor can insert
a new behaviour at its natural place.

Force scales (all behaviours return newtons, scaled by the fish's ``max_force``):
seek-like behaviours return ``(desired_velocity - velocity) * max_force / max_speed``
(so from rest toward a target: exactly ``max_force``); cohesion returns
``max_force * (centre - position) / radius``; alignment ``max_force * (mean_forward -
forward)``; separation ``max_force * radius * sum((p - p_k) / |p - p_k|^2)`` (one
neighbour at the edge of the radius gives ``max_force``); wander and balance at most
``max_force``; level ``max_force * gain * distance_outside_band / falloff``.
"""

from __future__ import annotations

from dataclasses import dataclass

from btstudio.registry import ParamSpec, ParamType

F = ParamType.FLOAT
B = ParamType.BOOL


@dataclass(frozen=True)
class BehaviourSpec:
    """One steering behaviour: its name, doc, parameters and per-entry defaults."""

    name: str
    doc: str
    params: tuple[ParamSpec, ...]
    weight: float = 1.0
    accumulator: float = 1.0
    probability: float = 1.0
    rank: int = 99
    uses_neighbours: bool = False  # needs the radar's neighbour scan
    category: str = "targets"

    def param(self, name: str) -> ParamSpec:
        for spec in self.params:
            if spec.name == name:
                return spec
        raise KeyError(name)

    def defaults(self) -> dict[str, object]:
        return {p.name: p.default for p in self.params}


def _p(
    name: str, doc: str, default: float, lo: float | None = 0.0, hi: float | None = None
) -> ParamSpec:
    return ParamSpec(name, F, doc, default=default, minimum=lo, maximum=hi)


def _radius(default: float) -> ParamSpec:
    return _p("radius", "neighbour radius of this behaviour (m)", default, 0.0, 5.0)


def _fov(default: float) -> ParamSpec:
    return _p(
        "fov_deg", "full field-of-view angle (degrees, 360 = all around)", default, 0.0, 360.0
    )


def _kin(default: bool) -> ParamSpec:
    return ParamSpec(
        "same_species", B, "only fish of the own species count as neighbours", default=default
    )


MAX_NEIGHBOURS = 12
"""Default ``max_neighbours`` of every flocking behaviour, chosen from the measured cost
(``btstudio bench --only sim.neighbours``): see docs/formats.md, steering profiles."""
MAX_NEIGHBOURS_LIMIT = 64


def _cap() -> ParamSpec:
    return ParamSpec(
        "max_neighbours",
        ParamType.INT,
        "counts at most this many nearest neighbours, of those passing the radius, "
        "field-of-view and species tests",
        default=MAX_NEIGHBOURS,
        minimum=1,
        maximum=MAX_NEIGHBOURS_LIMIT,
    )


_SPECS = (
    BehaviourSpec(
        "containment",
        "Keeps the fish inside the tank: a feeler ahead (longer with speed) pushes back "
        "along the wall normal by its penetration; in a corner the fish turns once-decided "
        "left or right (from its provenance vector), keeps that turn while in the corner "
        "zone and is pushed out of it (in full in its inner half).",
        (
            _p("feeler_length", "feeler length at rest (m)", 0.04, 0.0, 2.0),
            _p("look_ahead", "extra feeler length per m/s of speed (s)", 0.5, 0.0, 10.0),
            _p("gain", "force per full feeler penetration (x max force)", 2.0, 0.0, 20.0),
            _p(
                "corner_zone",
                "distance from two side walls that counts as a corner (m)",
                0.08,
                0.0,
                2.0,
            ),
            ParamSpec(
                "corner_escape", B, "turn out of corners keeping the swimming sense", default=True
            ),
        ),
        weight=1.0,
        accumulator=0.5,
        rank=0,
        category="environment",
    ),
    BehaviourSpec(
        "obstacle_avoidance",
        "Steers around obstacle spheres in a cylinder ahead (radius = fish radius, length "
        "grows with speed): a lateral push away from the nearest threat plus braking, both "
        "stronger the closer it is.",
        (
            _p("min_length", "cylinder length at rest (m)", 0.05, 0.0, 2.0),
            _p("look_ahead", "extra cylinder length per m/s of speed (s)", 1.0, 0.0, 10.0),
            _p("lateral_gain", "lateral force scale (x max force)", 1.0, 0.0, 20.0),
            _p("braking", "braking force scale (x max force)", 0.1, 0.0, 20.0),
            _p(
                "clearance",
                "safety margin kept between body and obstacle surface (m)",
                0.01,
                0.0,
                1.0,
            ),
        ),
        weight=1.0,
        accumulator=0.8,
        rank=1,
        category="environment",
    ),
    BehaviourSpec(
        "evade",
        "Flees the predicted future position of the intent's evade-target fish "
        "(T = distance / (own max speed + target speed)).",
        (_p("panic_radius", "only evade within this distance (m); 0 = always", 0.0, 0.0, 10.0),),
        weight=1.0,
        accumulator=1.0,
        rank=2,
    ),
    BehaviourSpec(
        "flee",
        "Runs straight away from the intent's flee point at max speed.",
        (_p("panic_radius", "only flee within this distance (m); 0 = always", 0.0, 0.0, 10.0),),
        weight=1.0,
        accumulator=1.0,
        rank=2,
    ),
    BehaviourSpec(
        "seek",
        "Swims toward the intent's seek point at max speed, slowing down inside the "
        "slowing radius (arrival) when one is given.",
        (
            _p(
                "slowing_radius",
                "arrive: slow down inside this distance (m); 0 = never",
                0.0,
                0.0,
                10.0,
            ),
        ),
        weight=1.0,
        accumulator=1.0,
        rank=3,
    ),
    BehaviourSpec(
        "pursuit",
        "Seeks the predicted future position of the intent's pursue-target fish "
        "(T = distance / (own max speed + target speed)).",
        (_p("max_prediction", "cap on the prediction time T (s)", 3.0, 0.0, 60.0),),
        weight=1.0,
        accumulator=1.0,
        rank=3,
    ),
    BehaviourSpec(
        "separation",
        "Keeps distance from neighbours in radius and field of view: "
        "sum of (p - p_k) / |p - p_k|^2.",
        (_radius(0.05), _fov(300.0), _kin(False), _cap()),
        weight=1.0,
        accumulator=0.3,
        rank=4,
        uses_neighbours=True,
        category="flocking",
    ),
    BehaviourSpec(
        "cohesion",
        "Steers toward the mean position of neighbours in radius and field of view.",
        (_radius(0.2), _fov(270.0), _kin(True), _cap()),
        weight=0.5,
        accumulator=0.2,
        rank=5,
        uses_neighbours=True,
        category="flocking",
    ),
    BehaviourSpec(
        "alignment",
        "Steers the heading toward the mean heading of neighbours in radius and field of view.",
        (_radius(0.12), _fov(240.0), _kin(True), _cap()),
        weight=0.6,
        accumulator=0.2,
        rank=6,
        uses_neighbours=True,
        category="flocking",
    ),
    BehaviourSpec(
        "swarming",
        "Lennard-Jones school model: F(r) = -n A / r^(n+1) + m B / r^(m+1) along each pair "
        "(r in units of 'scale'; repulsive close in, attractive farther out). Jittery.",
        (
            _radius(0.15),
            _fov(360.0),
            _kin(True),
            _p(
                "scale",
                "distance unit of r (m); equilibrium at (mB/nA)^(1/(m-n)) units",
                0.04,
                1e-4,
                5.0,
            ),
            _p("a", "attraction strength A", 1.0, 0.0, 1e3),
            _p("b", "repulsion strength B", 0.5, 0.0, 1e3),
            _p("n", "attraction exponent n", 1.0, 0.0, 12.0),
            _p("m", "repulsion exponent m (> n)", 2.0, 0.0, 12.0),
            _cap(),
        ),
        weight=0.5,
        accumulator=0.3,
        rank=5,
        uses_neighbours=True,
        category="flocking",
    ),
    BehaviourSpec(
        "level",
        "Keeps the fish in its depth band (species band unless overridden): outside it, a "
        "vertical force proportional to the distance back into the band.",
        (
            _p(
                "falloff",
                "distance outside the band that gives gain x max force (m)",
                0.05,
                1e-4,
                5.0,
            ),
            _p("gain", "force scale (x max force)", 1.0, 0.0, 20.0),
            ParamSpec(
                "band_low",
                F,
                "lower band edge, fraction of tank height (default: species band)",
                default=None,
                minimum=0.0,
                maximum=1.0,
            ),
            ParamSpec(
                "band_high",
                F,
                "upper band edge, fraction of tank height (default: species band)",
                default=None,
                minimum=0.0,
                maximum=1.0,
            ),
        ),
        weight=0.6,
        accumulator=0.3,
        rank=7,
        category="environment",
    ),
    BehaviourSpec(
        "wander",
        "Random swimming: a target on a sphere ahead jitters by at most 'rate' per step and "
        "is re-projected onto the sphere; optional bias along the provenance vector, away "
        "from where the fish has just been.",
        (
            _p("distance", "sphere distance ahead (relative to its radius)", 2.0, 0.0, 100.0),
            _p("radius", "sphere radius (relative)", 1.0, 0.0, 100.0),
            _p("rate", "largest jitter per step (fraction of the radius)", 0.15, 0.0, 2.0),
            _p("vertical", "vertical share of the wander target (0 = flat)", 0.3, 0.0, 1.0),
            _p("provenance_bias", "pull of the provenance direction (0 = none)", 0.0, 0.0, 5.0),
        ),
        weight=0.4,
        accumulator=0.5,
        rank=8,
    ),
    BehaviourSpec(
        "balance",
        "Levels the body to the horizontal rest attitude (drives forward.y to 0).",
        (_p("gain", "force scale (x max force)", 1.0, 0.0, 20.0),),
        weight=0.5,
        accumulator=0.5,
        rank=9,
        category="environment",
    ),
)

BEHAVIOURS: dict[str, BehaviourSpec] = {s.name: s for s in _SPECS}
"""Every steering behaviour by name, in default priority order."""

ENTRY_KEYS = ("type", "weight", "accumulator", "probability")
"""Keys every profile entry may carry besides the behaviour's own parameters."""
