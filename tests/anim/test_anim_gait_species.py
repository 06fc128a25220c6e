"""Every shipped species' tail beat as drawn: Strouhal number and amplitude at cruise.

Measured on the rendered spine (the tail joint's lateral excursion over a steady
straight swim), not on the gait law; the stiffness must flatten only the path bend,
not the body wave, and ``Pose.tail_amplitude`` / ``tail_frequency`` report what is drawn.
"""

from __future__ import annotations

import numpy as np
import pytest
from anim_swim import Swimmer, beat_frequency

from btstudio.anim.locomotion import Locomotion
from btstudio.fish.species import load_species_dir
from btstudio.project_files import SPECIES_DIR

SPECIES = load_species_dir(SPECIES_DIR)


@pytest.mark.parametrize("name", sorted(SPECIES))
def test_rendered_strouhal_and_tail_amplitude_at_cruise(name: str) -> None:
    sp = SPECIES[name]
    length = float(sp.physics["body_length"])
    cruise = sp.fins.cruise_speed * length  # the animation's cruise, body lengths/s
    loco = Locomotion(
        sp.spine, sp.fins, np.random.default_rng(1), np.array([length]), np.zeros((1, 3))
    )
    sw = Swimmer(loco)
    tail, reported_a, reported_f = [], [], []
    for _ in range(600):
        pose = sw.step(np.array([cruise]), np.zeros(1))
        tail.append(pose.joints[0, -1, 2] - sw.pos[0, 2])
        reported_a.append(pose.tail_amplitude[0])
        reported_f.append(pose.tail_frequency[0])
    drawn = np.array(tail[240:])
    f = beat_frequency(drawn)
    a = float(np.ptp(drawn))
    assert 0.1 <= a / length <= 0.3, (name, a / length)
    assert 0.2 <= f * a / cruise <= 0.4, (name, f * a / cruise)
    # the stiffness no longer eats the wave: drawn amplitude near the gait's target
    assert a == pytest.approx(pose.amplitude[0], rel=0.1)
    # the pose reports what is drawn
    assert np.nanmedian(reported_a[240:]) == pytest.approx(a, rel=0.05)
    assert np.nanmedian(reported_f[240:]) == pytest.approx(f, rel=0.02)
    assert np.isnan(reported_a[0])  # nothing measured before a full beat
