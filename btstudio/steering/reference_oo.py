"""A plain per-fish, object-oriented implementation of the default steering step.

This is the thesis's design written straightforwardly in Python (one object per fish,
a small vector class, an all-pairs radar that scans every other fish, one method per
behaviour, the running-sum combiner with per-steering accumulators, drag integration).
It is the baseline of the ``sim.step`` benchmark and a cross-check for the vectorised
system: with the same inputs and no wander jitter it computes the same forces (each
behaviour counts the ``max_neighbours`` nearest fish passing its tests, as the radar's
filtered lists do).
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass, field

from btstudio.sim.world import World
from btstudio.steering.profile import BehaviourEntry, SteeringProfile


@dataclass
class V3:
    """A tiny 3-vector, like a game engine's Vector3."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0

    def __add__(self, o: V3) -> V3:
        return V3(self.x + o.x, self.y + o.y, self.z + o.z)

    def __sub__(self, o: V3) -> V3:
        return V3(self.x - o.x, self.y - o.y, self.z - o.z)

    def __mul__(self, k: float) -> V3:
        return V3(self.x * k, self.y * k, self.z * k)

    def dot(self, o: V3) -> float:
        return self.x * o.x + self.y * o.y + self.z * o.z

    def length(self) -> float:
        return math.sqrt(self.dot(self))

    def normalized(self) -> V3:
        n = self.length()
        return self * (1.0 / n) if n > 1e-12 else V3()


@dataclass
class OOFish:
    """One fish object with its own state and accumulators."""

    pos: V3
    vel: V3
    fwd: V3
    mass: float
    max_speed: float
    max_force: float
    radius: float
    band: tuple[float, float]
    prov: V3
    wander: V3
    acc: dict[str, V3] = field(default_factory=dict)
    neighbours: list[tuple[OOFish, float]] = field(default_factory=list)
    corner_turn: int = 0


