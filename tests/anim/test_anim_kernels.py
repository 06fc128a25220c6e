"""The compiled one-pass Locomotion equals its oracles to 1e-9 over long random swims.

Oracles: the vectorised numpy reference (:class:`ReferenceLocomotion`, one per species,
every mode, any up vector, the overlay debug data) and the benchmark's per-fish Python
loop (:class:`ScalarLocomotion`). Edges: one fish, zero speed, from rest, tight turns,
jumps longer than the path buffer, teleports, and mixed segment counts in one pass.
"""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.anim.fins import FinParams
from btstudio.anim.locomotion import Locomotion, Pose
from btstudio.anim.reference import ReferenceLocomotion
from btstudio.anim.spine_params import SpineParams, default_bones
from btstudio.bench.bench_anim import ScalarLocomotion

DT = 1.0 / 60.0
TOL = 1e-9

SPECIES = [
    (SpineParams(), FinParams()),
    (
        SpineParams(segments=5, bones=default_bones(5), stiffness=0.3, strouhal=0.25),
        FinParams(cruise_speed=1.5),
    ),
    (
        SpineParams(
            segments=10, bones=default_bones(10), smoothing=False, tail_gain=3.0, wave_lag=1.2
        ),
        FinParams(pectoral_rate=(2.0, 4.0), caudal_lag=45.0),
    ),
    (SpineParams(segments=6, bones=default_bones(6), stiffness=0.0, blend=80.0), FinParams()),
]


