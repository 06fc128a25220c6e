"""The aquarium panel: the 3D view plus its toolbar, a self-contained widget to place.

Toolbar: play/pause, single step, speed (×0.25 … ×16, as fast as possible), time of
day, skip ahead N s, and the measured readout (achieved simulated seconds per wall
second and frames per second; it says so when the simulation cannot keep up); tools
(select / feed / tap) and what Feed drops (flakes / pellets; a click past the live-food
limit is refused and the line under the view says why), camera presets and follow,
overlay toggles, the overlay scope (selected fish / its species / all). When the
behaviour trees could not be started, the panel says so in a warning line above the view
(the fish then swim under their default steering). :func:`install` places the panel into
the studio's ``MainWindow`` and forwards fish selection to the tree canvas.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QAction, QActionGroup, QGuiApplication, QKeySequence
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QLabel,
    QMenu,
    QSpinBox,
    QToolBar,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from btstudio.engine.aquarium_source import AquariumSource
from btstudio.render.camera import PRESETS
from btstudio.render.overlay_data import OVERLAYS
from btstudio.sim.food import FOOD_KINDS
from btstudio.ui.aquarium.session_source import SessionSource
from btstudio.ui.aquarium.sim_loop import SPEEDS
from btstudio.ui.aquarium.view import TOOLS, AquariumView

if TYPE_CHECKING:
    from btstudio.ui.aquarium.studio_link import StudioLink
    from btstudio.ui.main_window import MainWindow

READOUT_MS = 250
STATUS_STYLE = "color: #9ab; padding: 1px 6px;"
OVERLAY_TITLES = {
    "radar": "Radar cones",
    "feelers": "Containment feelers",
    "avoidance": "Avoidance cylinder + threat",
    "bender": "Curve bender (points, path, spheres)",
    "forces": "Steering forces",
    "velocity": "Velocity",
    "depth": "Depth band",
    "provenance": "Provenance vector",
    "target": "Current target",
    "labels": "Labels (action, needs)",
    "rest": "Rest places",
}


class AquariumPanel(QWidget):
    """The view with its toolbar (see the module docstring)."""

    def __init__(
        self,
        source: AquariumSource | None = None,
        parent: QWidget | None = None,
        threaded: bool = False,
    ) -> None:
        super().__init__(parent)
        view_class: type[AquariumView] = AquariumView
        if QGuiApplication.platformName() == "offscreen":  # no GL context for a QOpenGLWidget
            from btstudio.ui.aquarium.image_view import ImageAquariumView

            view_class = ImageAquariumView  # type: ignore[assignment]  # same controls
        self.view = view_class(
            source if source is not None else default_source(), self, threaded=threaded
        )
        self.link: StudioLink | None = None
        # two rows, so the panel stays usable in a narrow dock: run controls, then tools/view
        self.toolbar = QToolBar("Aquarium", self)
        self.toolbar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        self.view_bar = QToolBar("Aquarium view", self)
        self.view_bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        self.actions_by_name: dict[str, QAction] = {}
        self._build_toolbar()
        self.status = QLabel("", self)
        self.status.setStyleSheet(STATUS_STYLE)
        self.status.setWordWrap(True)  # a refusal's reason is a sentence
        self.problem = QLabel(self.view.source.problem or "", self)
        self.problem.setWordWrap(True)
        self.problem.setStyleSheet("background: #5a3a10; color: #ffd9a0; padding: 3px 6px;")
        self.problem.setVisible(self.view.source.problem is not None)
        self.announcement = QLabel("", self)  # what a playing demo announces
        self.announcement.setObjectName("aquarium.announcement")
        self.announcement.setWordWrap(True)
        self.announcement.setStyleSheet(
            "background: #12344d; color: #e6f4ff; font-weight: bold; padding: 4px 8px;"
        )
        self.announcement.setVisible(False)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.toolbar)
        layout.addWidget(self.view_bar)
        layout.addWidget(self.announcement)
        layout.addWidget(self.problem)
        layout.addWidget(self.view, 1)
        layout.addWidget(self.status)
        self.view.fishSelected.connect(self._on_selected)
        self.view.feedRefused.connect(self._on_feed_refused)
        self._status_calm = QTimer(self)
        self._status_calm.setSingleShot(True)
        self._status_calm.setInterval(6000)
        self._status_calm.timeout.connect(lambda: self.status.setStyleSheet(STATUS_STYLE))
        self.readout_timer = QTimer(self)
        self.readout_timer.setInterval(READOUT_MS)
        self.readout_timer.timeout.connect(self.update_readout)
        self.readout_timer.start()

    def _action(
        self,
        name: str,
        text: str,
        slot,
        checkable: bool = False,
        shortcut: str | None = None,
        tip: str | None = None,
    ) -> QAction:
        action = QAction(text, self)
        action.setCheckable(checkable)
        if shortcut:
            action.setShortcut(QKeySequence(shortcut))
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        if tip:
            action.setToolTip(tip)
        action.triggered.connect(slot)
        self.actions_by_name[name] = action
        return action

    def _build_toolbar(self) -> None:
        tb, view = self.toolbar, self.view
        play = self._action(
            "play",
            "Pause" if view.playing else "Play",
            self._toggle_play,
            shortcut="Space",
            tip="Play / pause",
        )
        tb.addAction(play)
        tb.addAction(
            self._action("step", "Step", view.step_once, shortcut=".", tip="One simulation step")
        )
        self.speed = QComboBox(self)
        for speed in SPEEDS:
            self.speed.addItem("as fast as possible" if speed is None else f"×{speed:g}", speed)
        self.speed.setCurrentIndex(SPEEDS.index(1.0))
        self.speed.currentIndexChanged.connect(lambda i: view.set_speed(SPEEDS[i]))
        view.speedChanged.connect(self._show_speed)
        view.playingChanged.connect(self._show_playing)
        self.speed.setToolTip("Requested simulation speed (the readout shows what is reached)")
        tb.addWidget(self.speed)
        self.hour = QDoubleSpinBox(self)
        self.hour.setRange(0.0, 23.75)
        self.hour.setSingleStep(0.5)
        self.hour.setDecimals(2)
        self.hour.setSuffix(" h")
        self.hour.setValue(float(view.source.hour))
        self.hour.setToolTip("Time of day (the light and the fish's schedule follow)")
        self.hour.setKeyboardTracking(False)
        self.hour.valueChanged.connect(view.set_time_of_day)
        tb.addWidget(self.hour)
        self.skip_seconds = QSpinBox(self)
        self.skip_seconds.setRange(1, 86400)
        self.skip_seconds.setValue(60)
        self.skip_seconds.setSuffix(" s")
        self.skip_seconds.setToolTip("Simulated seconds to skip ahead")
        tb.addAction(
            self._action(
                "skip",
                "Skip ahead",
                lambda: view.skip_ahead(float(self.skip_seconds.value())),
                tip="Run the chosen simulated seconds headless-fast, then resume the view",
            )
        )
        tb.addWidget(self.skip_seconds)
        tb.addSeparator()
        self.readout = QLabel("", self)
        self.readout.setToolTip("Measured: simulated seconds per wall second, frames per second")
        self.readout.setStyleSheet("color: #9cd; padding: 0 6px;")
        tb.addWidget(self.readout)
        row1, tb = tb, self.view_bar
        group = QActionGroup(self)
        for tool, text, tip in (
            ("select", "Select", "Click a fish to select it"),
            ("feed", "Feed", "Click to drop food on the surface"),
            ("tap", "Tap", "Click the glass to knock (Shift hard, Ctrl gentle)"),
        ):
            action = self._action(
                f"tool.{tool}",
                text,
                lambda _=False, t=tool: view.set_tool(t),
                checkable=True,
                tip=tip,
            )
            group.addAction(action)
            tb.addAction(action)
            if tool == "feed":
                tb.addWidget(self._feed_kind_box())
        self.actions_by_name["tool.select"].setChecked(True)
        tb.addSeparator()
        camera = QMenu("Camera", self)
        for name in PRESETS:
            camera.addAction(
                self._action(
                    f"camera.{name}",
                    name.replace("_", " ").title(),
                    lambda _=False, n=name: view.set_preset(n),
                )
            )
        follow = self._action(
            "follow", "Follow selected", lambda on: view.follow(on), checkable=True, shortcut="F"
        )
        camera.addSeparator()
        camera.addAction(follow)
        tb.addWidget(self._menu_button("Camera", camera))
        overlays = QMenu("Overlays", self)
        for name in OVERLAYS:
            overlays.addAction(
                self._action(
                    f"overlay.{name}",
                    OVERLAY_TITLES.get(name, name),
                    lambda on, n=name: view.set_overlay(n, on),
                    checkable=True,
                )
            )
        overlays.addSeparator()
        scope_group = QActionGroup(self)
        for scope, text in (
            ("selected", "Show for the selected fish"),
            ("species", "Show for its species"),
            ("all", "Show for all fish"),
        ):
            action = self._action(
                f"scope.{scope}", text, lambda _=False, sc=scope: view.set_scope(sc), checkable=True
            )
            scope_group.addAction(action)
            overlays.addAction(action)
        self.actions_by_name["scope.selected"].setChecked(True)
        tb.addWidget(self._menu_button("Overlays", overlays))
        row1.addAction(
            self._action(
                "fps", "FPS", self._toggle_fps, checkable=True, tip="Show frame rate and time split"
            )
        )
        assert set(TOOLS) == {"select", "feed", "tap"}

    def _feed_kind_box(self) -> QComboBox:
        """What the Feed tool drops; choosing a kind also picks the Feed tool."""
        box = QComboBox(self)
        box.setObjectName("aquarium.feed_kind")
        for kind in FOOD_KINDS:
            box.addItem(kind.title(), kind)
        box.setToolTip(
            "What Feed drops: flakes float on the surface for surface feeders, then sink "
            "slowly; pellets sink to the ground for bottom feeders"
        )
        box.setCurrentIndex(FOOD_KINDS.index(self.view.feed_kind))

        def chosen(index: int) -> None:
            self.view.feed_kind = FOOD_KINDS[index]
            self.view.set_tool("feed")
            self.actions_by_name["tool.feed"].setChecked(True)

        box.activated.connect(chosen)
        self.feed_kind = box
        return box

    def _on_feed_refused(self, why: str) -> None:
        self.status.setText(why)
        self.status.setStyleSheet("color: #ffc070; padding: 1px 6px;")
        self._status_calm.start()  # back to the normal colour in a few seconds

    def _menu_button(self, text: str, menu: QMenu) -> QToolButton:
        button = QToolButton(self)
        button.setText(text)
        button.setMenu(menu)
        button.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        return button

    def _toggle_play(self) -> None:
        if self.actions_by_name["play"].text() == "Pause":  # what was last asked
            self.view.pause()
        else:
            self.view.play()

    def _show_playing(self, playing: bool) -> None:
        """The play action offers the opposite of what the view was last asked to do."""
        self.actions_by_name["play"].setText("Pause" if playing else "Play")

    def _show_speed(self, speed: float | None) -> None:
        """The speed box shows the speed the view was last asked for (without asking
        again); a speed not in the list leaves it as it is."""
        if speed in SPEEDS and self.speed.currentIndex() != SPEEDS.index(speed):
            blocked = self.speed.blockSignals(True)
            self.speed.setCurrentIndex(SPEEDS.index(speed))
            self.speed.blockSignals(blocked)

    def update_readout(self) -> None:
        """Show the measured speed and frame rate (polled by a timer)."""
        self.readout.setText(self.view.readout())
        error = self.view.loop.error
        if error is not None and not self.problem.isVisible():
            self.problem.setText(f"simulation stopped: {type(error).__name__}: {error}")
            self.problem.setVisible(True)

    def announce(self, text: str | None) -> None:
        """Show ``text`` in the banner above the aquarium (``None`` hides it)."""
        self.announcement.setText(text or "")
        self.announcement.setVisible(bool(text))

    def _toggle_fps(self, on: bool) -> None:
        self.view.show_fps = on
        self.view.update()

    def _on_selected(self, index: int) -> None:
        if index < 0:
            self.status.setText("")
            return
        self.status.setText(f"Selected fish {self.view.source.describe_fish(index)}")


def default_source(tree: str | None = None) -> SessionSource:
    """The engine session on the project's aquarium and trees.

    When the trees cannot be loaded (e.g. the default tree file is missing or invalid)
    the session runs steering-only and its ``problem`` says why; the panel shows it.
    """
    return SessionSource.from_files(tree=tree, fallback=True)


def install(
    window: MainWindow, source: AquariumSource | None = None, threaded: bool = True
) -> AquariumPanel:
    """Dock an aquarium panel into the studio's main window and wire it to the editor.

    Selection goes to ``window.select_fish(index)`` (the tree canvas then highlights the
    fish's running nodes through ``window.fish_source.running_path``); edits of the front
    document are hot-reloaded into the running session (:mod:`.studio_link`). With
    ``threaded`` (the default) the simulation runs on its own thread, so the editor never
    waits for a step.
    """
    from btstudio.ui.aquarium.studio_link import StudioLink

    source = source if source is not None else default_source()
    panel = AquariumPanel(source, threaded=threaded)
    window.add_dock(panel, "Aquarium", Qt.DockWidgetArea.RightDockWidgetArea)
    window.fish_source = source
    panel.view.fishSelected.connect(lambda i: window.select_fish(None if i < 0 else i))
    panel.link = StudioLink(window, source, panel.view.run_on_source)
    if source.problem is not None:
        window.show_message(f"aquarium: {source.problem}")
    window.aquarium_panel = panel  # the debugger dock drives this panel's session
    return panel
