"""Static and slowly moving scenery: sand, back wall, decorations, plants, food, glass.

Everything is built once per aquarium (``build_static``) except the food pellets
(``food_mesh``). The plants' blades sway with time: the GL layer moves them in its vertex
shader from a static rest pose (``PlantField.rest`` and ``PlantField.sway``, uploaded once),
so a frame sends only the time; ``PlantField.at`` is the same motion on the CPU (the
reference the shader is tested against). The glass is drawn as edge lines plus faint
translucent panes (``glass_panes``).
"""

from __future__ import annotations

import numpy as np

from btstudio.render.frame import Decoration, TankView
from btstudio.render.mesh import Mesh, merge, sphere, tube, vertex_normals

Array = np.ndarray

SAND = np.array([0.78, 0.68, 0.50])
STONE = np.array([0.46, 0.45, 0.43])
WOOD = np.array([0.36, 0.24, 0.15])
PLANT = np.array([0.18, 0.55, 0.20])
# Every time-dependent term of the scenery (the blades' sway: 0.9 and 2.3 rad/s; the
# caustics in the lit shader: 1.3, 0.6 and 1.1 rad/s) repeats after 20π s, so the GL layer
# passes the time modulo this period: float32 keeps full precision on long runs.
SCENERY_PERIOD = 20.0 * np.pi


def shader_time(time: float) -> float:
    """``time`` (seconds) folded into [0, SCENERY_PERIOD): the same sway and caustics."""
    return float(np.mod(float(time), SCENERY_PERIOD))


def sand_height(x: Array, z: Array, tank: TankView) -> Array:
    """Height of the sand at (x, z): gentle dunes, rising toward the back glass."""
    w, _, d = tank.size
    back = (z / d) if tank.front_sign > 0 else (1 - z / d)
    ripples = 0.004 * np.sin(x * 31.0 + 3 * np.sin(z * 9.0)) + 0.003 * np.sin(z * 23.0 + x * 7.0)
    dunes = 0.008 * np.sin(x / w * 2 * np.pi * 1.5 + 0.7) * np.cos(z / d * np.pi)
    return tank.sand_depth * (1.35 - 0.7 * back) + ripples + dunes


def sand_mesh(tank: TankView, nx: int = 96, nz: int = 40) -> Mesh:
    """The sand bottom as a height field with a little colour noise."""
    w, _, d = tank.size
    xs, zs = np.linspace(0, w, nx), np.linspace(0, d, nz)
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    gy = sand_height(gx, gz, tank)
    pos = np.stack([gx, gy, gz], axis=-1).reshape(-1, 3)
    idx = np.arange(nx * nz).reshape(nx, nz)
    a, b, c, e = idx[:-1, :-1], idx[1:, :-1], idx[:-1, 1:], idx[1:, 1:]
    tris = np.stack([np.stack([a, c, b], -1), np.stack([b, c, e], -1)], 2).reshape(-1, 3)
    rng = np.random.default_rng(7)
    grain = rng.uniform(-0.05, 0.05, (len(pos), 1)) + 0.03 * np.sin(pos[:, :1] * 80)
    cols = np.clip(SAND[None] * (1 + grain), 0, 1)
    normals = vertex_normals(pos, tris)
    normals *= np.sign(normals[:, 1:2] + 1e-9)
    return Mesh(
        pos.astype(np.float32),
        normals.astype(np.float32),
        cols.astype(np.float32),
        tris.reshape(-1).astype(np.uint32),
    )


def sand_skirt(tank: TankView, n: int = 96) -> Mesh:
    """The sand's cut faces against the four glass panes (seen through the glass)."""
    w, _, d = tank.size
    parts = []
    for axis_pts, normal in (
        (np.stack([np.linspace(0, w, n), np.full(n, d)], 1), (0.0, 0.0, 1.0)),
        (np.stack([np.linspace(0, w, n), np.zeros(n)], 1), (0.0, 0.0, -1.0)),
        (np.stack([np.zeros(n), np.linspace(0, d, n)], 1), (-1.0, 0.0, 0.0)),
        (np.stack([np.full(n, w), np.linspace(0, d, n)], 1), (1.0, 0.0, 0.0)),
    ):
        x, z = axis_pts[:, 0], axis_pts[:, 1]
        top = sand_height(x, z, tank)
        pos = np.concatenate([np.stack([x, np.zeros(n), z], 1), np.stack([x, top, z], 1)])
        layers = 0.75 + 0.12 * np.sin(np.concatenate([np.zeros(n), top]) * 400)[:, None]
        cols = np.clip(SAND[None] * layers * np.array([1.0, 0.95, 0.9]), 0, 1)
        i = np.arange(n - 1)
        tris = np.stack([np.stack([i, i + 1, i + n], 1), np.stack([i + 1, i + n + 1, i + n], 1)], 1)
        parts.append(
            Mesh(
                pos.astype(np.float32),
                np.tile(np.array(normal, np.float32), (2 * n, 1)),
                cols.astype(np.float32),
                tris.reshape(-1).astype(np.uint32),
            )
        )
    return merge(parts)


