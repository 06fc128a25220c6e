"""The steering behaviours, one function per catalogue name (see :data:`IMPLEMENTATIONS`).

Every function has the signature ``fn(ctx, idx, params) -> forces`` where ``idx`` are the
fish to compute for, ``params`` a profile entry or per-fish :class:`RowParams`, and
``forces`` has shape ``(len(idx), 3)`` in newtons.
"""

from __future__ import annotations

from collections.abc import Callable

from btstudio.sim.vecmath import FloatArray, IntArray
from btstudio.steering.behaviours.attitude import balance, level
from btstudio.steering.behaviours.avoidance import obstacle_avoidance
from btstudio.steering.behaviours.containment import containment
from btstudio.steering.behaviours.flocking import alignment, cohesion, separation, swarming
from btstudio.steering.behaviours.targets import evade, flee, pursuit, seek, wander
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.row_params import RowParams

BehaviourFn = Callable[[SteerContext, IntArray, BehaviourEntry | RowParams], FloatArray]

IMPLEMENTATIONS: dict[str, BehaviourFn] = {
    "containment": containment,
    "obstacle_avoidance": obstacle_avoidance,
    "evade": evade,
    "flee": flee,
    "seek": seek,
    "pursuit": pursuit,
    "separation": separation,
    "cohesion": cohesion,
    "alignment": alignment,
    "swarming": swarming,
    "level": level,
    "wander": wander,
    "balance": balance,
}
