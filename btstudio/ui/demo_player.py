"""Help ▸ Demo: play a demo script in the studio's live aquarium.

The script's :class:`~btstudio.scenario.demo_run.DemoDirector` is attached to the
aquarium's source between two steps (on the simulation thread), so its events and its
fast clock land on exact ticks like any user action (they are recorded in the session's
events). A GUI timer reads which chapter plays: the aquarium's announcement banner says
it, and the view follows the chapter's fish with the chapter's overlays on it. When the
script ends (or the user stops it) the banner says so and the view's follow and
overlays are restored.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, QTimer

from btstudio.render.overlay_data import OVERLAYS
from btstudio.scenario.demo_run import DemoDirector
from btstudio.scenario.demo_script import DemoScript, load_demo
from btstudio.yamlio import LoadError

if TYPE_CHECKING:
    from btstudio.engine.session import Session
    from btstudio.ui.aquarium.panel import AquariumPanel

POLL_MS = 150
FINISHED_MS = 6000  # how long "finished" stays in the banner


class DemoPlayer(QObject):
    """Plays one script on an aquarium panel (see the module docstring)."""

    def __init__(self, panel: AquariumPanel, script: DemoScript) -> None:
        super().__init__(panel)
        self.panel = panel
        self.script = script
        self.director: DemoDirector | None = None
        self._shown: tuple[int, int | None] | None = None  # (chapter, fish) on screen
        self._saved_overlays = set(panel.view.selection().enabled)
        self.timer = QTimer(self)
        self.timer.setInterval(POLL_MS)
        self.timer.timeout.connect(self.poll)
        self.clear_timer = QTimer(self)  # a child: it dies with the panel, never fires late
        self.clear_timer.setSingleShot(True)
        self.clear_timer.setInterval(FINISHED_MS)
        self.clear_timer.timeout.connect(lambda: self.panel.announce(None))

    @property
    def playing(self) -> bool:
        return self.timer.isActive()

    def start(self) -> None:
        """Attach the director before the next step and start announcing."""
        self.clear_timer.stop()
        view = self.panel.view
        source = view.source
        if getattr(source, "before_step", "absent") == "absent":
            self.panel.announce("The demo needs the engine session in the aquarium")
            return

        def attach() -> None:
            session: Session = source.session
            self.director = DemoDirector(self.script, session)
            source.before_step = self.director.before_step  # type: ignore[attr-defined]

        view.run_on_source(attach)
        view.set_speed(1.0)
        if not view.playing:
            view.play()
        self.panel.announce(f"Demo '{self.script.name}': starting")
        self.timer.start()

    def stop(self, finished: bool = False) -> None:
        """Detach the director; restore the view; say how the demo ended."""
        self.timer.stop()
        source = self.panel.view.source

        def detach() -> None:
            if hasattr(source, "before_step"):
                source.before_step = None

        self.panel.view.run_on_source(detach)
        view = self.panel.view
        view.follow(False)
        for name in OVERLAYS:
            view.set_overlay(name, name in self._saved_overlays)
        text = f"Demo '{self.script.name}' finished" if finished else "Demo stopped"
        self.panel.announce(text)
        self.clear_timer.start()

    def poll(self) -> None:
        """Show the chapter playing now and follow its fish."""
        director = self.director
        if director is None:
            return
        if director.done:
            self.stop(finished=True)
            return
        chapter = director.chapter
        shown = (director.index, director.followed)
        if chapter is None or shown == self._shown:
            return
        self._shown = shown
        self.panel.announce(director.announcement())
        view = self.panel.view
        for name in OVERLAYS:
            view.set_overlay(name, name in chapter.overlays)
        view.set_scope("selected")
        if director.followed is not None:
            view.select(director.followed)
            view.follow(True)


def start_demo(window: object, path: str | None = None) -> DemoPlayer | None:
    """Help ▸ Demo on ``window``: play ``path`` (default: the shipped tour)."""
    panel: AquariumPanel | None = getattr(window, "aquarium_panel", None)
    show = getattr(window, "show_message", print)
    if panel is None:
        show("The demo plays in the aquarium: open the aquarium panel first")
        return None
    old: DemoPlayer | None = getattr(window, "demo_player", None)
    if old is not None and old.playing:
        old.stop()
    try:
        script = load_demo(path)
    except LoadError as exc:
        show(exc.lines()[0])
        return None
    player = DemoPlayer(panel, script)
    window.demo_player = player  # type: ignore[attr-defined]
    player.start()
    return player
