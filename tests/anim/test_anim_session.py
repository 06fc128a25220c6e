"""The engine animates every species in one pass, with the poses the per-species
numpy reference gives (same spawned generator, same draws, same order)."""

from __future__ import annotations

import numpy as np
from scenarios import build_session

from btstudio.anim.reference import ReferenceLocomotion

POPULATION = [("neon_tetra", 4), ("kuhli_loach", 2), ("dwarf_gourami", 3), ("ram_cichlid", 1)]


def test_session_poses_equal_per_species_reference_locomotion() -> None:
    s = build_session(POPULATION, seed=5, animate=True)
    twin = build_session(POPULATION, seed=5, animate=False)  # the same simulation
    rng = twin.world.rng.spawn(1)[0]  # the child the animated session drew from
    f = twin.world.fish
    refs = []
    for sp_index, sp in enumerate(twin.species):
        rows = np.flatnonzero(f.species == sp_index)
        refs.append(
            (
                rows,
                ReferenceLocomotion(
                    sp.spine, sp.fins, rng, f.body_length[rows], twin.snouts(rows), f.forward[rows]
                ),
            )
        )
    assert s.animation is not None and s.animation.segments == 10
    for _ in range(120):
        s.step()
        twin.step()
        np.testing.assert_array_equal(s.world.fish.position, twin.world.fish.position)
        for sp_index, (rows, ref) in enumerate(refs):
            pose = s.pose_of_species(sp_index)
            if not rows.size:
                assert pose is None
                continue
            want = ref.update(twin.snouts(rows), f.velocity[rows], f.forward[rows], twin.world.dt)
            assert pose is not None and pose.joints.shape == want.joints.shape
            np.testing.assert_allclose(pose.joints, want.joints, rtol=0, atol=1e-9)
            np.testing.assert_allclose(pose.side, want.side, rtol=0, atol=1e-9)
            np.testing.assert_allclose(pose.fins.caudal, want.fins.caudal, rtol=0, atol=1e-9)
    local = 1
    debug = s.locomotion[1].debug(local)
    np.testing.assert_allclose(debug.path, refs[1][1].debug(local).path, atol=1e-9)
