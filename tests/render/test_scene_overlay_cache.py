"""SceneBuilder builds the overlay lines once per simulation state: the frames the live
view interpolates between two states share the newest state's overlay data."""

from __future__ import annotations

import numpy as np

from btstudio.render.overlay_data import OVERLAYS
from btstudio.render.overlays import OverlaySelection, build_overlays
from btstudio.render.scene import SceneBuilder
from btstudio.ui.aquarium.interpolate import interpolate
from btstudio.ui.aquarium.session_source import SessionSource


def test_overlays_are_built_once_per_state_and_selection() -> None:
    live = SessionSource.from_files(seed=2, fish_count=12)
    everything = OverlaySelection(frozenset(OVERLAYS), "selected")
    before = live.frame(everything, 0)
    live.step(debug=True)
    newest = live.frame(everything, 0)
    builder = SceneBuilder()
    geos = [builder.build(interpolate(before, newest, t), everything) for t in (0.25, 0.5, 1.0)]
    assert builder.overlay_builds == 1
    lines, labels = build_overlays(newest, everything)
    assert len(lines) > 100 and labels
    for geo in geos:  # the cached lines lead the overlay batch, the outline follows them
        assert np.array_equal(geo.overlays.segments[: len(lines)], lines.segments)
        assert [text for _, text, _ in geo.labels] == [text for _, text, _ in labels]
    # the selection outline still follows the interpolated fish, frame by frame
    outline = [geo.overlays.segments[len(lines) :] for geo in geos]
    assert not np.allclose(outline[0], outline[1])

    fewer = OverlaySelection(frozenset({"velocity"}), "selected")
    small = builder.build(newest, fewer)
    assert builder.overlay_builds == 2
    assert len(small.overlays) < len(geos[-1].overlays)
    live.step(debug=True)
    builder.build(live.frame(fewer, 0), fewer)  # a new state: new overlay data
    assert builder.overlay_builds == 3
    builder.build(live.frame(fewer, 5), fewer)  # another fish selected
    assert builder.overlay_builds == 4
