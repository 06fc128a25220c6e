"""Renders the test scenes on headless EGL in a fresh process (run by test_gl_render.py).

PyOpenGL fixes its platform at first import, and the pytest process may already use GLX
for the widget tests, so the EGL renders happen here and are handed back as an .npz.
Usage: python gl_scenes.py OUT.npz
"""

from __future__ import annotations

import sys
from dataclasses import replace

from btstudio.ui.gl.platform import use_egl

use_egl()

import numpy as np  # noqa: E402

from btstudio.render.camera import preset, project  # noqa: E402
from btstudio.render.frame import FishFrame, SpeciesLook  # noqa: E402
from btstudio.render.overlays import OverlaySelection  # noqa: E402
from btstudio.ui.aquarium.follow import follow_camera  # noqa: E402
from btstudio.ui.aquarium.offscreen import OffscreenRenderer  # noqa: E402
from btstudio.ui.aquarium.session_source import SessionSource  # noqa: E402

W, H = 640, 360
PURE = [(1.0, 0.05, 0.05), (0.05, 1.0, 0.05), (0.05, 0.05, 1.0), (1.0, 1.0, 0.05), (1.0, 0.05, 1.0)]


def main(out: str) -> None:
    live = SessionSource.from_files(seed=3)
    live.run(1.0)
    renderer = OffscreenRenderer(W, H, samples=0)
    camera = preset("front", live.tank_size, aspect=W / H)
    vp = camera.view_projection(W, H)
    frame = live.frame(None, None)
    base = renderer.render(frame, camera).image
    no_fish = renderer.render(replace(frame, fish=FishFrame([])), camera).image
    pure_looks = [
        SpeciesLook(s.name, replace(s.shape, back=c, belly=c, fins=c, patches=()))
        for s, c in zip(frame.species, PURE, strict=False)
    ]
    pure = renderer.render(replace(frame, species=pure_looks), camera).image
    night = renderer.render(replace(frame, light=0.05), camera).image
    close = follow_camera(frame.fish.joints_of(0), None, tank_size=live.tank_size)
    close_culled = renderer.render(frame, close).image
    renderer.renderer.cull_fish = False
    close_unculled = renderer.render(frame, close).image
    renderer.renderer.cull_fish = True
    selected = int(np.argmax(live.world.fish.position[:, 2]))  # the fish nearest the glass
    selection = OverlaySelection(frozenset({"velocity", "forces"}), scope="selected")
    overlay_frame = live.frame(selection, selected)
    plain = renderer.render(replace(overlay_frame, overlays=None, selected=None), camera).image
    with_overlay_result = renderer.render(overlay_frame, camera, selection)
    lines = with_overlay_result.geometry.overlays.segments.reshape(-1, 3)
    line_px, _ = project(lines, vp, W, H)
    heads = frame.fish.heads()
    centres = np.array([frame.fish.joints_of(i).mean(axis=0) for i in range(frame.fish.count)])
    centre_px, centre_depth = project(centres, vp, W, H)
    edges_px, _ = project(with_overlay_result.geometry.edges.segments.reshape(-1, 3), vp, W, H)
    size = np.asarray(live.tank_size)
    # the plants sway in their vertex shader: at a late time (time folded by 20 pi) and
    # against the same blades moved on the CPU (PlantField.at) and at rest (no sway)
    late = replace(frame, fish=FishFrame([]), time=86_437.3)
    plants_gpu = renderer.render(late, camera)
    field, geo = renderer.builder._plants, plants_gpu.geometry
    assert field is not None
    fbo = renderer.context.framebuffer.fbo
    still = np.zeros_like(field.sway)
    images = {}
    for name, mesh in (("plants_cpu", field.at(late.time)), ("plants_rest", field.rest)):
        moved = replace(geo, plants=mesh, plant_sway=still, static_version=-len(images) - 2)
        renderer.renderer.render(moved, camera, W, H, fbo)
        images[name] = renderer.context.read_rgb()
    floor = np.array([[x, 0.03, z] for x in np.linspace(0.2, 1.0, 5) for z in (0.35, 0.42)])
    floor_px, _ = project(floor, vp, W, H)
    np.savez_compressed(
        out,
        base=base,
        no_fish=no_fish,
        pure=pure,
        night=night,
        close_culled=close_culled,
        close_unculled=close_unculled,
        plain=plain,
        with_overlay=with_overlay_result.image,
        overlay_px=line_px,
        heads=heads,
        centre_px=centre_px,
        centre_depth=centre_depth,
        species=frame.fish.species,
        pure_colours=np.array(PURE[: len(frame.species)]),
        edges_px=edges_px,
        floor_px=floor_px,
        tank=size,
        selected=selected,
        fish_radius=live.fish_radii(),
        plants_gpu=plants_gpu.image,
        **images,
    )
    renderer.close()


if __name__ == "__main__":
    main(sys.argv[1])