def back_wall_mesh(tank: TankView) -> Mesh:
    """A dark-green backdrop just behind the back glass, darker toward the bottom."""
    w, h, d = tank.size
    z = -0.002 if tank.front_sign > 0 else d + 0.002
    pos = np.array([[0, 0, z], [w, 0, z], [w, h, z], [0, h, z]], float)
    normal = np.array([0, 0, 1.0 if tank.front_sign > 0 else -1.0])
    cols = np.array(
        [[0.05, 0.16, 0.14], [0.05, 0.16, 0.14], [0.10, 0.32, 0.30], [0.10, 0.32, 0.30]]
    )
    return Mesh(
        pos.astype(np.float32),
        np.tile(normal, (4, 1)).astype(np.float32),
        cols.astype(np.float32),
        np.array([0, 1, 2, 0, 2, 3], np.uint32),
    )


def _rock(deco: Decoration, seed: int) -> Mesh:
    rng = np.random.default_rng(seed)
    parts = []
    for c, r in zip(deco.centres, deco.radii, strict=True):
        m = sphere(c, float(r), STONE, subdivisions=2)
        bump = 1 + 0.18 * np.sin(m.normals @ rng.normal(size=3) * 3.0 + rng.uniform(0, 6))
        bump *= 1 + 0.08 * np.sin(m.normals @ rng.normal(size=3) * 7.0)
        squash = np.array([1.0, 0.8, 1.0])
        m.positions = (c + (m.positions - c) * bump[:, None] * squash).astype(np.float32)
        shade = 0.85 + 0.3 * rng.random() + 0.08 * np.sin(m.positions[:, 1:2] * 120)
        tint = STONE * np.array([1.0, 0.98 + 0.05 * rng.random(), 0.95])
        m.colours = np.clip(tint * shade, 0, 1).astype(np.float32)
        m.normals = vertex_normals(m.positions.astype(float), m.indices.reshape(-1, 3)).astype(
            np.float32
        )
        parts.append(m)
    return merge(parts)


def _root(deco: Decoration) -> Mesh:
    pts = np.asarray(deco.centres, float)
    radii = np.asarray(deco.radii, float) * 0.7
    if len(pts) < 2:
        return sphere(pts[0], float(radii[0]), WOOD)
    dense_t = np.linspace(0, len(pts) - 1, 6 * len(pts))
    idx = np.minimum(dense_t.astype(int), len(pts) - 2)
    frac = (dense_t - idx)[:, None]
    line = pts[idx] * (1 - frac) + pts[idx + 1] * frac
    rad = radii[idx] * (1 - frac[:, 0]) + radii[idx + 1] * frac[:, 0]
    m = tube(line, rad, WOOD, sides=9)
    streak = 0.85 + 0.2 * np.sin(np.arange(m.vertex_count) * 1.7)[:, None]
    m.colours = np.clip(WOOD * streak, 0, 1).astype(np.float32)
    caps = [
        sphere(line[0], float(rad[0]), WOOD * 0.9, 1),
        sphere(line[-1], float(rad[-1]), WOOD * 0.9, 1),
    ]
    return merge([m, *caps])


def decoration_mesh(decorations: list[Decoration]) -> Mesh:
    """Rocks and roots (plants are a :class:`PlantField`)."""
    parts = []
    for i, deco in enumerate(decorations):
        if deco.kind == "plant":
            continue
        parts.append(_root(deco) if deco.kind in ("root", "wood") else _rock(deco, i + 11))
    return merge(parts)


def build_static(tank: TankView, decorations: list[Decoration]) -> Mesh:
    """Everything opaque that never moves, as one batch."""
    return merge(
        [back_wall_mesh(tank), sand_mesh(tank), sand_skirt(tank), decoration_mesh(decorations)]
    )


