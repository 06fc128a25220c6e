"""Locomotion: spring/mass BCF spine, curve bender, their blend, and MPF fins.

Entry point: :class:`Locomotion` (one for a whole population, any mix of species,
animated by one compiled numba kernel per frame) with ``update(pos, vel, fwd, dt)``
returning a :class:`Pose` (arrays of shape (fish, segments, 3)); species parameters
come from :class:`SpineParams` and :class:`FinParams` (``from_mapping`` /
``to_mapping`` for the ``spine:`` / ``fins:`` sections of species files).
"""

from btstudio.anim.fins import FinAngles, FinParams
from btstudio.anim.locomotion import FishBlock, Locomotion, LocomotionDebug, Pose
from btstudio.anim.spine_params import MODES, SpineParams, default_bones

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
