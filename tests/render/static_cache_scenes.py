"""Renders the aquarium directly and through the static-scenery cache on headless EGL, in a
fresh process (run by test_static_cache_pixels.py; PyOpenGL fixes its platform per process).
Usage: python static_cache_scenes.py OUT.npz
"""

from __future__ import annotations

import sys
from dataclasses import replace

from btstudio.ui.gl.platform import use_egl

use_egl()

import numpy as np  # noqa: E402

from btstudio.render.camera import preset  # noqa: E402
from btstudio.render.overlays import OverlaySelection  # noqa: E402
from btstudio.ui.aquarium.offscreen import OffscreenRenderer  # noqa: E402
from btstudio.ui.aquarium.session_source import SessionSource  # noqa: E402

W, H = 640, 360


def main(out: str) -> None:
    live = SessionSource.from_files(seed=3)
    live.run(1.0)
    selected = int(np.argmax(live.world.fish.position[:, 2]))
    selection = OverlaySelection(frozenset({"velocity", "forces"}), scope="selected")
    frame = live.frame(selection, selected)
    offscreen = OffscreenRenderer(W, H, samples=0)
    gl = offscreen.renderer
    front = preset("front", live.tank_size, aspect=W / H)
    side = preset("top", live.tank_size, aspect=W / H)
    images: dict[str, np.ndarray] = {}
    redraws: list[int] = []

    def both(name: str, shown: object, camera: object) -> None:
        """The same frame drawn directly, then through the cache."""
        gl.cache_static = False
        images[f"{name}_direct"] = offscreen.render(shown, camera, selection).image  # type: ignore[arg-type]
        gl.cache_static = True
        images[f"{name}_cached"] = offscreen.render(shown, camera, selection).image  # type: ignore[arg-type]
        redraws.append(gl.static_cache.redraws)

    both("first", frame, front)  # a new cache
    both("soon", replace(frame, time=frame.time + 0.1), front)  # kept: caustics moved little
    both("later", replace(frame, time=frame.time + 0.5), front)  # drawn again: caustics
    both("moved", replace(frame, time=frame.time + 0.5), side)  # drawn again: the camera
    both("night", replace(frame, time=frame.time + 0.5, light=0.05), side)  # the light
    # fast-forward: +0.5 s a frame makes every frame stale, then frames 0.01 s apart
    run_redraws: list[int] = []
    t = frame.time + 0.5
    for dt in [0.5] * 6 + [0.01] * 6:
        t += dt
        images["run_cached"] = offscreen.render(replace(frame, time=t), front, selection).image  # type: ignore[arg-type]
        run_redraws.append(gl.static_cache.redraws)
        if dt == 0.5:
            images["fast_cached"] = images["run_cached"]
            gl.cache_static = False
            images["fast_direct"] = offscreen.render(replace(frame, time=t), front, selection).image  # type: ignore[arg-type]
            gl.cache_static = True
    offscreen.close()

    multi = OffscreenRenderer(W, H, samples=4)  # a blit cannot fill a multisampled target
    multi.renderer.cache_static = False
    ms_direct = multi.render(frame, front, selection).image
    multi.renderer.cache_static = True
    ms_cached = multi.render(frame, front, selection).image
    ms_cache_on = multi.renderer.cache_static
    multi.close()
    np.savez_compressed(
        out,
        redraws=np.array(redraws),
        run_redraws=np.array(run_redraws),
        ms_direct=ms_direct,
        ms_cached=ms_cached,
        ms_cache_on=np.array(ms_cache_on),
        **images,
    )


if __name__ == "__main__":
    main(sys.argv[1])
