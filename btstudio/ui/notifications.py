"""Notices: status messages that matter, shown inside the window and kept until resolved.

A transient message ("saved x.yaml") goes to the status bar and fades. A *notice* — the
hot reload was refused, a save failed, the front tree runs nowhere — is something the
designer must not miss: it appears as a non-modal banner at the top of the central area
(closable, never stealing focus) and stays listed in the Problems panel until the
condition is resolved (:meth:`Notices.resolve`), e.g. by the next successful reload.

Notices are keyed: raising the same key again replaces its text, so a repeated failure
never piles up banners.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QFrame, QHBoxLayout, QLabel, QToolButton, QVBoxLayout, QWidget

LEVEL_COLOURS = {"error": "#7f1d1d", "warning": "#713f12", "info": "#1e3a5f"}


@dataclass(frozen=True)
class Notice:
    """One standing condition: ``key`` identifies it, ``text`` says what and why."""

    key: str
    text: str
    level: str = "error"  # error | warning | info


# status-bar messages from panels that mean a standing condition (prefix -> key, level);
# a message with a "resolves" prefix clears that key
RAISES: tuple[tuple[str, str, str], ...] = (
    ("tree not reloaded into the aquarium", "reload", "error"),
)
RESOLVES: tuple[tuple[str, str], ...] = (("aquarium now runs", "reload"),)


def classify(text: str) -> tuple[str, str, str] | None:
    """(key, level, "raise"|"resolve") for a message that changes a notice, else None."""
    for prefix, key, level in RAISES:
        if text.startswith(prefix):
            return key, level, "raise"
    for prefix, key in RESOLVES:
        if text.startswith(prefix):
            return key, "info", "resolve"
    return None


class _Banner(QFrame):
    def __init__(self, notice: Notice, dismiss: Callable[[str], None]) -> None:
        super().__init__()
        self.notice = notice
        self.setObjectName(f"notice.{notice.key}")
        colour = LEVEL_COLOURS.get(notice.level, LEVEL_COLOURS["info"])
        # an attribute selector: "#notice.save:1" would read as an id plus a class
        self.setStyleSheet(f'QFrame[objectName="{self.objectName()}"] {{ background: {colour}; }}')
        row = QHBoxLayout(self)
        row.setContentsMargins(8, 3, 4, 3)
        self.label = QLabel(notice.text)
        self.label.setWordWrap(True)
        self.label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        close = QToolButton()
        close.setText("\u00d7")
        close.setToolTip("hide this banner (the problem stays listed in Problems)")
        close.setAutoRaise(True)
        close.clicked.connect(lambda: dismiss(notice.key))
        row.addWidget(self.label, 1)
        row.addWidget(close)


class Notices(QWidget):
    """The banner column and the list of standing notices (see the module docstring)."""

    changed = Signal(list)  # the standing notices, for the Problems panel

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("notices")
        self.standing: dict[str, Notice] = {}
        self._banners: dict[str, _Banner] = {}
        self._dismissed: dict[str, Notice] = {}  # banners closed by the user
        self._column = QVBoxLayout(self)
        self._column.setContentsMargins(0, 0, 0, 0)
        self._column.setSpacing(1)
        self.hide()

    def raise_notice(self, key: str, text: str, level: str = "error") -> bool:
        """Show (or update) notice ``key``; it stays until :meth:`resolve`. False when
        nothing changed (the same notice stands; a banner the user closed stays closed)."""
        notice = Notice(key, text, level)
        if self.standing.get(key) == notice and (
            key in self._banners or self._dismissed.get(key) == notice
        ):
            return False
        self._dismissed.pop(key, None)
        self.standing[key] = notice
        self._drop_banner(key)
        banner = _Banner(notice, self.dismiss)
        self._banners[key] = banner
        self._column.addWidget(banner)
        self.show()
        self.changed.emit(self.notices())
        return True

    def resolve(self, key: str) -> bool:
        """The condition is over: remove the banner and the Problems row."""
        if key not in self.standing:
            return False
        del self.standing[key]
        self._dismissed.pop(key, None)
        self._drop_banner(key)
        self.changed.emit(self.notices())
        return True

    def dismiss(self, key: str) -> None:
        """Hide the banner only; the notice stays listed until resolved."""
        if key in self.standing:
            self._dismissed[key] = self.standing[key]
        self._drop_banner(key)

    def notices(self) -> list[Notice]:
        return list(self.standing.values())

    def banner_texts(self) -> list[str]:
        return [b.notice.text for b in self._banners.values()]

    def _drop_banner(self, key: str) -> None:
        banner = self._banners.pop(key, None)
        if banner is not None:
            self._column.removeWidget(banner)
            banner.hide()
            banner.deleteLater()
        self.setVisible(bool(self._banners))
