"""A species' look: body profile, colour pattern and fin shapes, in body-length units.

The renderer generates one rest mesh per shape (:mod:`btstudio.render.fish_mesh`) and skins
it every frame onto the spine joints from the animation. Lengths are fractions of the
spine length (snout = joint 0 at t = 0, last joint at t = 1), so one shape serves fish of
any size. Colours are linear RGB in [0, 1].

Appearance mapping (the ``appearance:`` section of a species file; every key optional)::

    appearance:
      plan: tetra              # start from a built-in body plan (see PLANS)
      height: 0.30             # peak body height / spine length
      width: 0.12              # peak body width / spine length
      hump: 0.35               # where along the body the height peaks (0..1)
      back: [0.45, 0.40, 0.30] # colour of the back
      belly: [0.85, 0.85, 0.80]
      fins: [0.8, 0.8, 0.7]
      patches:                 # colour patches: t = along body, v = -1 belly .. +1 back
        - {colour: [0.1, 0.5, 1.0], t: [0.15, 0.95], v: [0.05, 0.35]}
      caudal: {length: 0.32, spread: 0.28, fork: 0.4}
      dorsal: {start: 0.45, end: 0.62, height: 0.14}
      anal: {start: 0.6, end: 0.8, height: 0.08}
      pectoral: {at: 0.28, length: 0.14}
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

Colour = tuple[float, float, float]


@dataclass(frozen=True)
class Patch:
    """A colour region on the body: ``t`` range along it, ``v`` range from belly to back."""

    colour: Colour
    t: tuple[float, float]
    v: tuple[float, float]


@dataclass(frozen=True)
class FinShape:
    """A fin: caudal uses length/spread/fork; dorsal/anal start/end/height; pectoral at/length."""

    length: float = 0.0
    spread: float = 0.0
    fork: float = 0.0
    start: float = 0.0
    end: float = 0.0
    height: float = 0.0
    at: float = 0.0


@dataclass(frozen=True)
class FishShape:
    """Everything the mesh generator needs to build a species' body and fins."""

    height: float = 0.26
    width: float = 0.11
    hump: float = 0.35
    flat_belly: float = 0.0  # 0 = symmetric body, 1 = flat belly (bottom dwellers)
    back: Colour = (0.45, 0.42, 0.35)
    belly: Colour = (0.85, 0.84, 0.78)
    fins: Colour = (0.75, 0.72, 0.62)
    patches: tuple[Patch, ...] = ()
    caudal: FinShape = field(default_factory=lambda: FinShape(length=0.3, spread=0.26, fork=0.35))
    dorsal: FinShape = field(default_factory=lambda: FinShape(start=0.4, end=0.6, height=0.12))
    anal: FinShape = field(default_factory=lambda: FinShape(start=0.58, end=0.78, height=0.07))
    pectoral: FinShape = field(default_factory=lambda: FinShape(at=0.27, length=0.13))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any] | None) -> FishShape:
        """Build a shape from an ``appearance:`` mapping (already validated plain data)."""
        data = dict(data or {})
        base = PLANS.get(str(data.pop("plan", "default")), PLANS["default"])
        changes: dict[str, Any] = {}
        for key in ("height", "width", "hump", "flat_belly"):
            if key in data:
                changes[key] = float(data[key])
        for key in ("back", "belly", "fins"):
            if key in data:
                changes[key] = _colour(data[key])
        if "patches" in data:
            changes["patches"] = tuple(
                Patch(_colour(p["colour"]), _pair(p.get("t", (0, 1))), _pair(p.get("v", (-1, 1))))
                for p in data["patches"]
            )
        for key in ("caudal", "dorsal", "anal", "pectoral"):
            if key in data:
                changes[key] = replace(
                    getattr(base, key), **{k: float(v) for k, v in data[key].items()}
                )
        return replace(base, **changes)


def _colour(value: Any) -> Colour:
    r, g, b = (float(c) for c in value)
    return (r, g, b)


def _pair(value: Any) -> tuple[float, float]:
    a, b = (float(c) for c in value)
    return (a, b)