def _inside_glass(lean: Array, bx: Array, bz: Array, height: Array, tank: TankView) -> Array:
    """Blade leans (per blade, x and z, in blade heights) cut so that no blade of a clump
    in a corner grows through the glass, whatever its sway (at most 0.12 heights along x,
    0.06 along z): the tips stay 8 mm inside."""
    w, _, d = tank.size
    out = lean.copy()
    for a, base, size, sway in ((0, bx, w, 0.12), (1, bz, d, 0.06)):
        low = (_GLASS_GAP - base) / height + sway
        high = (size - _GLASS_GAP - base) / height - sway
        out[:, a] = np.minimum(np.maximum(out[:, a], low), np.maximum(high, low))
    return out


_GLASS_GAP = 0.008  # the least distance of a blade from the glass (half its width and more)


class PlantField:
    """Plant clumps as blades that sway.

    Each plant decoration's spheres give its clump: blades grow from the sand under each
    sphere up to the sphere's top, a little spread out. With ``s`` the sway of a blade at
    time ``t`` (``0.09 sin(0.9 t + phase) + 0.03 sin(2.3 t + 2 phase)``) a vertex is
    ``rest + (bend·s, -lift·|s|, 0.5·bend·s)``: :attr:`rest` is the mesh at ``s = 0`` and
    :attr:`sway` holds (bend, lift, phase) per vertex, what the vertex shader needs.
    """

    SEGMENTS = 6

    def __init__(self, tank: TankView, decorations: list[Decoration], seed: int = 3) -> None:
        rng = np.random.default_rng(seed)
        bases, heights, widths, phases, leans, colours = [], [], [], [], [], []
        for deco in decorations:
            if deco.kind != "plant":
                continue
            for c, r in zip(deco.centres, deco.radii, strict=True):
                n = int(np.clip(r * 260, 5, 26))
                ang = rng.uniform(0, 2 * np.pi, n)
                dist = r * 0.7 * np.sqrt(rng.random(n))
                bx, bz = c[0] + dist * np.cos(ang), c[2] + dist * np.sin(ang)
                bx = np.clip(bx, _GLASS_GAP, tank.size[0] - _GLASS_GAP)  # a clump in a corner
                bz = np.clip(bz, _GLASS_GAP, tank.size[2] - _GLASS_GAP)
                by = sand_height(bx, bz, tank) - 0.004
                top = np.maximum(c[1] + r * rng.uniform(0.5, 1.0, n), by + 0.05)
                bases.append(np.stack([bx, by, bz], 1))
                heights.append(top - by)
                widths.append(rng.uniform(0.006, 0.012, n))
                phases.append(rng.uniform(0, 2 * np.pi, n))
                leans.append(_inside_glass(rng.normal(0, 0.25, (n, 2)), bx, bz, top - by, tank))
                tint = PLANT * rng.uniform(0.7, 1.25, (n, 1)) + rng.uniform(-0.04, 0.04, (n, 3))
                colours.append(tint)
        self.count = sum(len(b) for b in bases)
        if not self.count:
            self.mesh = self.rest = Mesh.empty()
            self.sway = np.zeros((0, 3), np.float32)
            return
        self.bases = np.concatenate(bases)
        self.heights = np.concatenate(heights)
        self.widths = np.concatenate(widths)
        self.phases = np.concatenate(phases)
        self.leans = np.concatenate(leans)
        k = self.SEGMENTS
        self._h = np.linspace(0, 1, k + 1)
        blade_cols = np.concatenate(colours)
        fade = 0.55 + 0.45 * self._h
        cols = blade_cols[:, None, None, :] * fade[None, :, None, None]
        self._colours = np.broadcast_to(cols, (self.count, k + 1, 2, 3)).reshape(-1, 3)
        quad = []
        for i in range(k):
            a, b = 2 * i, 2 * i + 1
            quad += [a, a + 2, b, b, a + 2, b + 2]
        per = 2 * (k + 1)
        self._indices = (np.array(quad)[None] + per * np.arange(self.count)[:, None]).reshape(-1)
        self.mesh = self.at(0.0)
        self.rest, self.sway = self._rest_and_sway()

    def _rest_and_sway(self) -> tuple[Mesh, Array]:
        """The blades at zero sway and the per-vertex (bend, lift, phase) of the motion."""
        h = self._h[None, :]
        bend = h**2 * self.heights[:, None]  # (blades, k + 1)
        lift = 0.15 * h * h * self.heights[:, None]
        rest = self._positions(np.zeros(self.count))
        per_vertex = np.stack([bend, lift, np.broadcast_to(self.phases[:, None], bend.shape)], -1)
        sway = np.repeat(per_vertex[:, :, None, :], 2, axis=2).reshape(-1, 3)  # both edges
        return rest, sway.astype(np.float32)

    @staticmethod
    def sway_at(time: float, phases: Array) -> Array:
        """Each blade's sway at ``time``: its tip's sideways lean, in blade heights."""
        return 0.09 * np.sin(0.9 * time + phases) + 0.03 * np.sin(2.3 * time + 2 * phases)

    def at(self, time: float) -> Mesh:
        """The blades at simulation time ``time`` (seconds), on the CPU."""
        if not self.count:
            return Mesh.empty()
        return self._positions(self.sway_at(time, self.phases))

    def _positions(self, blade_sway: Array) -> Mesh:
        h = self._h[None, :]
        sway = blade_sway[:, None]
        bend = h**2 * self.heights[:, None]
        dx = bend * (self.leans[:, :1] + sway)
        dz = bend * (self.leans[:, 1:] + 0.5 * sway)
        centre = np.empty((self.count, len(self._h), 3))
        centre[..., 0] = self.bases[:, None, 0] + dx
        centre[..., 1] = self.bases[:, None, 1] + h * self.heights[:, None] * (
            1 - 0.15 * h * np.abs(sway)
        )
        centre[..., 2] = self.bases[:, None, 2] + dz
        half = (self.widths[:, None] * (1 - 0.8 * h) * 0.5)[..., None]
        across = np.stack([np.cos(self.phases), np.zeros(self.count), np.sin(self.phases)], 1)[
            :, None
        ]
        pos = np.stack([centre - half * across, centre + half * across], 2)
        normal = np.cross(across[:, 0], np.array([0.0, 1.0, 0.0]))
        normals = np.broadcast_to(normal[:, None, None, :], pos.shape)
        return Mesh(
            pos.reshape(-1, 3).astype(np.float32),
            normals.reshape(-1, 3).astype(np.float32),
            self._colours.astype(np.float32),
            self._indices.astype(np.uint32),
        )


