"""The live bench's studio configuration attaches what the studio's docks attach: the
debugger dock's step debugger (with the dock's timeline length) and the time-travel
panel's recording; the run stays the bare session's run."""

from __future__ import annotations

import numpy as np

from btstudio.engine.session import Session
from btstudio.engine.session_debugger import SessionDebugger
from btstudio.ui.aquarium.live_bench import attach_as_the_studio
from btstudio.ui.debugger.dock import TIMELINE_TICKS


def test_the_studio_configuration_debugs_and_records_the_same_run() -> None:
    bare = Session.from_files(seed=1, fish_count=10)
    studio = Session.from_files(seed=1, fish_count=10)
    machine = attach_as_the_studio(studio)
    debugger = studio.debugger
    assert isinstance(debugger, SessionDebugger)
    assert SessionDebugger.attach(studio) is debugger  # the dock finds it attached
    assert debugger.timeline_ticks == TIMELINE_TICKS * 5
    assert machine.after_step in studio.step_listeners
    for _ in range(31):
        bare.step()
        studio.step()
    assert sorted(machine.branch.snapshots) == [0, 30]
    assert machine.branch.history.ticks() == list(range(32))
    timeline, agent = debugger.timeline(3)
    assert len(timeline) == 31 and timeline.ticks[-1] == 31
    np.testing.assert_array_equal(studio.world.fish.position, bare.world.fish.position)
