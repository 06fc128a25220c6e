"""Node-type specifications: the one manifest per node type that the runtime, the
validator, the editor palette and the inspector all read.

A :class:`Registry` is an ordinary object (one per session, never a module global);
packages contribute node types with ``register_*(registry)`` functions.
"""

from btstudio.registry.params import REQUIRED, ParamError, ParamSpec, ParamType
from btstudio.registry.registry import Registry, UnknownNodeType
from btstudio.registry.spec import Arity, NodeKind, NodeSpec

__all__ = [
    "REQUIRED",
    "Arity",
    "NodeKind",
    "NodeSpec",
    "ParamError",
    "ParamSpec",
    "ParamType",
    "Registry",
    "UnknownNodeType",
]