FOOD = np.array([1.0, 0.68, 0.22])  # bright amber: reads against sand, plants and water
FOOD_RADIUS = 0.0065  # drawn larger than a real pellet so it shows at the default camera


FLAKE = np.array([0.93, 0.3, 0.18])  # red-orange flakes: told apart from the pellets


def food_mesh(food: Array, kinds: Array | None = None, radius: float = FOOD_RADIUS) -> Mesh:
    """Food as one batch, exaggerated in size to be seen: pellets as amber spheres,
    flakes (kind 0, :data:`btstudio.sim.food.FOOD_KINDS`) as flat red-orange discs; without
    a kind per item (frames built by hand) everything is drawn as pellets."""
    food = np.asarray(food, float).reshape(-1, 3)
    if kinds is None or len(kinds) != len(food):
        kinds = np.ones(len(food), np.int64)
    flake = np.array([1.3 * radius, 0.3 * radius, 1.3 * radius])
    return merge(
        sphere(p, flake, FLAKE, subdivisions=1) if k == 0 else sphere(p, radius, FOOD, 1)
        for p, k in zip(food, kinds, strict=True)
    )


def glass_edges(tank: TankView) -> Array:
    """The 12 edges of the tank as line segments (12, 2, 3)."""
    w, h, d = tank.size
    c = np.array([[x, y, z] for x in (0, w) for y in (0, h) for z in (0, d)], float)
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    return np.array([[c[a], c[b]] for a, b in edges])


def glass_panes(tank: TankView) -> Mesh:
    """The water surface, for a translucent sheen pass.

    Glass panes are not filled: on software OpenGL each pane is a near-full-screen blended
    pass (~15 ms at 1280×720); the water fog tints the scene and the edges read as glass.
    """
    w, h, d = tank.size
    wl = h * tank.water_level
    quads = {
        "surface": ([[0, wl, 0], [w, wl, 0], [w, wl, d], [0, wl, d]], (0, 1, 0)),
    }
    parts = []
    for name, (pts, n) in quads.items():
        colour = (0.55, 0.80, 0.85) if name == "surface" else (0.70, 0.85, 0.90)
        parts.append(
            Mesh(
                np.array(pts, np.float32),
                np.tile(np.array(n, np.float32), (4, 1)),
                np.tile(np.array(colour, np.float32), (4, 1)),
                np.array([0, 1, 2, 0, 2, 3], np.uint32),
            )
        )
    return merge(parts)
