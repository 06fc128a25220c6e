"""Locomotion: spring/mass BCF spine, curve bender, their blend, and MPF fins.

Numpy only, vectorised over fish and segments (arrays of shape (fish, segments, 3)).
Entry point: :class:`Locomotion` (one per species) with ``update(pos, vel, fwd, dt)``
returning a :class:`Pose`; species parameters come from :class:`SpineParams` and
:class:`FinParams` (``from_mapping`` / ``to_mapping`` for the ``spine:`` / ``fins:``
sections of species files).
"""

from btstudio.anim.fins import FinAngles, FinParams
from btstudio.anim.locomotion import Locomotion, LocomotionDebug, Pose
from btstudio.anim.spine_params import MODES, SpineParams, default_bones

__all__ = [
    "MODES",
    "FinAngles",
    "FinParams",
    "Locomotion",
    "LocomotionDebug",
    "Pose",
    "SpineParams",
    "default_bones",
]
