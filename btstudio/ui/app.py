"""Starting the studio: the QApplication, the theme, the default tree, recovery."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Sequence
from pathlib import Path

from PySide6.QtWidgets import QApplication

from btstudio.project_files import TREES_DIR
from btstudio.ui import theme
from btstudio.ui.main_window import APPLICATION, ORGANISATION, MainWindow

DEFAULT_TREE = "schooling_fish.yaml"  # the tetra school: most of the default aquarium


def application() -> QApplication:
    """The one QApplication (created on first use) with the studio's theme."""
    app = QApplication.instance()
    if not isinstance(app, QApplication):
        app = QApplication(sys.argv[:1])
        app.setOrganizationName(ORGANISATION)
        app.setApplicationName(APPLICATION)
        theme.apply_dark_palette(app)
    if app.platformName() == "offscreen":
        _headless_gl()
    return app


def _headless_gl() -> None:
    """On Qt's offscreen platform the aquarium renders through EGL (``image_view``):
    choose PyOpenGL's platform before anything imports OpenGL."""
    from btstudio.ui.gl.platform import PlatformError, use_egl

    # OpenGL already on another platform: the aquarium dock then says it is unavailable
    with contextlib.suppress(PlatformError):
        use_egl()


def default_tree(trees_dir: Path) -> Path | None:
    """``trees/schooling_fish.yaml``, else the first tree in ``trees/``, else None."""
    preferred = trees_dir / DEFAULT_TREE
    if preferred.is_file():
        return preferred
    found = sorted(trees_dir.glob("*.yaml")) if trees_dir.is_dir() else []
    return found[0] if found else None


def find_trees_dir() -> Path:
    """``trees/`` in the working directory, else the shipped one."""
    here = Path.cwd() / "trees"
    if here.is_dir():
        return here
    return TREES_DIR


def dock_aquarium(window: MainWindow) -> bool:
    """Dock the live 3D aquarium (``btstudio.ui.aquarium``) into ``window``.

    Returns False (and says why in the status bar) when it cannot be shown, e.g. on a
    machine without OpenGL; the editor works without it.
    """
    try:
        from btstudio.ui.aquarium.panel import install

        panel = install(window)
    except Exception as exc:  # noqa: BLE001 - any GL/driver failure must not stop the editor
        window.show_message(f"aquarium view unavailable: {type(exc).__name__}: {exc}")
        return False
    from btstudio.ui.debugger import install as install_debugger
    from btstudio.ui.steering_live import LiveFeed

    install_debugger(window, panel)  # step-debugging the session the aquarium runs
    from btstudio.ui.timetravel import install as install_time_travel

    install_time_travel(window, panel)  # always-on recording, rewind, fish inspector
    window.breakpoints.attach(panel.view.source, panel.view.run_on_source)
    window.steering_feed = LiveFeed(  # the steering table's live column
        window,
        panel.view.source,
        panel.view.run_on_source,
        window.steering.set_live,
        window.steering.isVisible,
    )
    if getattr(panel.view.source, "session", None) is not None:
        from btstudio.ui.run_on import RunOn

        window.run_on = RunOn(
            window, panel.view.source, panel.view.run_on_source, window.split.header
        )
    return True


def build_window(paths: Sequence[str | Path] = (), with_aquarium: bool = True) -> MainWindow:
    """The main window with ``paths`` open (default tree, or a new document)."""
    application()
    window = MainWindow()
    from btstudio.ui.scenarios_panel import install as install_scenarios

    install_scenarios(window, lambda path, tick: open_recording_in(window, path, tick))
    if with_aquarium:
        dock_aquarium(window)
    opened = [window.open_file(p) for p in paths]
    if not any(opened):
        tree = default_tree(find_trees_dir())
        if tree is None or window.open_file(tree) is None:
            window.new_document()
    return window


def open_recording_in(window: MainWindow, path: str | Path, at_tick: int | None = None) -> bool:
    """Show a recording in the window's aquarium (at ``at_tick``, else its focus)."""
    travel = getattr(window, "time_travel", None)
    if travel is None:
        window.show_message(f"cannot open {path}: the aquarium runs no engine session")
        return False
    from btstudio.ui.timetravel import open_recording

    return open_recording(window, travel, str(path), at_tick)


def run_studio(
    paths: Sequence[str | Path] = (),
    recording: str | Path | None = None,
    demo: str | Path | None = None,
) -> int:
    """Open the studio (showing ``recording`` at its focus tick when given, or playing the
    ``demo`` script) and run the event loop; returns the exit code."""
    app = application()
    window = build_window(paths)
    if recording is not None:
        open_recording_in(window, recording)
    window.show()
    if demo is not None:
        from btstudio.ui.demo_player import start_demo

        start_demo(window, str(demo))
    else:
        window.offer_recovery()
    return int(app.exec())