class RandomSwim:
    """Random manoeuvres: sprints, stops, sharp turns, climbs, the odd long jump."""

    def __init__(self, lengths: np.ndarray, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        n = len(lengths)
        self.length = lengths
        self.pos = self.rng.uniform(-0.3, 0.3, (n, 3))
        self.yaw = self.rng.uniform(0, 2 * np.pi, n)
        self.pitch = np.zeros(n)
        self.speed = np.zeros(n)
        self.yaw_rate = np.zeros(n)
        self.frame = 0

    def forward(self) -> np.ndarray:
        cp = np.cos(self.pitch)
        return np.stack([cp * np.cos(self.yaw), np.sin(self.pitch), cp * np.sin(self.yaw)], 1)

    def step(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n, rng = len(self.length), self.rng
        if self.frame % 25 == 0:
            self.speed = rng.choice([0.0, 0.0, 0.5, 2.0, 6.0, 15.0], n) * self.length
            self.yaw_rate = rng.normal(0.0, 6.0, n) * (rng.random(n) < 0.7)
            self.pitch = rng.normal(0.0, 0.5, n) * (rng.random(n) < 0.5)
        self.frame += 1
        self.yaw = self.yaw + self.yaw_rate * DT
        fwd = self.forward()
        vel = fwd * self.speed[:, None]
        self.pos = self.pos + vel * DT
        if self.frame % 97 == 0:  # a jump far beyond the support-point buffer
            self.pos[0] += 3.0 * self.length[0] * fwd[0]
        return self.pos.copy(), vel, fwd


def _build(counts: list[int], seed: int) -> tuple[Locomotion, list[ReferenceLocomotion], list]:
    """One kernel Locomotion with ``counts[i]`` fish of SPECIES[i], the references, and
    the rows of each species in the kernel's population."""
    rng = np.random.default_rng(seed)
    lengths = [rng.uniform(0.02, 0.12, c) for c in counts]
    heads = [rng.uniform(-0.3, 0.3, (c, 3)) for c in counts]
    fwds = [rng.normal(size=(c, 3)) for c in counts]
    anim_a, anim_b = np.random.default_rng(seed + 1), np.random.default_rng(seed + 1)
    loco = Locomotion(SPECIES[0][0], SPECIES[0][1], anim_a)
    refs, rows = [], []
    for s in range(len(counts)):
        spine, fins = SPECIES[s]
        rows.append(loco.add_fish(lengths[s], heads[s], fwds[s], spine=spine, fins=fins))
        refs.append(ReferenceLocomotion(spine, fins, anim_b, lengths[s], heads[s], fwds[s]))
    return loco, refs, rows


def _assert_pose_equal(pose: Pose, ref: Pose, segments: int) -> None:
    for got, want in (
        (pose.joints, ref.joints),
        (pose.forward, ref.forward),
        (pose.side, ref.side),
        (pose.up, ref.up),
        (pose.frequency, ref.frequency),
        (pose.amplitude, ref.amplitude),
        (pose.blend, ref.blend),
    ):
        np.testing.assert_allclose(got, want, rtol=0, atol=TOL)
    for name in ("pectoral_left", "pectoral_right", "dorsal_raise", "dorsal", "caudal"):
        np.testing.assert_allclose(
            getattr(pose.fins, name), getattr(ref.fins, name), rtol=0, atol=TOL
        )
    assert pose.joints.shape[1] == segments + 1


def _swim_against_references(counts: list[int], frames: int, seed: int, up: bool = False) -> None:
    loco, refs, rows = _build(counts, seed)
    lengths = np.concatenate([r.body_length for r in refs])
    swim = RandomSwim(lengths, seed)
    tilt = np.random.default_rng(seed).normal(size=(len(lengths), 3)) * 0.3 + [0, 1, 0]
    ups = tilt / np.linalg.norm(tilt, axis=1, keepdims=True) if up else None
    for frame in range(frames):
        pos, vel, fwd = swim.step()
        pose = loco.update(pos, vel, fwd, DT, up=ups)
        for s, (ref, r) in enumerate(zip(refs, rows, strict=True)):
            sub = None if ups is None else ups[r]
            want = ref.update(pos[r], vel[r], fwd[r], DT, up=sub)
            seg = SPECIES[s][0].segments
            _assert_pose_equal(pose.rows(int(r[0]), int(r[-1]) + 1, seg), want, seg)
            if frame % 50 == 49:
                for local in (0, len(r) - 1):
                    a, b = loco.debug(int(r[local])), ref.debug(local)
                    np.testing.assert_allclose(a.support_points, b.support_points, atol=TOL)
                    np.testing.assert_allclose(a.path, b.path, atol=TOL)
                    np.testing.assert_allclose(a.sphere_centres, b.sphere_centres, atol=TOL)
                    np.testing.assert_allclose(a.lateral_offsets, b.lateral_offsets, atol=TOL)
                    assert a.support_count == b.support_count and a.mode == b.mode


def test_mixed_segment_counts_in_one_pass_equal_the_per_species_references() -> None:
    _swim_against_references([6, 3, 4, 2], frames=400, seed=1)


def test_one_fish_equals_the_reference() -> None:
    _swim_against_references([1], frames=300, seed=2)


def test_tilted_up_vectors_equal_the_reference() -> None:
    _swim_against_references([3, 2], frames=200, seed=3, up=True)


@pytest.mark.parametrize("mode", ["sine", "path"])
def test_wave_modes_equal_the_reference(mode: str) -> None:
    loco, refs, rows = _build([3, 3], seed=4)
    for ref, r in zip(refs, rows, strict=True):
        loco.set_mode(r[1:], mode)
        ref.set_mode(np.array([1, 2]), mode)
    swim = RandomSwim(np.concatenate([r.body_length for r in refs]), 4)
    for _ in range(200):
        pos, vel, fwd = swim.step()
        pose = loco.update(pos, vel, fwd, DT)
        for s, (ref, r) in enumerate(zip(refs, rows, strict=True)):
            seg = SPECIES[s][0].segments
            want = ref.update(pos[r], vel[r], fwd[r], DT)
            _assert_pose_equal(pose.rows(int(r[0]), int(r[-1]) + 1, seg), want, seg)


def test_from_rest_at_zero_speed_stays_straight_and_equal() -> None:
    loco, refs, rows = _build([2, 2], seed=5)
    # where the fish were put: one spacing ahead of the newest virtual-past point
    heads = np.concatenate([r.paths.ring[:, -1] for r in refs])
    fwd = np.concatenate([r.paths.ring[:, -1] - r.paths.ring[:, -2] for r in refs])
    fwd /= np.linalg.norm(fwd, axis=1, keepdims=True)
    heads = heads + fwd * np.concatenate([r.paths.spacing for r in refs])[:, None]
    for _ in range(120):  # never moves: the virtual past holds, no wave at all
        pose = loco.update(heads, np.zeros_like(heads), fwd, DT)
        for s, (ref, r) in enumerate(zip(refs, rows, strict=True)):
            seg = SPECIES[s][0].segments
            want = ref.update(heads[r], np.zeros((2, 3)), fwd[r], DT)
            _assert_pose_equal(pose.rows(int(r[0]), int(r[-1]) + 1, seg), want, seg)
    assert np.all(pose.amplitude == 0.0)
    tail = pose.joints[:, -1] - pose.joints[:, 0]
    straight = -fwd * np.linalg.norm(tail, axis=1, keepdims=True)
    np.testing.assert_allclose(tail, straight, atol=1e-12)


def test_teleport_and_removal_keep_kernel_and_reference_together() -> None:
    loco, refs, rows = _build([3, 3], seed=6)
    swim = RandomSwim(np.concatenate([r.body_length for r in refs]), 6)
    keep = np.ones(6, dtype=bool)
    for frame in range(240):
        pos, vel, fwd = swim.step()
        if frame == 80:  # teleport one fish of each species
            loco.reset(np.array([0, 4]), pos[[0, 4]], fwd[[0, 4]])
            refs[0].reset(np.array([0]), pos[[0]], fwd[[0]])
            refs[1].reset(np.array([1]), pos[[4]], fwd[[4]])
        if frame == 150:  # remove the first fish of the second species
            loco.remove_fish(np.array([3]))
            refs[1].remove_fish(np.array([0]))
            keep[3] = False
            rows = [np.arange(3), np.arange(3, 5)]
        pose = loco.update(pos[keep], vel[keep], fwd[keep], DT)
        pk, vk, fk = pos[keep], vel[keep], fwd[keep]
        for s, (ref, r) in enumerate(zip(refs, rows, strict=True)):
            seg = SPECIES[s][0].segments
            want = ref.update(pk[r], vk[r], fk[r], DT)
            _assert_pose_equal(pose.rows(int(r[0]), int(r[-1]) + 1, seg), want, seg)


def test_kernel_equals_the_per_fish_python_loop() -> None:
    counts = [3, 2, 2]
    loco, refs, rows = _build(counts, seed=7)
    scalars = [ScalarLocomotion(ref) for ref in refs]
    swim = RandomSwim(np.concatenate([r.body_length for r in refs]), 7)
    for _ in range(300):
        pos, vel, fwd = swim.step()
        pose = loco.update(pos, vel, fwd, DT)
        for s, (sc, r) in enumerate(zip(scalars, rows, strict=True)):
            seg = SPECIES[s][0].segments
            joints = np.array(sc.update(pos[r], vel[r], fwd[r], DT))
            got = pose.joints[int(r[0]) : int(r[-1]) + 1, : seg + 1]
            np.testing.assert_allclose(got, joints, rtol=0, atol=TOL)
    assert np.abs(pose.joints[:, -1] - pose.joints[:, 0]).max() > 0.01


def test_padding_repeats_the_tail_and_species_rows_are_views() -> None:
    loco, refs, rows = _build([2, 2], seed=8)  # 7 and 5 segments
    swim = RandomSwim(np.concatenate([r.body_length for r in refs]), 8)
    for _ in range(30):
        pose = loco.update(*swim.step(), DT)
    assert pose.joints.shape == (4, 8, 3)
    short = pose.joints[2:]
    np.testing.assert_array_equal(short[:, 6], short[:, 5])
    np.testing.assert_array_equal(pose.forward[2:, 6], pose.forward[2:, 4])
    sub = pose.rows(2, 4, 5)
    assert sub.joints.shape == (2, 6, 3) and np.shares_memory(sub.joints, pose.joints)
    np.testing.assert_allclose(
        np.linalg.norm(np.diff(sub.joints, axis=1), axis=2), loco.bones[2:, :5]
    )
