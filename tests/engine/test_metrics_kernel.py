"""The compiled run metrics equal their numpy formulation bit for bit (the oracle below
is the per-tick sampling as it was written in numpy)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from btstudio.bt.runner import TickSummary
from btstudio.engine.run_metrics import Metrics
from btstudio.engine.session import Session
from btstudio.sim.radar import Radar, padded
from btstudio.sim.world import World


class NumpyMetrics(Metrics):
    """The oracle: one tick of the metrics in numpy (what Metrics.sample compiles)."""

    def __init__(self, world: World, nnd_every: int) -> None:
        super().__init__(world, nnd_every)
        self.oracle_radar = Radar()

    def sample(self) -> None:
        w = self.world
        f = w.fish
        n = f.n
        self.ticks += 1
        finite = np.isfinite(f.position).all(axis=1) & np.isfinite(f.velocity).all(axis=1)
        self.nan += int(n - finite.sum())
        pos = np.where(finite[:, None], f.position, w.tank.centre)
        size = w.tank.size
        r = f.radius[:, None]
        self.outside += int(np.any((pos - r < 0.0) | (pos + r > size), axis=1).sum())
        obstacles = w.obstacles
        cand, _ = self.oracle_radar.obstacles_near(pos, obstacles, float(f.radius.max()))
        centres = padded(obstacles.centres, 1e9)[cand]
        radii = padded(obstacles.radii, 0.0)[cand]
        d = np.linalg.norm(centres - pos[:, None, :], axis=2)
        self.penetrations += int(np.any(d < radii + f.radius[:, None], axis=1).sum())
        half = w.tank.centre[None, :] - f.radius[:, None]
        depth = np.abs(pos - w.tank.centre) - (half - 0.5 * f.body_length[:, None])
        corner = (depth[:, 0] > 0.0) & (depth[:, 2] > 0.0)
        self.streak = np.where(corner, self.streak + 1, 0)
        self.longest = max(self.longest, int(self.streak.max()))
        y = pos[:, 1] / w.tank.height
        inside = (y >= f.band_low) & (y <= f.band_high)
        speed = np.linalg.norm(f.velocity, axis=1)
        with np.errstate(invalid="ignore"):  # the infinite velocity of the edge cases
            unit = f.velocity / np.maximum(speed, 1e-12)[:, None]
        for k in range(len(w.species)):
            mask = (f.species == k) & finite
            count = int(mask.sum())
            if count == 0:
                continue
            self.band_in[k] += float(inside[mask].sum())
            self.band_n[k] += count
            self.pol_sum[k] += float(np.linalg.norm(unit[mask].sum(axis=0))) / count
            self.pol_n[k] += 1
            if count > 1 and (self.ticks - 1) % self.nnd_every == 0:
                sub = pos[mask]
                dist, _ = cKDTree(sub).query(sub, k=2)
                self.nnd_sum[k] += float(dist[:, 1].mean()) / w.species[k].body_length
                self.nnd_n[k] += 1


def _state(m: Metrics) -> tuple[object, ...]:
    return (
        m.nan,
        m.outside,
        m.penetrations,
        m.longest,
        m.streak.tolist(),
        *(a.tobytes() for a in (m.pol_sum, m.pol_n, m.nnd_sum, m.nnd_n, m.band_in, m.band_n)),
    )


def test_compiled_metrics_equal_numpy_through_a_run_with_edge_cases() -> None:
    session = Session.from_files(seed=4, fish_count=60, animate=False)
    ours, oracle = Metrics(session.world, 3), NumpyMetrics(session.world, 3)
    f = session.world.fish
    rng = np.random.default_rng(0)
    size = session.world.tank.size
    for tick in range(240):
        session.step()
        if tick % 40 == 5:  # the edges: fish in corners, in rocks, through the glass,
            saved = f.position.copy(), f.velocity.copy()  # NaN, standing still
            f.position[:4] = [[0.0, 0.1, 0.0], size, [0.22, 0.03, 0.16], [0.01, 0.2, 0.44]]
            f.position[4] = np.nan
            f.velocity[5] = 0.0
            f.velocity[6] = [np.inf, 0.0, 0.0]
            f.position[7:12] = rng.random((5, 3)) * size
            ours.sample()
            oracle.sample()
            f.position[:], f.velocity[:] = saved
        ours.sample()
        oracle.sample()
        assert _state(ours) == _state(oracle), f"tick {tick}"
    assert ours.penetrations > 0 and ours.outside > 0 and ours.nan > 0 and ours.longest > 0
    assert ours.species_report() == oracle.species_report()


def _oracle_branch_counts(
    session: Session, slot_name: str, summary: TickSummary
) -> dict[int, dict[str, int]]:
    """Per species, the branch of each ticked agent counted one by one in Python."""
    from btstudio.bt.status import RUNNING, SUCCESS

    slot = session.trees[slot_name]
    nodes = slot.branch_nodes()
    out: dict[int, dict[str, int]] = {}
    for a in summary.agents.tolist():
        label = "none"
        for node in nodes:
            if summary.node_status[node.index, a] in (int(SUCCESS), int(RUNNING)):
                label = node.id
                break
        species = int(session.world.fish.species[slot.fish[a]])
        out.setdefault(species, {})
        out[species][label] = out[species].get(label, 0) + 1
    return out


def test_branch_counts_of_some_agents_count_each_agents_own_species() -> None:
    """``SessionStats.record`` of a tick of only some agents (reversed, every third)
    books each agent under its own fish's species and branch, as counted by hand."""
    import dataclasses

    session = Session.from_files(seed=5, fish_count=24, animate=False)
    for _ in range(40):
        session.step()
    stats = session.stats
    for name, slot in session.trees.items():
        full = slot.runner.last_summary
        assert full is not None
        some = dataclasses.replace(full, agents=full.agents[::-3].copy())
        before = {s: dict(c) for s, c in stats.branch_ticks.items()}
        stats.record(slot, some)
        expected = _oracle_branch_counts(session, name, some)
        assert expected  # the slot has ticked agents
        for s, counts in stats.branch_ticks.items():
            added = {k: v - before[s].get(k, 0) for k, v in counts.items()}
            assert {k: v for k, v in added.items() if v} == expected.get(s, {})
