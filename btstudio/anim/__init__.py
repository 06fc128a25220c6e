"""Locomotion: spring/mass BCF spine, curve bender, their blend, and MPF fins.

Entry point: :class:`Locomotion` (one for a whole population, any mix of species,
animated by one compiled numba kernel per frame) with ``update(pos, vel, fwd, dt)``
returning a :class:`Pose` (arrays of shape (fish, segments, 3)); species parameters
come from :class:`SpineParams` and :class:`FinParams` (``from_mapping`` /
``to_mapping`` for the ``spine:`` / ``fins:`` sections of species files).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from btstudio.anim.fins import FinAngles, FinParams
from btstudio.anim.spine_params import MODES, SpineParams, default_bones

if TYPE_CHECKING:
    from btstudio.anim.locomotion import FishBlock, Locomotion, LocomotionDebug, Pose

_LOCOMOTION = ("FishBlock", "Locomotion", "LocomotionDebug", "Pose")


def __getattr__(name: str) -> Any:
    """The locomotion classes load on first use: they import numba (compiled kernels),
    which reading a species file (``btstudio validate``) never needs."""
    if name in _LOCOMOTION:
        from btstudio.anim import locomotion

        return getattr(locomotion, name)
    raise AttributeError(f"module 'btstudio.anim' has no attribute {name!r}")


__all__ = [
    "MODES",
    "FinAngles",
    "FinParams",
    "FishBlock",
    "Locomotion",
    "LocomotionDebug",
    "Pose",
    "SpineParams",
    "default_bones",
]
