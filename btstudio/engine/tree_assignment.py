"""Which fish run which tree, changed while the session runs ("Run on" in the studio).

By default every fish runs its species' tree (the species file's ``tree:``). The studio
lets a designer run the tree they are editing on chosen species or single fish instead:
:func:`assign_tree` makes ``data`` (by its name) the tree of ``fish`` from the next step
on; :func:`release_tree` gives a tree's fish back to their species' own trees.

Slots are changed in place, per fish:

* a fish that leaves a tree is aborted there first (its stop hooks run, so a resting
  fish stops resting), then removed from that tree's agents;
* a fish that joins a tree starts it fresh; the fish that stay keep their state;
* a tree left without fish stops ticking (its slot is removed, its data is kept so the
  fish can be given back to it); a tree that had no slot gets one.

A debugger attached to the session follows: it re-attaches to changed slots (stop points
of nodes that still exist are kept), attaches to new ones and detaches from removed ones.
While it is paused inside a step, the change waits for the end of that step.
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from btstudio.doc.tree_data import TreeData
from btstudio.engine.tree_slot import TreeSlot

if TYPE_CHECKING:
    from btstudio.engine.session import Session

_LIBRARY: weakref.WeakKeyDictionary[Session, dict[str, TreeData]] = weakref.WeakKeyDictionary()


def library(session: Session) -> dict[str, TreeData]:
    """Every tree the session has run, by name (the data of removed slots included)."""
    known = _LIBRARY.setdefault(session, {})
    for name, slot in session.trees.items():
        known[name] = slot.data
    return known


def species_fish(session: Session, species: Iterable[str]) -> np.ndarray:
    """World indices of every fish of the named species (KeyError for an unknown one)."""
    names = session.world.species_names()
    wanted = []
    for name in species:
        if name not in names:
            raise KeyError(f"no species '{name}' in this aquarium ({', '.join(names)})")
        wanted.append(names.index(name))
    return np.flatnonzero(np.isin(session.world.fish.species, wanted))


def owners(session: Session) -> list[str]:
    """The tree each fish runs now, by world index."""
    out = [""] * session.world.fish.n
    for name, slot in session.trees.items():
        for f in slot.fish.tolist():
            out[f] = name
    return out


def default_tree_of(session: Session, fish: int) -> str:
    """The tree the fish's species names (what it runs without an assignment)."""
    return session.tree_of_species[int(session.world.fish.species[fish])]


def assign_tree(
    session: Session, data: TreeData, fish: Iterable[int] = (), species: Iterable[str] = ()
) -> dict[str, list[int]]:
    """Run ``data`` on ``fish`` and on every fish of ``species`` from now on.

    Fish that ran ``data``'s tree before and are not chosen go back to their species'
    tree (they keep it when that is this very tree). The running copy of the tree is
    replaced by ``data`` (state kept by node id, as a hot reload). Returns the fish of
    every running tree afterwards.
    """
    chosen = {int(f) for f in fish} | set(species_fish(session, species).tolist())
    n = session.world.fish.n
    bad = sorted(f for f in chosen if not 0 <= f < n)
    if bad:
        raise IndexError(f"no fish {bad[0]} (the aquarium has {n})")
    if session.debugger is not None and session.debugger.in_step:
        session.debugger.after_step(lambda: assign_tree(session, data, sorted(chosen)))
        return fish_by_tree(session)
    known = library(session)
    known[data.name] = data.clone()
    wanted = owners(session)
    for f in range(n):
        if f in chosen:
            wanted[f] = data.name
        elif wanted[f] == data.name:
            wanted[f] = default_tree_of(session, f)
    _apply(session, wanted)
    slot = session.trees.get(data.name)
    if slot is not None and slot.data != data:
        session.reload_tree(data)
    return fish_by_tree(session)


def release_tree(session: Session, name: str) -> dict[str, list[int]]:
    """Give the fish running ``name`` back to their species' trees."""
    if session.debugger is not None and session.debugger.in_step:
        session.debugger.after_step(lambda: release_tree(session, name))
        return fish_by_tree(session)
    wanted = owners(session)
    for f, tree in enumerate(wanted):
        if tree == name:
            wanted[f] = default_tree_of(session, f)
    _apply(session, wanted)
    return fish_by_tree(session)


def fish_by_tree(session: Session) -> dict[str, list[int]]:
    return {name: slot.fish.tolist() for name, slot in session.trees.items()}


def _apply(session: Session, wanted: list[str]) -> None:
    known = library(session)
    names = list(dict.fromkeys([*session.trees, *wanted]))
    for name in names:
        fish = np.asarray([f for f, t in enumerate(wanted) if t == name], dtype=np.int64)
        slot = session.trees.get(name)
        if slot is None:
            if fish.size:
                _add_slot(session, known[name], fish)
        elif not fish.size:
            _remove_slot(session, name)
        elif set(slot.fish.tolist()) != set(fish.tolist()):
            _resize(slot, fish)
            session.stats.tree_changed(slot)
            if session.debugger is not None:
                session.debugger.after_reload(slot)


def _resize(slot: TreeSlot, fish: np.ndarray) -> None:
    """Give ``slot`` exactly ``fish``: leavers aborted and removed, joiners fresh."""
    old = slot.fish.tolist()
    keep = set(fish.tolist())
    leaving = [a for a, f in enumerate(old) if f not in keep]
    if leaving:
        slot.runner.reset_agents(leaving, stop_hooks=True)
        slot.runner.remove_agents(leaving)
    before = set(old)
    staying = [f for f in old if f in keep]
    joining = [f for f in fish.tolist() if f not in before]
    if joining:
        slot.runner.add_agents(len(joining), uids=joining)
    slot.fish = np.asarray(staying + joining, dtype=np.int64)
    slot.runner.ctx.world = slot.world.tree_view(slot.fish, slot.profile_ids)


def _add_slot(session: Session, data: TreeData, fish: np.ndarray) -> None:
    slot = TreeSlot(
        data,
        session.registry,
        fish,
        session.fish_world,
        session.steering,
        session.seed,
        time=session.time,
    )
    session.trees[data.name] = slot
    session.stats.tree_changed(slot)
    if session.debugger is not None:
        session.debugger.slot_added(slot)  # a new slot: no stop points yet


def _remove_slot(session: Session, name: str) -> None:
    slot = session.trees.pop(name)
    slot.runner.reset_agents(np.arange(len(slot.fish)), stop_hooks=True)
    if session.debugger is not None:
        session.debugger.slot_removed(name)
