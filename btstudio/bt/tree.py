"""The shared, immutable runtime tree built from tree data and the registry.

``Tree.build(root, registry)`` accepts any object with ``id, type, name, params,
children`` (:class:`NodeLike`; ``btstudio.doc.tree_data.NodeData`` is one). Parameters
go through ``spec.check_params`` (defaults merged, values normalised); nodes keep their
ids. The spec's ``factory`` is either a :class:`~btstudio.bt.node.Node` subclass
(composites, decorators) or a :class:`~btstudio.bt.leaves.Leaf` subclass. With
``world_free_only`` every node type whose spec lacks ``extra["world_free"]`` (all but the
built-ins and Mock-like leaves) is replaced by a leaf that returns FAILED, its subtree
unused (what ``btstudio trace`` runs).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from btstudio.bt.compiled import Program
from btstudio.bt.leaves import Leaf, LeafNode, Unavailable
from btstudio.bt.node import Node
from btstudio.bt.quiet import QuietFn, compile_quiet
from btstudio.registry import Registry


class NodeLike(Protocol):
    """What the builder reads from a node of tree data (read-only)."""

    @property
    def id(self) -> str: ...

    @property
    def type(self) -> str: ...

    @property
    def name(self) -> str | None: ...

    @property
    def params(self) -> Mapping[str, Any]: ...

    @property
    def children(self) -> Sequence[Any]: ...


@dataclass(frozen=True)
class BuildProblem:
    """Why a node could not be built."""

    node_id: str
    message: str

    def __str__(self) -> str:
        return f"node '{self.node_id}': {self.message}"


class BuildError(ValueError):
    """The tree data does not describe a runnable tree; ``problems`` says where."""

    def __init__(self, problems: list[BuildProblem]) -> None:
        self.problems = problems
        super().__init__("; ".join(str(p) for p in problems))


class Tree:
    """Nodes in preorder (``nodes[i].index == i``), looked up by id; shared by agents."""

    def __init__(self, root: Node) -> None:
        self.root = root
        self.nodes: list[Node] = root.walk()
        self.by_id: dict[str, Node] = {}
        for i, node in enumerate(self.nodes):
            if node.id in self.by_id:
                raise BuildError([BuildProblem(node.id, "duplicate node id")])
            node.index = i
            self.by_id[node.id] = node
            for child in node.children:
                child.parent = node
        self._quiet: QuietFn | None = None
        self._program: Program | None = None

    def quiet_tick(self) -> QuietFn:
        """The root's quiet tick (:mod:`btstudio.bt.quiet`), compiled at the first call."""
        if self._quiet is None:
            self._quiet = compile_quiet(self.root)
        return self._quiet

    def program(self) -> Program:
        """The tables of the compiled tick (:mod:`btstudio.bt.compiled`), built at the
        first call."""
        if self._program is None:
            self._program = Program(self.nodes)
        return self._program

    def __len__(self) -> int:
        return len(self.nodes)

    def node(self, node_id: str) -> Node:
        """The node with ``node_id`` (``KeyError`` if none)."""
        return self.by_id[node_id]

    @property
    def ids(self) -> list[str]:
        return [n.id for n in self.nodes]

    @classmethod
    def build(cls, root: NodeLike, registry: Registry, *, world_free_only: bool = False) -> Tree:
        """Build the runtime tree; raises :class:`BuildError` listing every problem."""
        problems: list[BuildProblem] = []
        node = _build_node(root, registry, world_free_only, problems, depth=0)
        if problems or node is None:
            raise BuildError(problems)
        return cls(node)


MAX_DEPTH = 200


def _build_node(
    data: NodeLike,
    registry: Registry,
    world_free_only: bool,
    problems: list[BuildProblem],
    depth: int,
) -> Node | None:
    if depth > MAX_DEPTH:
        problems.append(BuildProblem(data.id, f"the tree is nested deeper than {MAX_DEPTH}"))
        return None
    if data.type not in registry:
        hint = registry.suggest(data.type)
        more = f" (did you mean '{hint}'?)" if hint else ""
        problems.append(BuildProblem(data.id, f"unknown node type '{data.type}'{more}"))
        return None
    spec = registry.get(data.type)
    arity = spec.extra.get("runtime_arity", spec.children)  # SubTree: a leaf in the file only
    if not arity.accepts(len(data.children)):
        problems.append(
            BuildProblem(
                data.id,
                f"{spec.type_name} takes {arity.describe()}, got {len(data.children)}",
            )
        )
        return None
    params, param_problems = spec.check_params(dict(data.params or {}), len(data.children))
    problems.extend(BuildProblem(data.id, msg) for _, msg in param_problems)
    children = [
        _build_node(c, registry, world_free_only, problems, depth + 1) for c in data.children
    ]
    if param_problems or any(c is None for c in children):
        return None
    factory = spec.factory
    name = data.name
    if world_free_only and not spec.extra.get("world_free", False):
        return LeafNode(data.id, data.type, Unavailable(params), name)  # its subtree: unused
    if spec.kind.is_leaf and isinstance(factory, type) and issubclass(factory, Leaf):
        return LeafNode(data.id, data.type, factory(params), name)
    if isinstance(factory, type) and issubclass(factory, Node):
        return factory(data.id, data.type, params, tuple(c for c in children if c), name)
    problems.append(BuildProblem(data.id, f"node type '{data.type}' has no runtime"))
    return None
