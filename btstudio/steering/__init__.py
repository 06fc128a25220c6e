"""Steering behaviours, profiles and combiners, vectorised over all fish (no Qt).

Entry points: :class:`~btstudio.steering.system.SteeringSystem` (forces and stepping),
:data:`~btstudio.steering.catalogue.BEHAVIOURS` (parameters as data for the editor),
:class:`~btstudio.steering.profile.SteeringProfile` and
:func:`~btstudio.steering.profile_file.parse_profiles` (the ``steering:`` file section),
:func:`~btstudio.steering.defaults.default_profiles`.
"""

from typing import TYPE_CHECKING, Any

from btstudio.steering.catalogue import BEHAVIOURS, BehaviourSpec
from btstudio.steering.debug import StepDebug
from btstudio.steering.defaults import default_profiles
from btstudio.steering.profile import COMBINERS, BehaviourEntry, SteeringProfile
from btstudio.steering.profile_file import parse_profiles, profiles_to_data
from btstudio.steering.row_params import RowParams

if TYPE_CHECKING:
    from btstudio.steering.system import SteeringSystem


def __getattr__(name: str) -> Any:
    """``SteeringSystem`` loads on first use: it imports the compiled (numba) kernels,
    which checking a file's ``steering:`` section (``btstudio validate``) never needs."""
    if name == "SteeringSystem":
        from btstudio.steering.system import SteeringSystem

        return SteeringSystem
    raise AttributeError(f"module 'btstudio.steering' has no attribute {name!r}")


__all__ = [
    "BEHAVIOURS",
    "COMBINERS",
    "BehaviourEntry",
    "BehaviourSpec",
    "RowParams",
    "SteeringProfile",
    "SteeringSystem",
    "StepDebug",
    "default_profiles",
    "parse_profiles",
    "profiles_to_data",
]
