"""Territories: rivals are intruders on the home spot; a fight escalates from a
broadside display with spread fins to a feint or chase and ends when the intruder has
left; a feint attack turns away before the minimum distance."""

from __future__ import annotations

import copy

import numpy as np
from scenarios import TREE, build_session, of_species, place

from btstudio.engine.session import Session

HOME = np.array([0.6, 0.02, 0.22])
AWAY = np.array([1.1, 0.02, 0.4])  # the intruder's own home, far off
FIGHT = {"display", "still_there", "feint", "chase", "avoid_fight"}


def _rams(seed: int = 3, animate: bool = False, tree=None, count: int = 2) -> Session:
    trees = None if tree is None else {tree.name: tree}
    s = build_session([("ram_cichlid", count)], seed=seed, animate=animate, trees=trees)
    rams = of_species(s, "ram_cichlid")
    fw = s.fish_world
    fw.partner[rams] = -1
    fw.home[rams] = AWAY
    fw.home[rams[0]] = HOME
    fw.strength[rams] = 0.6
    fw.strength[rams[0]] = 2.0
    fw.needs.hunger[rams] = 0.1
    fw.needs.fatigue[rams] = 0.1
    return s


def _rival_seen(points: list, partners: tuple[int, int] | None = None) -> int:
    """The owner's rival after one step with the three rams at ``points``."""
    s = _rams(count=3)
    rams = of_species(s, "ram_cichlid")
    if partners is not None:
        s.fish_world.partner[list(partners)] = partners[::-1]
    place(s, rams, points)
    s.step()
    return int(s.fish_world.rival[rams[0]])


def test_rivals_are_same_species_intruders_inside_the_territory_only() -> None:
    far = AWAY + [0.0, 0.08, 0.0]
    # another ram right beside the owner, both away from the owner's home: no rival
    assert _rival_seen([[0.2, 0.1, 0.2], [0.24, 0.1, 0.2], far]) == -1
    # on the home spot: the one nearest the home is the rival ...
    inside = [HOME + [-0.05, 0.06, 0.0], HOME + [0.1, 0.08, 0.0], HOME + [0.05, 0.06, 0.0]]
    assert _rival_seen(inside) == 2
    # ... unless it is the partner
    assert _rival_seen(inside, partners=(0, 2)) == 1
    # 0.3 m off the home: outside the 0.28 m territory
    assert _rival_seen([inside[0], HOME + [0.3, 0.06, 0.0], far]) == -1


def _broadside(s: Session, owner: int, intruder: int) -> float:
    f = s.world.fish
    u = f.position[intruder] - f.position[owner]
    u[1] = 0.0
    fwd = f.forward[owner].copy()
    fwd[1] = 0.0
    return abs(float(np.dot(u, fwd) / (np.linalg.norm(u) * np.linalg.norm(fwd))))


def test_a_fight_escalates_from_display_to_attack_and_ends_when_the_intruder_leaves() -> None:
    s = _rams(animate=True)
    owner, intruder = of_species(s, "ram_cichlid")
    fw = s.fish_world
    spot = HOME + [0.08, 0.07, 0.02]
    place(s, [owner, intruder], [HOME + [-0.06, 0.07, 0.0], spot], velocity=[0.0, 0.0, 0.0])
    for _ in range(5):
        s.step()
    done: list[str | None] = []
    fins, facing, levels = [], [], []
    for _ in range(int(6.0 / s.world.dt)):  # the intruder holds its ground in the territory
        place(s, [intruder], [spot], velocity=[0.0, 0.0, 0.0])
        s.step()
        done.append(s.actions()[owner])
        pose = s.pose_of_species(0)
        assert pose is not None
        if done[-1] == "display":
            levels.append(fw.display[owner])
            if fw.display[owner] > 0.8 and done[-int(1.0 / s.world.dt) :] == ["display"] * int(
                1.0 / s.world.dt
            ):  # displaying for a second: on its circle
                fins.append(float(pose.fins.pectoral_left[0]))
                facing.append(_broadside(s, owner, intruder))
        if {"feint", "chase"} & set(done):
            break
    first = [a for a in done if a in FIGHT]
    assert first[0] == "display"  # display first ...
    assert {"feint", "chase"} & set(done)  # ... then, the intruder staying, an attack
    assert done.index("display") < min(done.index(a) for a in ("feint", "chase") if a in done)
    assert fw.counters["displays"][owner] >= 1
    assert max(levels) > 0.9
    assert np.degrees(np.median(fins)) > 60.0  # pectorals held wide open (swimming: 15-50)
    assert np.median(facing) < 0.5  # flank turned to the intruder (within 60 deg of broadside)
    # the intruder leaves the territory: the fight de-escalates at once
    place(s, [intruder], [AWAY + [0.0, 0.08, 0.0]], velocity=[0.0, 0.0, 0.0])
    after = []
    for _ in range(int(3.0 / s.world.dt)):
        place(s, [intruder], [AWAY + [0.0, 0.08, 0.0]], velocity=[0.0, 0.0, 0.0])
        s.step()
        after.append(s.actions()[owner])
    assert not set(after[int(0.6 / s.world.dt) :]) & FIGHT
    assert fw.display[owner] < 0.05 and not fw.chasing[owner]


def _feints_only() -> object:
    tree = copy.deepcopy(TREE)
    for node in tree.nodes():
        if node.id == "attack_kind":
            node.params["weights"] = [1.0, 0.0]
    return tree


def test_a_feint_attack_never_comes_closer_than_its_minimum_distance() -> None:
    s = _rams(seed=11, tree=_feints_only(), count=3)
    owner, *others = of_species(s, "ram_cichlid")
    fw, f = s.fish_world, s.world.fish
    fw.home[others] = HOME  # everybody defends the same spot: feints in all directions
    fw.strength[others] = [1.5, 1.0]
    rams = [owner, *others]
    rng = np.random.default_rng(5)
    closest, ticks = np.inf, 0
    for _ in range(int(120.0 / s.world.dt)):
        fw.needs.fatigue[rams] = 0.1  # fit to fight all along
        if all(a != "feint" for a in s.actions()) and rng.uniform() < 0.05:
            mover = others[int(rng.integers(2))]
            if np.linalg.norm(f.position[owner] - f.position[mover]) > 0.15:
                # back into the territory, heading for the owner at cruise speed
                p = HOME + [
                    rng.uniform(-0.2, 0.2),
                    rng.uniform(0.04, 0.15),
                    rng.uniform(-0.15, 0.15),
                ]
                place(s, [mover], [np.clip(p, 0.05, s.world.tank.size - 0.05)])
                v = f.position[owner] - f.position[mover]
                place(s, [mover], [f.position[mover]], velocity=0.12 * v / np.linalg.norm(v))
        s.step()
        acts = s.actions()
        for fish in rams:
            if acts[fish] == "feint" and fw.rival[fish] >= 0:
                ticks += 1
                d = np.linalg.norm(f.position[fish] - f.position[fw.rival[fish]])
                closest = min(closest, float(d))
    assert int(fw.counters["feints"][rams].sum()) >= 10 and ticks >= 100
    assert closest >= 0.06  # FeintAttack's min_distance (centre to centre)
