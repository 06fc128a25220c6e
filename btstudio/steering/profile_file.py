"""The ``steering:`` section of tree and species files: parse, validate, write back.

Format (a mapping of profile name to profile)::

    steering:
      school:
        combiner: running_sum        # running_sum (default) | weighted_sum | dithering
        max_force: 1.0               # optional multiplier on the fish's max force (> 0)
        doc: tight parallel school   # optional text
        behaviours:                  # priority order, highest first; each type once
          - {type: containment, weight: 1.0, accumulator: 0.5, feeler_length: 0.04}
          - {type: separation, weight: 1.5, radius: 0.05, fov_deg: 300}
          - {type: cohesion, weight: 0.5, radius: 0.2, fov_deg: 270}

Each behaviour row has ``type`` (a name of :data:`~btstudio.steering.catalogue.BEHAVIOURS`),
optional ``weight`` (>= 0), ``accumulator`` (0 < a <= 1), ``probability`` (0..1, used by
dithering) and the behaviour's own parameters inline (see the catalogue; missing ones
take their defaults). Keys starting with ``x-`` are ignored. Profile names follow node-id
rules (``[A-Za-z_][A-Za-z0-9_.-]*``).
"""

from __future__ import annotations

import difflib
import re
from typing import Any

from btstudio.registry import ParamError
from btstudio.steering.catalogue import BEHAVIOURS, ENTRY_KEYS
from btstudio.steering.profile import COMBINERS, BehaviourEntry, SteeringProfile
from btstudio.yamlio import KeyPath, Located, Problem, within

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*$")
_PROFILE_KEYS = ("combiner", "max_force", "doc", "behaviours")


def _did_you_mean(word: str, options: list[str]) -> str:
    hit = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    return f" (did you mean '{hit[0]}'?)" if hit else ""


def parse_profiles(
    located: Located, path: KeyPath
) -> tuple[dict[str, SteeringProfile], list[Problem]]:
    """Read the ``steering:`` mapping at ``path`` of ``located``.

    Returns the valid profiles and every problem (located at the offending value or key);
    a profile with any problem is left out of the result.
    """
    problems: list[Problem] = []
    data: Any = located.data
    for step in path:
        data = data[step]
    if not isinstance(data, dict):
        return {}, [located.problem(path, "'steering' must be a mapping of profile names")]
    profiles: dict[str, SteeringProfile] = {}
    for name, body in data.items():
        here = (*path, name)
        if not isinstance(name, str) or not _NAME.match(name):
            problems.append(located.problem(here, f"invalid profile name {name!r}", key=True))
            continue
        profile, found = _profile(located, here, name, body)
        problems.extend(found)
        if profile is not None and not found:
            profiles[name] = profile
    return profiles, problems


def _profile(
    located: Located, path: KeyPath, name: str, body: Any
) -> tuple[SteeringProfile | None, list[Problem]]:
    out: list[Problem] = []
    if not isinstance(body, dict):
        return None, [located.problem(path, f"steering profile '{name}' must be a mapping")]
    for key in body:
        if key not in _PROFILE_KEYS and not str(key).startswith("x-"):
            hint = _did_you_mean(str(key), list(_PROFILE_KEYS))
            out.append(
                located.problem(
                    (*path, key),
                    f"unknown key '{key}' in steering profile '{name}'{hint}",
                    key=True,
                )
            )
    combiner = body.get("combiner", "running_sum")
    if combiner not in COMBINERS:
        out.append(
            located.problem(
                (*path, "combiner"),
                f"combiner must be one of {', '.join(COMBINERS)}, got {combiner!r}",
            )
        )
    max_force = body.get("max_force", 1.0)
    if not within(max_force, 0.0, 100.0, lo_open=True):
        out.append(
            located.problem(
                (*path, "max_force"),
                f"max_force must be a number > 0 and <= 100, got {max_force!r}",
            )
        )
    doc = body.get("doc", "")
    if not isinstance(doc, str):
        out.append(located.problem((*path, "doc"), "doc must be a text"))
    rows = body.get("behaviours")
    entries: list[BehaviourEntry] = []
    if "behaviours" not in body:
        out.append(located.problem(path, f"steering profile '{name}' needs 'behaviours'"))
    elif not isinstance(rows, list) or not rows:
        out.append(located.problem((*path, "behaviours"), "'behaviours' must be a non-empty list"))
    else:
        seen: dict[str, int] = {}
        for i, row in enumerate(rows):
            entry, found = _entry(located, (*path, "behaviours", i), row)
            out.extend(found)
            if entry is None:
                continue
            if entry.type in seen:
                out.append(
                    located.problem(
                        (*path, "behaviours", i, "type"),
                        f"behaviour '{entry.type}' appears twice in profile "
                        f"'{name}' (first as entry {seen[entry.type] + 1})",
                    )
                )
                continue
            seen[entry.type] = i
            entries.append(entry)
    if out:
        return None, out
    return SteeringProfile(name, tuple(entries), str(combiner), float(max_force), doc), []