PLANS: dict[str, FishShape] = {
    "default": FishShape(),
    # slim schooling fish of the upper/middle water, iridescent lateral stripe
    "tetra": FishShape(
        height=0.27,
        width=0.11,
        hump=0.38,
        back=(0.55, 0.45, 0.30),
        belly=(0.92, 0.90, 0.85),
        fins=(0.62, 0.60, 0.55),
        patches=(
            Patch((0.10, 0.55, 1.00), (0.12, 0.72), (0.12, 0.55)),
            Patch((0.95, 0.12, 0.10), (0.45, 1.00), (-0.75, 0.08)),
        ),
        caudal=FinShape(length=0.26, spread=0.25, fork=0.45),
        dorsal=FinShape(start=0.42, end=0.56, height=0.12),
    ),
    # bottom loach: long, low, flat belly, dark bars on orange
    "loach": FishShape(
        height=0.19,
        width=0.12,
        hump=0.3,
        flat_belly=0.7,
        back=(0.95, 0.55, 0.10),
        belly=(0.98, 0.80, 0.45),
        fins=(0.90, 0.35, 0.10),
        patches=(
            Patch((0.08, 0.07, 0.06), (0.18, 0.27), (-0.6, 1.0)),
            Patch((0.08, 0.07, 0.06), (0.45, 0.56), (-0.8, 1.0)),
            Patch((0.08, 0.07, 0.06), (0.74, 0.84), (-0.8, 1.0)),
        ),
        caudal=FinShape(length=0.24, spread=0.22, fork=0.5),
        dorsal=FinShape(start=0.45, end=0.58, height=0.10),
    ),
    # deep-bodied territorial cichlid
    "cichlid": FishShape(
        height=0.42,
        width=0.13,
        hump=0.4,
        back=(0.20, 0.30, 0.75),
        belly=(0.55, 0.70, 0.95),
        fins=(0.25, 0.35, 0.80),
        patches=(
            Patch((0.06, 0.08, 0.20), (0.30, 0.38), (-0.7, 0.9)),
            Patch((0.06, 0.08, 0.20), (0.52, 0.60), (-0.7, 0.9)),
            Patch((1.00, 0.75, 0.15), (0.05, 0.16), (-0.3, 0.5)),
        ),
        caudal=FinShape(length=0.28, spread=0.34, fork=0.1),
        dorsal=FinShape(start=0.20, end=0.85, height=0.13),
        anal=FinShape(start=0.55, end=0.85, height=0.12),
    ),
    # nocturnal catfish: dark, flat belly, long adipose-like dorsal
    "catfish": FishShape(
        height=0.22,
        width=0.16,
        hump=0.28,
        flat_belly=0.8,
        back=(0.28, 0.25, 0.22),
        belly=(0.70, 0.66, 0.58),
        fins=(0.40, 0.36, 0.30),
        patches=(Patch((0.12, 0.11, 0.10), (0.0, 1.0), (0.55, 1.0)),),
        caudal=FinShape(length=0.26, spread=0.26, fork=0.55),
        dorsal=FinShape(start=0.28, end=0.40, height=0.16),
    ),
    # slender danio with horizontal stripes
    "danio": FishShape(
        height=0.22,
        width=0.09,
        hump=0.4,
        back=(0.85, 0.80, 0.55),
        belly=(0.95, 0.93, 0.85),
        fins=(0.90, 0.85, 0.70),
        patches=(
            Patch((0.10, 0.15, 0.55), (0.20, 1.0), (0.25, 0.45)),
            Patch((0.10, 0.15, 0.55), (0.25, 1.0), (-0.15, 0.05)),
            Patch((0.10, 0.15, 0.55), (0.35, 1.0), (-0.50, -0.35)),
        ),
        caudal=FinShape(length=0.28, spread=0.28, fork=0.5),
    ),
    # round, bright fancy fish (guppy/platy-like), big tail
    "livebearer": FishShape(
        height=0.33,
        width=0.13,
        hump=0.42,
        back=(0.95, 0.40, 0.12),
        belly=(1.0, 0.75, 0.45),
        fins=(0.95, 0.55, 0.25),
        caudal=FinShape(length=0.32, spread=0.27, fork=0.0),
    ),
}


from btstudio.render.appearance_check import check_appearance  # noqa: E402  (re-export)

__all__ = ["PLANS", "FinShape", "FishShape", "Patch", "check_appearance"]
