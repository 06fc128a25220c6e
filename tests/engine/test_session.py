"""The engine session: leaf errors stay with their fish, hot reload by node id, user
events recorded and replayed, determinism, the view's accessors."""

from __future__ import annotations

import numpy as np
from scenarios import REGISTRY, SPECIES, TREE, build_session

from btstudio.bt import Leaf, leaf_spec, register_leaf
from btstudio.bt.status import SUCCESS
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.engine.node_types import make_registry
from btstudio.registry import NodeKind


@leaf_spec("ExplodeForFishTwo", NodeKind.ACTION, "Test", "raises for fish 2")
class ExplodeForFishTwo(Leaf):
    def update(self, ctx, agents):
        fish = ctx.world.fish[agents]
        if np.any(fish == 2):
            raise RuntimeError("boom")
        return np.full(len(agents), SUCCESS)


def _error_tree() -> TreeData:
    tree = TREE.clone()
    wander = tree.find("wander")
    assert wander is not None
    guard = NodeData("explode", "ExplodeForFishTwo")
    at = [c.id for c in wander.children].index("roam")
    seq = NodeData("guarded_wander", "Sequence", children=[guard, *wander.children[at:]])
    wander.children[at] = seq
    return tree


def test_a_leaf_that_raises_returns_error_for_that_fish_only_and_the_sim_goes_on() -> None:
    registry = make_registry()
    register_leaf(registry, ExplodeForFishTwo)
    tree = _error_tree()
    s = build_session([("dwarf_gourami", 5)], trees={tree.name: tree}, registry=registry)
    start = s.world.fish.position.copy()
    for _ in range(40):
        s.step()
    assert s.errors, "the exception was recorded"
    assert {e.agent for _, e in s.errors} == {2}
    assert all("boom" in e.message and e.node_id == "explode" for _, e in s.errors)
    slot = s.trees[tree.name]
    assert slot.runner.drain_errors() == []  # the session drained them each step
    summary = slot.runner.last_summary
    root = summary.node_status[0]
    assert root[2] == 4  # ERROR
    assert all(root[i] != 4 for i in (0, 1, 3, 4))
    assert np.all(np.linalg.norm(s.world.fish.position - start, axis=1) > 0.0)
    assert np.isfinite(s.world.fish.position).all()


def test_hot_reload_keeps_state_by_node_id_and_resets_agents_of_vanished_nodes() -> None:
    s = build_session([("neon_tetra", 6), ("bristlenose_pleco", 2)], hour=12.0)
    for _ in range(60):
        s.step()
    actions = s.actions()
    travelling = [i for i, a in enumerate(actions) if a == "go_to_rest_place"]
    others = [i for i, a in enumerate(actions) if a not in ("go_to_rest_place",)]
    assert travelling and others
    old = s.trees[TREE.name]
    old_running = {n.id: old.runner.state.running[n.index].copy() for n in old.tree.nodes}
    old_fields = {
        n.id: {k: v.copy() for k, v in old.runner.state.fields[n.index].items()}
        for n in old.tree.nodes
    }
    edited = old.data.clone()
    rest = edited.find("rest")
    assert rest is not None
    rest.children = [rest.children[0], rest.children[2]]  # drop go_to_rest_place
    edited.find("swim_in_school").params["max_duration"] = 30.0
    vanished = s.reload_tree(edited)
    assert vanished == ["go_to_rest_place"]
    slot = s.trees[TREE.name]
    state = slot.runner.state
    assert not state.running[:, travelling].any()  # its node vanished: agent starts afresh
    for node in slot.tree.nodes:
        if node.id in ("rest",):
            continue  # changed children: its running agents were reset
        assert np.array_equal(state.running[node.index][others], old_running[node.id][others]), (
            node.id
        )
        for key, values in state.fields[node.index].items():
            assert np.array_equal(values[others], old_fields[node.id][key][others]), node.id
    assert slot.tree.node("swim_in_school").leaf.params["max_duration"] == 30.0
    s.step()
    assert all(s.actions()[i] == "rest_levelled" for i in travelling)


def test_user_events_are_recorded_with_their_tick_and_replay_identically() -> None:
    s = build_session([("neon_tetra", 6), ("ram_cichlid", 2)], seed=9)
    for _ in range(10):
        s.step()
    s.drop_food([0.6, 0.45, 0.2], count=4)
    for _ in range(10):
        s.step()
    s.tap_glass([0.3, 0.3, 0.45], strength=1.2)
    for _ in range(30):
        s.step()
    assert [(e.tick, e.type) for e in s.events] == [(10, "drop_food"), (20, "tap")]
    replay = build_session([("neon_tetra", 6), ("ram_cichlid", 2)], seed=9, events=s.events)
    for _ in range(50):
        replay.step()
    assert np.array_equal(replay.world.fish.position, s.world.fish.position)
    assert np.array_equal(replay.fish_world.needs.stress, s.fish_world.needs.stress)
    assert replay.actions() == s.actions()


def test_the_view_reads_actions_needs_and_poses() -> None:
    s = build_session([("neon_tetra", 4), ("kuhli_loach", 2)], animate=True)
    s.step(debug=True)
    assert s.last_debug is not None and s.last_debug.combined.shape == (6, 3)
    assert len(s.actions()) == 6 and all(isinstance(a, str) for a in s.actions())
    needs = s.needs_of(0)
    assert set(needs) == {"hunger", "stress", "fatigue"}
    pose = s.pose_of_species(0)
    segments = SPECIES["neon_tetra"].spine.segments
    assert pose is not None and pose.joints.shape == (4, segments + 1, 3)
    assert REGISTRY.get("Flee").category == "Fish/Actions"


def test_actions_switch_the_steering_profile_on_start_not_every_tick() -> None:
    s = build_session([("dwarf_gourami", 3)], seed=2)
    s.step()
    slot = s.trees[TREE.name]
    action = s.actions()[0]
    profile = s.world.intents.profile[0]
    assert s.steering.names()[profile] == f"{TREE.name}/" + slot.tree.node(action).params["profile"]
    s.world.intents.profile[0] = 0  # someone else (the studio) changed it mid-action
    s.step()
    assert s.actions()[0] == action  # still the same running action ...
    assert s.world.intents.profile[0] == 0  # ... which did not switch the profile again


def test_animation_on_or_off_gives_the_same_simulation() -> None:
    runs = []
    for animate in (False, True):
        s = build_session([("neon_tetra", 5), ("kuhli_loach", 2)], seed=12, animate=animate)
        for _ in range(30):
            s.step()
        runs.append(s.world.fish.position.copy())
    assert np.array_equal(runs[0], runs[1])