def _entry(
    located: Located, path: KeyPath, row: Any
) -> tuple[BehaviourEntry | None, list[Problem]]:
    if not isinstance(row, dict):
        return None, [located.problem(path, "a behaviour entry must be a mapping with 'type'")]
    if "type" not in row:
        return None, [located.problem(path, "behaviour entry is missing 'type'")]
    kind = row["type"]
    if kind not in BEHAVIOURS:
        hint = _did_you_mean(str(kind), list(BEHAVIOURS))
        return None, [
            located.problem((*path, "type"), f"unknown steering behaviour {kind!r}{hint}")
        ]
    spec = BEHAVIOURS[kind]
    out: list[Problem] = []
    values: dict[str, float] = {}
    for key, limits in (
        ("weight", (0.0, 1000.0, False)),
        ("accumulator", (0.0, 1.0, True)),
        ("probability", (0.0, 1.0, False)),
    ):
        if key not in row:
            continue
        v = row[key]
        lo, hi, open_lo = limits
        if not within(v, lo, hi, open_lo):  # finite and in range: NaN is in no range
            rng = f"> {lo:g} and <= {hi:g}" if open_lo else f"{lo:g} .. {hi:g}"
            out.append(located.problem((*path, key), f"'{key}' must be {rng}, got {v!r}"))
        else:
            values[key] = float(v)
    params: dict[str, Any] = spec.defaults()
    names = [p.name for p in spec.params]
    for key, value in row.items():
        if key in ENTRY_KEYS or str(key).startswith("x-"):
            continue
        if key not in names:
            hint = _did_you_mean(str(key), names)
            allowed = hint or f" (parameters: {', '.join(names) or 'none'})"
            out.append(
                located.problem(
                    (*path, key), f"unknown parameter '{key}' for '{kind}'{allowed}", key=True
                )
            )
            continue
        try:
            params[key] = spec.param(key).check(value)
        except ParamError as exc:
            out.append(located.problem((*path, key), str(exc)))
    lo_b, hi_b = params.get("band_low"), params.get("band_high")
    if kind == "level" and lo_b is not None and hi_b is not None and lo_b > hi_b:
        out.append(located.problem((*path, "band_low"), "band_low must be <= band_high"))
    if kind == "swarming" and not out and params["m"] <= params["n"]:
        out.append(located.problem(path, "swarming needs m > n (repulsion must win close in)"))
    if out:
        return None, out
    return BehaviourEntry(
        kind,
        values.get("weight", spec.weight),
        values.get("accumulator", spec.accumulator),
        values.get("probability", spec.probability),
        params,
    ), []


def profiles_to_data(profiles: dict[str, SteeringProfile]) -> dict[str, Any]:
    """Plain data for a ``steering:`` section (inverse of :func:`parse_profiles`)."""
    return {name: profile.to_data() for name, profile in profiles.items()}
