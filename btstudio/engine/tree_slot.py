"""One shared tree in a session: its document, runtime tree, runner and fish.

A :class:`TreeSlot` is built from a tree file's :class:`~btstudio.doc.tree_data.TreeData`
for the fish that run it (all fish of the species that name this tree). Its steering
profiles are registered in the session's steering system under ``"<tree>/<profile>"``
so that two trees may both define ``flee`` differently; the tree's leaves name profiles
without the prefix and the slot's :class:`~btstudio.fish.fish_world.TreeView` maps them.

Hot reload (:meth:`TreeSlot.reload`): the edited tree is built afresh and each agent's
state is carried over node by node, matched by node id. A node counts as *kept* when a
node with its id exists in the new tree with the same type and the same child ids; an
agent that was RUNNING in a node that vanished or changed is aborted in the old tree
(its stop hooks run, so e.g. a resting fish stops resting) and starts the new tree
fresh; every other agent keeps its state of every kept node.

``SubTree`` nodes (FORMATS.md §2.1) are resolved here, against the tree's ``source``
file and :attr:`TreeSlot.overrides` (edited, maybe unsaved, included files): the
runtime tree is the expanded one, so state is kept by prefixed id. :attr:`includes`
lists every file the tree includes; :meth:`reload_included` swaps in an edited one.
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

import numpy as np

from btstudio.bt import Tree, TreeRunner
from btstudio.bt.node import Node
from btstudio.doc.subtree import file_key, resolve_tree
from btstudio.doc.tree_data import TreeData
from btstudio.fish.fish_world import FishWorld
from btstudio.registry import Registry
from btstudio.steering.profile import SteeringProfile
from btstudio.steering.profile_file import parse_profiles
from btstudio.steering.system import SteeringSystem
from btstudio.yamlio import LoadError, Located


def tree_profiles(data: TreeData) -> dict[str, SteeringProfile]:
    """The steering profiles of a tree's ``steering:`` section (ValueError if invalid)."""
    if not data.steering:
        return {}
    located = Located({"steering": data.steering}, f"<tree {data.name}>", {(): (1, 1)})
    profiles, problems = parse_profiles(located, ("steering",))
    if problems:
        raise LoadError(problems)
    return profiles


def _signature(node: Node) -> tuple[str, tuple[str, ...]]:
    return node.type_name, tuple(c.id for c in node.children)


class TreeSlot:
    """A runtime tree shared by the fish ``fish`` (world indices, one agent each)."""

    def __init__(
        self,
        data: TreeData,
        registry: Registry,
        fish: np.ndarray,
        world: FishWorld,
        steering: SteeringSystem,
        seed: int,
        time: float = 0.0,
    ) -> None:
        self.registry = registry
        self.fish = np.asarray(fish, dtype=np.int64)
        self.world = world
        self.steering = steering
        self.seed = seed
        self.data = data.clone()
        self.overrides: dict[str, TreeData] = {}
        self.includes: tuple[str, ...] = ()
        expanded = self._expand(self.data)
        self.tree = Tree.build(expanded.root, registry)
        self.profile_ids = self._install_profiles(expanded)
        self.runner = TreeRunner(
            self.tree,
            len(self.fish),
            seed=seed,
            world=world.tree_view(self.fish, self.profile_ids),
            uids=self.fish.tolist(),
        )
        self.runner.time = time

    @property
    def name(self) -> str:
        return self.data.name

    def runtime_data(self) -> TreeData:
        """The tree this slot runs, with every SubTree resolved (ids prefixed)."""
        return resolve_tree(self.data, self.registry, self.overrides).raise_problems()

    def _expand(self, data: TreeData) -> TreeData:
        """The run-time tree of ``data`` (LoadError if a SubTree reference is broken)."""
        resolved = resolve_tree(data, self.registry, self.overrides)
        expanded = resolved.raise_problems()
        self.includes = resolved.files
        return expanded

    def uses(self, path: str | os.PathLike[str]) -> bool:
        """Whether this tree includes the tree file ``path`` (at any depth)."""
        return file_key(path) in self.includes

    def reload_included(self, path: str | os.PathLike[str], data: TreeData) -> list[str]:
        """Swap in an edited included file ``path`` (see :meth:`reload`)."""
        previous = self.overrides.get(file_key(path))
        self.overrides[file_key(path)] = data.clone()
        try:
            return self.reload(self.data)
        except Exception:
            if previous is None:
                del self.overrides[file_key(path)]
            else:
                self.overrides[file_key(path)] = previous
            raise

    def _install_profiles(self, data: TreeData) -> dict[str, int]:
        profiles = tree_profiles(data)
        if not profiles:
            return {name: i for i, name in enumerate(self.steering.names())}
        prefixed = [dataclasses.replace(p, name=f"{data.name}/{n}") for n, p in profiles.items()]
        self.steering.set_profiles(prefixed)
        ids = {name: i for i, name in enumerate(self.steering.names())}  # built-ins too
        ids.update({n: self.steering.index_of(f"{data.name}/{n}") for n in profiles})
        return ids

    def branch_nodes(self) -> list[Node]:
        """The root's children: the top-level branches the sim report counts (a root
        without children, e.g. a single leaf, is its own one branch)."""
        return list(self.tree.root.children) or [self.tree.root]

    def tick(self, dt: float) -> Any:
        """Tick the tree once for all its fish; returns the runner's summary."""
        return self.runner.tick(dt)

    def reload(self, data: TreeData) -> list[str]:
        """Swap in an edited tree (see the module docstring); returns ids of vanished nodes.
        A tree without a ``source`` (e.g. parsed from a recorded text) keeps the slot's file,
        so its SubTree paths resolve where they did."""
        if data.source is None and self.data.source is not None:
            data = dataclasses.replace(data, source=self.data.source)
        includes = self.includes
        try:
            expanded = self._expand(data)
        except LoadError:
            self.includes = includes
            raise
        new_tree = Tree.build(expanded.root, self.registry)
        profile_ids = self._install_profiles(expanded)
        old_tree, old_state = self.tree, self.runner.state
        kept: dict[int, int] = {}
        for node in old_tree.nodes:
            other = new_tree.by_id.get(node.id)
            if other is not None and _signature(other) == _signature(node):
                kept[node.index] = other.index
        changed_rows = [i for i in range(len(old_tree.nodes)) if i not in kept]
        broken = (
            np.flatnonzero(old_state.running[changed_rows].any(axis=0))
            if changed_rows
            else np.zeros(0, dtype=np.intp)
        )
        if broken.size:
            self.runner.reset_agents(broken, stop_hooks=True)
        runner = TreeRunner(
            new_tree,
            len(self.fish),
            seed=self.seed,
            world=self.world.tree_view(self.fish, profile_ids),
            uids=old_state.uids.tolist(),
        )
        runner.time, runner.tick_count = self.runner.time, self.runner.tick_count
        state = runner.state
        state.ticks[:] = old_state.ticks
        for old_row, new_row in kept.items():
            state.running[new_row] = old_state.running[old_row]
            old_fields = old_state.fields[old_row]
            for name, values in state.fields[new_row].items():
                if name in old_fields and old_fields[name].dtype == values.dtype:
                    values[:] = old_fields[name]
        if broken.size:
            state.reset(broken)
        vanished = [n.id for n in old_tree.nodes if n.id not in new_tree.by_id]
        self.tree, self.runner, self.data, self.profile_ids = (
            new_tree,
            runner,
            data.clone(),
            profile_ids,
        )
        return vanished