class OOSimulation:
    """The per-fish simulation (see the module docstring)."""

    def __init__(self, world: World, profile: SteeringProfile, seed: int = 0) -> None:
        f = world.fish
        self.tank = world.tank.size.tolist()
        self.dt = world.dt
        self.profile = profile
        self.rng = random.Random(seed)
        self.spheres = [
            (V3(*c), float(r))
            for c, r in zip(
                world.obstacles.centres.tolist(), world.obstacles.radii.tolist(), strict=True
            )
        ]
        self.fish = [
            OOFish(
                V3(*f.position[i]),
                V3(*f.velocity[i]),
                V3(*f.forward[i]),
                float(f.mass[i]),
                float(f.max_speed[i]),
                float(f.max_force[i]),
                float(f.radius[i]),
                (float(f.band_low[i]), float(f.band_high[i])),
                V3(*f.provenance[i]),
                V3(*f.wander[i]),
            )
            for i in range(f.n)
        ]
        self.provenance_a = world.provenance_a
        self.scan_radius = profile.neighbour_radius()

    # --- radar: every fish looks at every other fish ---------------------------------
    def radar(self) -> None:
        r = self.scan_radius
        for me in self.fish:
            me.neighbours = []
            for other in self.fish:
                if other is me:
                    continue
                d = (other.pos - me.pos).length()
                if d < r:
                    me.neighbours.append((other, d))

    # --- behaviours --------------------------------------------------------------------
    def containment(self, me: OOFish, e: BehaviourEntry) -> V3:
        base = e.param("feeler_length")
        length = max(base + e.param("look_ahead") * me.vel.length(), 1e-6)
        b = max(base * 0.5, 1e-6)
        tip = me.pos + me.fwd * length
        p = [me.pos.x, me.pos.y, me.pos.z]
        t = [tip.x, tip.y, tip.z]
        out = [0.0, 0.0, 0.0]
        for k in range(3):
            half = self.tank[k] / 2 - me.radius
            qt = t[k] - self.tank[k] / 2
            q = p[k] - self.tank[k] / 2
            tip_r = max(abs(qt) - half, 0.0) * math.copysign(1.0, qt) / length
            body_r = max(abs(q) - (half - b), 0.0) * math.copysign(1.0, q) / b
            ratio = tip_r if abs(tip_r) >= abs(body_r) else body_r
            out[k] = -ratio * me.max_force * e.param("gain")
        return V3(*out)

    def avoidance(self, me: OOFish, e: BehaviourEntry) -> V3:
        length = e.param("min_length") + e.param("look_ahead") * me.vel.length()
        clearance = max(e.param("clearance"), 1e-6)
        best = None
        out = V3()
        for c, big_r in self.spheres:
            local = c - me.pos
            reach = big_r + me.radius + clearance
            dist = local.length()
            if dist < reach:
                out = out + (local * (-1.0 / max(dist, 1e-12))) * (
                    me.max_force * 2.0 * (reach - dist) / clearance
                )
            a = local.dot(me.fwd)
            if a < 0 or a > length + big_r:
                continue
            lat = local - me.fwd * a
            if lat.length() > reach:
                continue
            if best is None or a < best[0]:
                best = (a, lat, big_r, reach)
        if best is not None:
            a, lat, big_r, reach = best
            ld = lat.length()
            side = lat * (-1.0 / ld) if ld > 1e-9 else V3(-me.fwd.z, 0.0, me.fwd.x).normalized()
            prox = length / max(a - big_r, length / 10)
            overlap = (reach - ld) / reach
            out = out + side * (me.max_force * e.param("lateral_gain") * overlap * prox)
            out = out + me.fwd * (-me.max_force * e.param("braking") * prox)
        return out

    def _in_view(self, me: OOFish, e: BehaviourEntry) -> list[tuple[OOFish, float]]:
        r = e.param("radius")
        cos_half = math.cos(math.radians(e.param("fov_deg")) / 2)
        seen = []
        for other, d in me.neighbours:
            if d < r and (d <= 1e-12 or (other.pos - me.pos).dot(me.fwd) >= cos_half * d):
                seen.append((other, d))
        seen.sort(key=lambda pair: pair[1])  # stable: equal distances keep index order
        return seen[: e.param("max_neighbours")]

    def separation(self, me: OOFish, e: BehaviourEntry) -> V3:
        total = V3()
        for other, d in self._in_view(me, e):
            total = total + (me.pos - other.pos) * (1.0 / max(d, 1e-6) ** 2)
        return total * (me.max_force * e.param("radius"))

    def cohesion(self, me: OOFish, e: BehaviourEntry) -> V3:
        seen = self._in_view(me, e)
        if not seen:
            return V3()
        centre = V3()
        for other, _ in seen:
            centre = centre + (other.pos - me.pos)
        return centre * (me.max_force / e.param("radius") / len(seen))

    def alignment(self, me: OOFish, e: BehaviourEntry) -> V3:
        seen = self._in_view(me, e)
        if not seen:
            return V3()
        mean = V3()
        for other, _ in seen:
            mean = mean + other.fwd
        return (mean * (1.0 / len(seen)) - me.fwd) * me.max_force

    def level(self, me: OOFish, e: BehaviourEntry) -> V3:
        h = self.tank[1]
        low = me.band[0] * h
        high = me.band[1] * h
        scale = me.max_force * e.param("gain") / e.param("falloff")
        return V3(0.0, (max(low - me.pos.y, 0.0) - max(me.pos.y - high, 0.0)) * scale, 0.0)

    def wander_force(self, me: OOFish, e: BehaviourEntry) -> V3:
        rate = e.param("rate")
        jitter = V3(self.rng.uniform(-1, 1), self.rng.uniform(-1, 1), self.rng.uniform(-1, 1))
        me.wander = (me.wander + jitter * rate).normalized()
        target = me.fwd * e.param("distance") + me.wander * e.param("radius")
        target.y *= e.param("vertical")
        return target.normalized() * me.max_force

    # --- combiner and integration ----------------------------------------------------
    def steer(self, me: OOFish) -> V3:
        table = {
            "containment": self.containment,
            "obstacle_avoidance": self.avoidance,
            "separation": self.separation,
            "cohesion": self.cohesion,
            "alignment": self.alignment,
            "level": self.level,
            "wander": self.wander_force,
        }
        limit = me.max_force * self.profile.max_force
        total = V3()
        for e in self.profile.behaviours:
            raw = table[e.type](me, e)
            prev = me.acc.get(e.type, V3())
            new = prev + (raw - prev) * e.accumulator
            me.acc[e.type] = new
            add = new * e.weight
            remaining = limit - total.length()
            size = add.length()
            if size < remaining:
                total = total + add
                continue
            total = total + add * (max(remaining, 0.0) / max(size, 1e-300))
            break
        return total

    def step(self) -> None:
        self.radar()
        forces = [self.steer(me) for me in self.fish]
        for me, force in zip(self.fish, forces, strict=True):
            k = me.max_force / me.max_speed
            me.vel = (me.vel + force * (self.dt / me.mass)) * (1.0 / (1.0 + k * self.dt / me.mass))
            disp = me.vel * self.dt
            me.pos = me.pos + disp
            speed = me.vel.length()
            if speed > 1e-4 * me.max_speed:
                me.fwd = me.vel * (1.0 / speed)
            me.prov = disp * self.provenance_a + me.prov * (1.0 - self.provenance_a)

    def positions(self) -> Sequence[tuple[float, float, float]]:
        return [(f.pos.x, f.pos.y, f.pos.z) for f in self.fish]
