"""Parameter overrides for sweeps: ``species.NAME.FIELD`` and
``steering.PROFILE.BEHAVIOUR.PARAM`` set to a number before a scenario runs.

* ``species.neon_tetra.max_speed`` — a field of one of the species file's sections
  (physics, needs, feeding, panic, schooling, rivalry, rest); ``species.NAME.SECTION.FIELD``
  names the section when a field name is ambiguous.
* ``steering.school.cohesion.weight`` — ``weight``, ``accumulator``, ``probability`` or a
  parameter of behaviour ``cohesion`` in profile ``school`` (a tree's ``steering:``
  profile or a built-in one); ``steering.school.max_force`` the profile's multiplier.

:func:`parse_vary` reads ``KEY=LO:HI:STEPS`` (evenly spaced, both ends included).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

from btstudio.fish.species import SECTIONS, Species
from btstudio.registry import ParamSpec, ParamType
from btstudio.steering.catalogue import BEHAVIOURS
from btstudio.steering.profile import BehaviourEntry, SteeringProfile

MAX_STEPS = 100
_ROW_FIELDS = ("weight", "accumulator", "probability")


class OverrideError(ValueError):
    """An override names something that does not exist or a value out of range."""


def parse_vary(text: str) -> tuple[str, list[float]]:
    """``KEY=LO:HI:STEPS`` -> (key, values)."""
    key, sep, spec = text.partition("=")
    parts = spec.split(":")
    if not sep or not key or len(parts) != 3:
        raise OverrideError(f"--vary '{text}' must read KEY=LO:HI:STEPS")
    try:
        lo, hi, steps = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise OverrideError(
            f"--vary '{text}': LO and HI must be numbers, STEPS a whole number"
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or not 1 <= steps <= MAX_STEPS:
        raise OverrideError(f"--vary '{text}': LO/HI must be finite and STEPS 1 .. {MAX_STEPS}")
    if steps == 1:
        return key, [lo]
    return key, [lo + (hi - lo) * i / (steps - 1) for i in range(steps)]


def apply_species(
    species: Mapping[str, Species], overrides: Sequence[tuple[str, float]]
) -> dict[str, Species]:
    """The species with the ``species.*`` overrides applied (others untouched)."""
    out = dict(species)
    for key, value in overrides:
        parts = key.split(".")
        if parts[0] != "species":
            continue
        if len(parts) not in (3, 4) or parts[1] not in out:
            raise OverrideError(
                f"'{key}': expected species.NAME.FIELD with NAME one of {', '.join(sorted(out))}"
            )
        sp = out[parts[1]]
        section = _section_of(key, parts)
        current = dict(getattr(sp, section))
        field_name = parts[-1]
        spec = next(p for p in SECTIONS[section] if p.name == field_name)
        try:
            current[field_name] = _checked(spec, value)
        except (ValueError, TypeError) as exc:
            raise OverrideError(f"'{key}' = {value:g}: {exc}") from None
        changes: dict[str, Any] = {section: current}
        out[parts[1]] = dataclasses.replace(sp, **changes)
    return out


def _checked(spec: ParamSpec, value: float) -> object:
    """``value`` checked by the parameter's own rule (whole numbers rounded for INT)."""
    if spec.type is ParamType.INT:
        return spec.check(int(round(value)))
    return spec.check(float(value))


def _section_of(key: str, parts: list[str]) -> str:
    if len(parts) == 4:
        if parts[2] not in SECTIONS or all(p.name != parts[3] for p in SECTIONS[parts[2]]):
            raise OverrideError(f"'{key}': no field '{parts[3]}' in section '{parts[2]}'")
        return parts[2]
    hits = [s for s, specs in SECTIONS.items() if any(p.name == parts[2] for p in specs)]
    if not hits:
        raise OverrideError(f"'{key}': species files have no field '{parts[2]}'")
    if len(hits) > 1:
        raise OverrideError(
            f"'{key}': '{parts[2]}' is in several sections "
            f"({', '.join(hits)}); write species.NAME.SECTION.FIELD"
        )
    return hits[0]


def apply_steering(
    profiles: Sequence[SteeringProfile], overrides: Sequence[tuple[str, float]]
) -> list[SteeringProfile]:
    """The profiles changed by the ``steering.*`` overrides (only those changed).

    PROFILE is a profile's name as a tree names it (``school``: every tree's ``school``,
    registered as ``<tree>/school``) or its full ``<tree>/<profile>`` name.
    """
    by_name = {p.name: p for p in profiles}
    changed: dict[str, SteeringProfile] = {}
    for key, value in overrides:
        parts = key.split(".")
        if parts[0] != "steering":
            continue
        targets = [n for n in by_name if len(parts) > 1 and parts[1] in (n, n.split("/")[-1])]
        if len(parts) < 3 or not targets:
            short = sorted({n.split("/")[-1] for n in by_name})
            raise OverrideError(
                f"'{key}': expected steering.PROFILE.BEHAVIOUR.PARAM with "
                f"PROFILE one of {', '.join(short)}"
            )
        for target in targets:
            profile = changed.get(target, by_name[target])
            changed[target] = _with_override(key, parts, profile, value)
    return list(changed.values())


def _with_override(
    key: str, parts: list[str], profile: SteeringProfile, value: float
) -> SteeringProfile:
    if len(parts) == 3 and parts[2] == "max_force":
        return dataclasses.replace(profile, max_force=float(value))
    if len(parts) != 4:
        raise OverrideError(f"'{key}': expected steering.PROFILE.BEHAVIOUR.PARAM")
    entry = profile.entry(parts[2])
    if entry is None:
        names = ", ".join(e.type for e in profile.behaviours)
        raise OverrideError(
            f"'{key}': profile '{parts[1]}' has no behaviour '{parts[2]}' (it has {names})"
        )
    return dataclasses.replace(
        profile,
        behaviours=tuple(
            _with_value(key, e, parts[3], value) if e is entry else e for e in profile.behaviours
        ),
    )


def _with_value(key: str, entry: BehaviourEntry, name: str, value: float) -> BehaviourEntry:
    if name in _ROW_FIELDS:
        changes: dict[str, Any] = {name: float(value)}
        return dataclasses.replace(entry, **changes)
    spec = BEHAVIOURS[entry.type]
    try:
        checked = _checked(spec.param(name), value)
    except KeyError:
        params = ", ".join([*_ROW_FIELDS, *(p.name for p in spec.params)])
        raise OverrideError(
            f"'{key}': behaviour '{entry.type}' has no '{name}' (it has {params})"
        ) from None
    except (ValueError, TypeError) as exc:
        raise OverrideError(f"'{key}' = {value:g}: {exc}") from None
    return dataclasses.replace(entry, params={**entry.params, name: checked})
