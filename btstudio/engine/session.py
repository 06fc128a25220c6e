"""The engine session: world + one shared tree per tree file + steering + animation.

A :class:`Session` advances the aquarium in fixed steps of ``dt``::

    session = Session.from_files("resources/aquariums/community.yaml", seed=3)
    session.drop_food([0.6, 0.45, 0.2])        # user events, recorded with their tick
    session.tap_glass([0.3, 0.25, 0.45], strength=1.5)
    for _ in range(300):
        session.step()                          # trees -> steering -> physics -> needs -> anim
    session.world.fish.position                 # arrays for the view
    session.pose_of_species(0)                  # animation pose (joints, frames, fins)
    session.action_of(fish)                     # id of the leaf a fish is running
    session.fish_world.needs.hunger             # hunger / stress / fatigue arrays

One step (ARCHITECTURE.md "Intents, then physics") has three phases
(:mod:`btstudio.engine.session_step`): :meth:`Session.start_step` applies the pending
user events and refreshes perception (threats felt now, fresh spatial caches); every
tree ticks all its fish (leaves write intents: steering profile, targets, speed
factor); :meth:`~btstudio.engine.session_step.SessionStep.finish` has the steering
system compute each fish's force from its profile, the world integrate and move food
and clock, needs advance and locomotion follow the new positions. A step debugger
(:class:`~btstudio.engine.session_debugger.SessionDebugger`) drives the same phases.
Randomness comes from the world's one seeded generator and the trees' seeded
per-agent streams: the same seed and events give the same run.

``steering_only=True`` runs no trees and no needs: every fish swims under its species'
default steering profile (``btstudio sim --steering-only``, and what the studio shows,
with the reason, when the trees cannot be loaded).

A leaf that raises returns ERROR for that fish only (the bt runtime isolates it); the
errors are collected in :attr:`Session.errors` and the simulation goes on.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

import numpy as np

from btstudio.anim.locomotion import FishBlock, Locomotion, Pose
from btstudio.bt.context import LeafError
from btstudio.bt.runner import TickSummary
from btstudio.doc.tree_data import TreeData
from btstudio.engine.session_stats import SessionStats
from btstudio.engine.session_step import SessionStep, StepDriver
from btstudio.engine.tree_log import SessionLog
from btstudio.engine.tree_slot import TreeSlot
from btstudio.engine.user_events import UserEvent
from btstudio.fish.fish_world import FishWorld
from btstudio.fish.species import Species, species_physics
from btstudio.fish.start_needs import apply_start_levels
from btstudio.registry import Registry
from btstudio.sim.aquarium import Aquarium
from btstudio.sim.radar import Radar
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug
from btstudio.steering.defaults import assign_default_profiles, default_profiles
from btstudio.steering.system import SteeringSystem
from btstudio.yamlio import limits

DEFAULT_TREE = "community_fish"


class Session:
    """A running aquarium (see the module docstring)."""

    def __init__(
        self,
        aquarium: Aquarium,
        species: Mapping[str, Species],
        trees: Mapping[str, TreeData],
        *,
        registry: Registry | None = None,
        seed: int | None = None,
        fish_count: int | None = None,
        tree_for: Mapping[str, str] | None = None,
        default_tree: str = DEFAULT_TREE,
        events: Iterable[UserEvent] = (),
        animate: bool = True,
        radar_method: str = "kdtree",
        steering_only: bool = False,
    ) -> None:
        if registry is None:
            from btstudio.engine.node_types import make_registry

            registry = make_registry()
        self.registry = registry
        self.aquarium = aquarium
        self.seed = aquarium.seed if seed is None else int(seed)
        physics = {name: species_physics(sp) for name, sp in species.items()}
        self.world = World.from_aquarium(aquarium, self.seed, fish_count, physics)
        self.species = [species[s.name] for s in self.world.species]
        self.steering_only = bool(steering_only)
        # without trees nothing reads the fish layer's state: it must not draw numbers
        # from the world's generator either (spawn consumes none), so the run is the
        # plain steering run
        fish_rng = self.world.rng.spawn(1)[0] if self.steering_only else self.world.rng
        self.fish_world = FishWorld(self.world, self.species, fish_rng)
        apply_start_levels(self.fish_world.needs, aquarium.population)
        self.steering = SteeringSystem(default_profiles(), Radar(method=radar_method))
        assign_default_profiles(self.world, self.steering)
        self.trees: dict[str, TreeSlot] = {}
        self.tree_of_species: list[str] = []
        overrides = dict(tree_for or {})
        for sp in [] if self.steering_only else self.species:
            name = overrides.get(sp.name) or sp.tree or default_tree
            if name not in trees:
                raise KeyError(f"species '{sp.name}' runs tree '{name}', which is not loaded")
            self.tree_of_species.append(name)
        for name in dict.fromkeys(self.tree_of_species):
            members = [i for i, t in enumerate(self.tree_of_species) if t == name]
            fish = np.flatnonzero(np.isin(self.world.fish.species, members))
            self.trees[name] = TreeSlot(
                trees[name], registry, fish, self.fish_world, self.steering, self.seed
            )
        self.pending: list[UserEvent] = sorted(events, key=lambda e: e.tick)
        self.events: list[UserEvent] = []  # everything that happened, for replay
        self.food_refused: list[str] = []  # pending drops refused at the live-food limit
        self.reloads: list[tuple[int, TreeData]] = []  # (tick, tree) hot reloads, for replay
        self.step_listeners: list[Callable[[], None]] = []  # after each step (recorders)
        self.errors: list[tuple[str, LeafError]] = []
        self.stats = SessionStats(self.world, self.fish_world, self.trees.values())
        self.log = SessionLog()  # the trees' Log records, per fish (bounded)
        self.last_debug: StepDebug | None = None
        self.debugger: StepDriver | None = None  # a step debugger, when one is attached
        self.animate = animate
        self.animation: Locomotion | None = None  # every fish, one pass per step
        self.locomotion: list[FishBlock] = []  # its rows per species
        self.pose: Pose | None = None  # the population's pose of the last step
        self._species_rows: list[np.ndarray] = []
        self._anim_rows = np.zeros(0, dtype=np.int64)
        self._anim_direct: bool | None = None  # _anim_rows is every fish in order (a cache)
        if animate:
            self._build_locomotion()

    # -- construction from files ----------------------------------------------------

    @classmethod
    def from_files(
        cls,
        aquarium_path: str | Path | None = None,
        *,
        species_dir: str | Path | None = None,
        trees_dir: str | Path | None = None,
        tree_path: str | Path | None = None,
        **kwargs: object,
    ) -> Session:
        """Load aquarium, species and tree files (defaults: the project's own); with
        ``steering_only=True`` no tree is loaded."""
        from btstudio.engine.loading import load_session_inputs, load_world_inputs

        if kwargs.get("steering_only"):
            aquarium, species = load_world_inputs(aquarium_path, species_dir)
            return cls(aquarium, species, {}, **kwargs)  # type: ignore[arg-type]
        aquarium, species, trees, tree_for = load_session_inputs(
            aquarium_path, species_dir, trees_dir, tree_path
        )
        if tree_for:
            kwargs.setdefault("tree_for", tree_for)
        return cls(aquarium, species, trees, **kwargs)  # type: ignore[arg-type]

    def _build_locomotion(self) -> None:
        """One Locomotion for every fish, species after species (each species one
        contiguous block, so its pose is a view of the population's). Animation draws
        from a child of the world's generator (``spawn`` consumes no numbers), so turning
        animation on or off never changes the simulation itself."""
        f = self.world.fish
        anim_rng = self.world.rng.spawn(1)[0]
        self._species_rows = [np.flatnonzero(f.species == s) for s in range(len(self.species))]
        for s, sp in enumerate(self.species):
            rows = self._species_rows[s]
            if self.animation is None:
                self.animation = Locomotion(sp.spine, sp.fins, anim_rng)
            idx = self.animation.add_fish(
                f.body_length[rows], self.snouts(rows), f.forward[rows], sp.spine, sp.fins
            )
            start = int(idx[0]) if idx.size else self.animation.n_fish
            self.locomotion.append(
                FishBlock(self.animation, start, start + idx.size, sp.spine.segments)
            )
        self._anim_rows = np.concatenate([np.zeros(0, np.int64), *self._species_rows])
        self._anim_direct = None

    # -- user events ------------------------------------------------------------------

    @property
    def tick(self) -> int:
        """Steps done so far."""
        return self.world.clock.tick

    @property
    def time(self) -> float:
        return self.world.clock.time

    def drop_food(
        self, point: Iterable[float], count: int = 5, kind: str = "pellets"
    ) -> str | None:
        """Drop ``count`` items of food ``kind`` at ``point`` now (flakes float on the
        surface above it, pellets sink from it). Returns why the drop was refused (the
        live-food limit), or None when it happened."""
        p = tuple(float(c) for c in point)
        event = UserEvent(self.tick, "drop_food", (p[0], p[1], p[2]), count=int(count), kind=kind)
        why = self.world.food.refusal(event.count)
        if why is None:
            self._apply(event)
        return why

    def tap_glass(self, point: Iterable[float], strength: float = 1.0) -> str | None:
        """Knock on the glass at ``point``: fish within reach flee from the next tick on.

        A strength outside :data:`~btstudio.yamlio.limits.TAP_STRENGTH` (NaN included) is
        refused as an events file refuses it: returns that one-line reason, else ``None``.
        """
        value = float(strength)
        why = limits.check(value, limits.TAP_STRENGTH, "tap strength")
        if why is not None:
            return why
        p = tuple(float(c) for c in point)
        self._apply(UserEvent(self.tick, "tap", (p[0], p[1], p[2]), strength=value))
        return None

    def _apply(self, event: UserEvent) -> None:
        if event.type == "drop_food":
            why = self.world.food.refusal(event.count)
            if why is not None:  # only when user drops add to an events file's food
                self.food_refused.append(f"t={self.time:.2f} s: {why}")
                return
            self.world.drop_food(list(event.point), event.count, event.kind)
        elif event.type == "tap":
            self.fish_world.threats.tap(self.time, event.point, event.strength)
        else:  # pragma: no cover - UserEvent types are checked when parsed
            raise ValueError(f"unknown event type {event.type!r}")
        self.events.append(event)

    # -- stepping -----------------------------------------------------------------------

    def step(self, debug: bool = False) -> StepDebug | None:
        """Advance one fixed step; with ``debug`` also keep the steering debug record.

        With a step debugger attached (``SessionDebugger.attach(session)``) the step runs
        through it and may return *paused* (``self.debugger.paused``), the rest of the step
        left to the debugger's ``resume`` / ``step_node`` / ``step_tick``.
        """
        if self.debugger is not None:
            return self.debugger.step(debug)
        step = self.start_step(debug)
        dt = self.world.dt
        while (slot := step.next_tree) is not None:
            step.tree_ticked(slot.tick(dt))
        return step.finish()

    def start_step(self, debug: bool = False) -> SessionStep:
        """The first phase of a step: due user events, then fresh perception. Returns the
        step, whose trees tick next (:mod:`btstudio.engine.session_step`)."""
        while self.pending and self.pending[0].tick <= self.tick:
            self._apply(self.pending.pop(0))
        if not self.steering_only:
            self.fish_world.begin_step()
        return SessionStep(list(self.trees.values()), self._tree_ticked, self._finish_step, debug)

    def _tree_ticked(self, slot: TreeSlot, summary: TickSummary) -> None:
        """Book-keeping after one tree ticked: its leaf errors and the statistics."""
        self.errors.extend((slot.name, e) for e in slot.runner.drain_errors())
        self.log.collect(slot.name, slot)
        self.stats.record(slot, summary)

    def _finish_step(self, debug: bool) -> StepDebug | None:
        """The last phase of a step (after every tree ticked): steering, physics, needs,
        animation."""
        force, record = self.steering.forces(self.world, debug)
        self.world.integrate(force)
        self.world.advance()
        if not self.steering_only:
            self.fish_world.end_step()
        self.last_debug = record
        if self.animate:
            self._animate()
        for listener in self.step_listeners:
            listener()
        return record

    def detach_debugger(self) -> None:
        """Finish a paused step and tick the trees directly again."""
        if self.debugger is not None:
            self.debugger.close()
            self.debugger = None

    def run(self, seconds: float) -> None:
        """Step for ``seconds`` of simulated time."""
        for _ in range(int(round(seconds / self.world.dt))):
            self.step()

    def set_time_of_day(self, hour: float) -> None:
        """Make it ``hour`` o'clock now (the light and the fish's active hours follow);
        simulated time itself does not jump."""
        clock = self.world.clock
        clock.start_hour = (float(hour) - 24.0 * clock.time / clock.day_length) % 24.0

    def steering_debug(self) -> StepDebug | None:
        """The steering debug record of the current state (the last step's when it kept
        one), computed without changing the run."""
        record = self.last_debug
        if record is not None and record.n == self.world.fish.n:
            return record
        world = self.world
        fish, rng_state = world.fish.copy(), world.rng.bit_generator.state
        record = self.steering.forces(world, debug=True)[1]
        world.fish, world.rng.bit_generator.state = fish, rng_state  # leave the run untouched
        self.last_debug = record
        return record

    def snouts(self, rows: np.ndarray) -> np.ndarray:
        """Snout positions (joint 0 of the spine) of the fish ``rows``."""
        f = self.world.fish
        return f.position[rows] + f.forward[rows] * (0.5 * f.body_length[rows])[:, None]

    def _animate(self) -> None:
        if self.animation is None or not self._anim_rows.size:
            return
        f, rows = self.world.fish, self._anim_rows  # a fish's species never changes
        display = self.fish_world.display  # fins spread in displays and courtship
        direct = getattr(self, "_anim_direct", None)  # a cache (HASH_SKIP)
        if direct is None:
            direct = self._anim_direct = bool(np.array_equal(rows, np.arange(f.n)))
        if direct and rows.size == f.n:
            # the usual layout (species in contiguous world rows): no gathers; the snout
            # is the same sum as snouts() makes
            snout = f.forward * (0.5 * f.body_length)[:, None]
            snout += f.position
            self.pose = self.animation.update(
                snout, f.velocity, f.forward, self.world.dt, display=display
            )
            return
        self.pose = self.animation.update(
            self.snouts(rows),
            f.velocity[rows],
            f.forward[rows],
            self.world.dt,
            display=display[rows],
        )

    # -- what the view reads ----------------------------------------------------------

    def pose_of_species(self, species: int) -> Pose | None:
        """The latest animation pose of the fish of species ``species`` (world order)."""
        if self.pose is None:
            return None
        return self.locomotion[species].pose(self.pose)  # views, cut when asked for

    def slot_of_fish(self, fish: int) -> tuple[TreeSlot, int]:
        """The tree slot a fish runs and its agent index there."""
        for slot in self.trees.values():
            hit = np.flatnonzero(slot.fish == fish)
            if hit.size:
                return slot, int(hit[0])
        raise IndexError(f"no fish {fish}")

    def action_of(self, fish: int) -> str | None:
        """Id of the leaf the fish is running (or ran last tick), ``None`` before any tick."""
        slot, agent = self.slot_of_fish(fish)
        return slot_action(slot, agent)

    def actions(self) -> list[str | None]:
        """:meth:`action_of` for every fish (vectorised per tree)."""
        out: list[str | None] = [None] * self.world.fish.n
        for slot in self.trees.values():
            for fish, action in zip(slot.fish.tolist(), slot_actions(slot), strict=True):
                out[fish] = action
        return out

    def needs_of(self, fish: int) -> dict[str, float]:
        n = self.fish_world.needs
        return {
            "hunger": float(n.hunger[fish]),
            "stress": float(n.stress[fish]),
            "fatigue": float(n.fatigue[fish]),
        }

    # -- hot reload ---------------------------------------------------------------------

    def reload_tree(self, data: TreeData) -> list[str]:
        """Swap in an edited tree by name, keeping per-agent state by node id.

        Returns the ids of nodes that vanished (their agents were reset). While a
        debugger is paused inside a step, the swap waits for the end of that step (and
        returns ``[]``), so the pause location stays valid.
        """
        slot = self.trees.get(data.name)
        if slot is None:
            raise KeyError(
                f"no tree '{data.name}' runs in this session (running: {', '.join(self.trees)})"
            )
        if self.debugger is not None and self.debugger.in_step:
            # the paused tick keeps its tree; the edit takes over when the step ends
            self.debugger.after_step(lambda: self.reload_tree(data))
            return []
        vanished = slot.reload(data)
        self.reloads.append((self.tick, slot.data))
        self.stats.tree_changed(slot)
        if self.debugger is not None:
            self.debugger.after_reload(slot)
        return vanished

    def assign_tree(
        self, data: TreeData, fish: Iterable[int] = (), species: Iterable[str] = ()
    ) -> dict[str, list[int]]:
        """Run ``data`` on ``fish`` / all fish of ``species`` from now on (the studio's
        "Run on"; see :mod:`btstudio.engine.tree_assignment`). Returns fish per tree."""
        from btstudio.engine.tree_assignment import assign_tree

        return assign_tree(self, data, fish, species)

    def reload_included(self, path: str | Path, data: TreeData) -> dict[str, list[str]]:
        """Swap in an edited tree file that running trees include (SubTree, FORMATS.md
        §2.1): every tree using ``path`` is rebuilt, keeping state by prefixed node id.
        Returns the ids of vanished nodes by tree name (trees not using it are absent)."""
        if self.debugger is not None and self.debugger.in_step:
            self.debugger.after_step(lambda: self.reload_included(path, data))
            return {}
        out: dict[str, list[str]] = {}
        for name, slot in self.trees.items():
            if slot.uses(path):
                out[name] = slot.reload_included(path, data)
                self.stats.tree_changed(slot)
                if self.debugger is not None:
                    self.debugger.after_reload(slot)
        return out


def slot_action(slot: TreeSlot, agent: int) -> str | None:
    """The running leaf of ``agent`` in ``slot``, else the last leaf it visited."""
    tree = slot.tree
    running = slot.runner.state.running[:, agent]
    leaves = [n for n in tree.nodes if not n.children]
    for node in reversed(leaves):
        if running[node.index]:
            return node.id
    summary = slot.runner.last_summary
    if summary is None:
        return None
    column = summary.node_status[:, agent]
    visited = [n for n in leaves if column[n.index]]
    return visited[-1].id if visited else None


def slot_actions(slot: TreeSlot) -> list[str | None]:
    """:func:`slot_action` for every agent of ``slot`` at once."""
    tree = slot.tree
    leaves = np.array([n.index for n in tree.nodes if not n.children], dtype=np.intp)
    ids = [tree.nodes[i].id for i in leaves]
    agents = slot.runner.state.count
    if not leaves.size or not agents:
        return [None] * agents
    running = slot.runner.state.running[leaves]
    summary = slot.runner.last_summary
    visited = (summary.node_status[leaves] != 0) if summary is not None else np.zeros_like(running)
    last = len(leaves) - 1
    run_at = np.where(running.any(axis=0), last - np.argmax(running[::-1], axis=0), -1)
    vis_at = np.where(visited.any(axis=0), last - np.argmax(visited[::-1], axis=0), -1)
    pick = np.where(run_at >= 0, run_at, vis_at)
    return [ids[i] if i >= 0 else None for i in pick.tolist()]
