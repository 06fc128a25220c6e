"""The Scenarios tab: the project's behaviour scenarios, their last results, runs in the
background.

Lists every scenario file of the shipped folder (and of ``scenarios/`` in the working
folder when there is one) with its expectations. **Run** runs the selected scenario,
**Run all** every one, over their seeds (or the seed count chosen beside the buttons) on
a local process pool, so the studio stays live; each failing seed is recorded
(:mod:`btstudio.scenario.failure_recordings`). A result row says PASS/FAIL with the
worst seed's value; double-clicking a failed expectation opens its recording at the
failure tick (the window's ``open_recording``) — or says where the recording is.
"""

from __future__ import annotations

import tempfile
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSpinBox,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from btstudio.scenario.scenario_file import Scenario, load_scenario
from btstudio.scenario.shipped import SCENARIOS_DIR
from btstudio.scenario.suite import SuiteOutcome, run_suite
from btstudio.yamlio import LoadError

PASS_COLOUR = QColor("#3fb950")
FAIL_COLOUR = QColor("#f85149")
RunSuite = Callable[..., SuiteOutcome]


def scenario_folders() -> list[Path]:
    """The shipped scenarios and, when present, ``./scenarios`` of the working folder."""
    folders = [SCENARIOS_DIR]
    local = Path.cwd() / "scenarios"
    if local.is_dir() and local.resolve() != SCENARIOS_DIR.resolve():
        folders.append(local)
    return folders


class _Relay(QObject):
    """Carries the background run's progress and outcome to the GUI thread."""

    progress = Signal(int, int)
    finished = Signal(object, object)  # SuiteOutcome | None, error text | None


class ScenariosPanel(QWidget):
    """See the module docstring."""

    def __init__(
        self,
        folders: Sequence[Path] | None = None,
        open_recording: Callable[[Path, int | None], bool] | None = None,
        run: RunSuite = run_suite,
        workers: int | None = None,
    ) -> None:
        super().__init__()
        self.setObjectName("scenarios")
        self.folders = list(folders) if folders is not None else scenario_folders()
        self.open_recording = open_recording
        self._run = run
        self.workers = workers
        self.scenarios: dict[str, Scenario] = {}
        self.outcome: SuiteOutcome | None = None
        self.recordings: dict[tuple[str, int], Path] = {}  # (scenario source, seed) -> file
        self.running = False
        self._thread: threading.Thread | None = None
        self._relay = _Relay()
        self._relay.progress.connect(self._on_progress, Qt.ConnectionType.QueuedConnection)
        self._relay.finished.connect(self._on_finished, Qt.ConnectionType.QueuedConnection)
        self._record_dir = Path(tempfile.mkdtemp(prefix="btstudio-scenarios-"))

        self.run_selected = QPushButton("Run")
        self.run_selected.setToolTip("Run the selected scenario over its seeds")
        self.run_all = QPushButton("Run all")
        self.seeds = QSpinBox()
        self.seeds.setRange(0, 1000)
        self.seeds.setSpecialValueText("own seeds")
        self.seeds.setToolTip("Seeds 0..N-1 instead of each scenario's own (0: its own)")
        self.progress = QProgressBar()
        self.progress.setTextVisible(True)
        self.progress.setFormat("%v/%m runs")
        self.progress.hide()
        self.status = QLabel("")
        top = QHBoxLayout()
        for w in (self.run_selected, self.run_all, QLabel("Seeds:"), self.seeds):
            top.addWidget(w)
        top.addWidget(self.progress, 1)
        top.addWidget(self.status, 1)
        self.tree = QTreeWidget()
        self.tree.setHeaderLabels(["Scenario / expectation", "Result", "Worst seed", "Seeds"])
        self.tree.setRootIsDecorated(True)
        self.tree.setColumnWidth(0, 420)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(top)
        layout.addWidget(self.tree, 1)
        self.run_selected.clicked.connect(self._run_selected)
        self.run_all.clicked.connect(self._run_all)
        self.tree.itemDoubleClicked.connect(self._on_double_click)
        self.loaded = False  # the files are read when the tab is first shown

    def showEvent(self, event: Any) -> None:
        if not self.loaded:
            self.reload()
        super().showEvent(event)

    # -- the list ---------------------------------------------------------------------------

    def reload(self) -> None:
        """Read the scenario files again (a broken one is listed with its problem)."""
        self.loaded = True
        self.tree.clear()
        self.scenarios.clear()
        for folder in self.folders:
            for path in sorted(Path(folder).glob("*.yaml")):
                item = QTreeWidgetItem([path.stem, "", "", ""])
                item.setData(0, Qt.ItemDataRole.UserRole, str(path))
                try:
                    scenario = load_scenario(path)
                except LoadError as exc:
                    item.setText(1, "invalid")
                    item.setToolTip(0, "\n".join(exc.lines()))
                    item.setForeground(1, QBrush(FAIL_COLOUR))
                    self.tree.addTopLevelItem(item)
                    continue
                self.scenarios[str(path)] = scenario
                item.setText(0, scenario.name)
                item.setToolTip(0, scenario.description or str(path))
                item.setText(3, str(len(scenario.seeds)))
                for exp in scenario.expectations:
                    label = f"{exp.name}: {exp.describe()}" if exp.name else exp.describe()
                    item.addChild(QTreeWidgetItem([label, "", "", ""]))
                self.tree.addTopLevelItem(item)

    def item_of(self, source: str) -> QTreeWidgetItem | None:
        for i in range(self.tree.topLevelItemCount()):
            item = self.tree.topLevelItem(i)
            if item is not None and item.data(0, Qt.ItemDataRole.UserRole) == source:
                return item
        return None

    # -- running ----------------------------------------------------------------------------

    def _run_all(self) -> None:
        if not self.loaded:
            self.reload()
        self.start(list(self.scenarios))

    def _run_selected(self) -> None:
        item = self.tree.currentItem()
        while item is not None and item.parent() is not None:
            item = item.parent()
        if item is None:
            self.status.setText("select a scenario first")
            return
        source = item.data(0, Qt.ItemDataRole.UserRole)
        if source in self.scenarios:
            self.start([source])

    def start(self, sources: Sequence[str]) -> bool:
        """Run ``sources`` in the background; False if a run is going on or none given."""
        if self.running or not sources:
            return False
        self.running = True
        self.run_selected.setEnabled(False)
        self.run_all.setEnabled(False)
        self.progress.setRange(0, 0)
        self.progress.show()
        self.status.setText(f"running {len(sources)} scenario(s)…")
        seeds = self.seeds.value() or None
        relay = self._relay

        def work() -> None:
            try:
                outcome = self._run(
                    list(sources),
                    seeds=seeds,
                    workers=self.workers,
                    progress=lambda done, total: relay.progress.emit(done, total),
                    record_failures=self._record_dir,
                )
            except Exception as exc:  # noqa: BLE001 - the panel reports any failure of a run
                relay.finished.emit(None, f"{type(exc).__name__}: {exc}")
                return
            relay.finished.emit(outcome, None)

        self._thread = threading.Thread(target=work, name="scenario-run", daemon=True)
        self._thread.start()
        return True

    def wait(self, timeout: float = 600.0) -> None:
        """Block until the background run ended (for tests and shutdown)."""
        if self._thread is not None:
            self._thread.join(timeout)

    def _on_progress(self, done: int, total: int) -> None:
        self.progress.setRange(0, total)
        self.progress.setValue(done)

    def _on_finished(self, outcome: SuiteOutcome | None, error: str | None) -> None:
        self.running = False
        self.run_selected.setEnabled(True)
        self.run_all.setEnabled(True)
        self.progress.hide()
        if outcome is None:
            self.status.setText(f"the run failed: {error}")
            return
        self.outcome = outcome
        self._show(outcome)
        summary = outcome.lines()[-1 - len(outcome.recordings)]
        self.status.setText(summary)

    def _show(self, outcome: SuiteOutcome) -> None:
        self.recordings.update(outcome.recordings)
        first = self.item_of(outcome.groups[0][0].source) if outcome.groups else None
        if first is not None:
            self.tree.scrollToItem(first)
        for scenario, verdicts, errors in outcome.groups:
            item = self.item_of(scenario.source)
            if item is None:
                continue
            ok = all(v.ok for v in verdicts) and not errors
            held = sum(v.ok for v in verdicts)
            item.setText(1, "PASS" if ok else "FAIL")
            item.setForeground(1, QBrush(PASS_COLOUR if ok else FAIL_COLOUR))
            item.setText(2, f"{held}/{len(verdicts)} expectations")
            item.setExpanded(not ok)  # failures in view
            for v in verdicts:
                child = item.child(v.index)
                if child is None:
                    continue
                child.setText(1, "PASS" if v.ok else "FAIL")
                child.setForeground(1, QBrush(PASS_COLOUR if v.ok else FAIL_COLOUR))
                worst = "no data" if v.worst is None else f"{v.worst:g}"
                child.setText(2, f"{worst} (seed {v.worst_seed})")
                child.setText(3, f"{v.seeds - len(v.failed_seeds)}/{v.seeds}")
                child.setData(0, Qt.ItemDataRole.UserRole, (scenario.source, v.index))
                tip = v.line()
                if not v.ok:
                    tip += "\ndouble-click: open the recording at the failure"
                child.setToolTip(0, tip)
            if errors:
                item.setToolTip(1, "\n".join(e.line() for e in errors))

    # -- failures -> recordings ---------------------------------------------------------------

    def failure_of(self, item: QTreeWidgetItem) -> tuple[Path, int | None] | None:
        """The recording and failure tick behind a failed expectation row, if any."""
        key: Any = item.data(0, Qt.ItemDataRole.UserRole)
        if self.outcome is None or not isinstance(key, tuple):
            return None
        source, index = key
        for scenario, verdicts, _ in self.outcome.groups:
            if scenario.source != source:
                continue
            v = verdicts[index]
            if v.ok:
                return None
            seed = v.worst_seed if v.worst_seed in v.failed_seeds else v.failed_seeds[0]
            path = self.recordings.get((source, seed))
            if path is None:
                return None
            return path, v.failure_ticks.get(seed)
        return None

    def _on_double_click(self, item: QTreeWidgetItem, _column: int) -> None:
        found = self.failure_of(item)
        if found is None:
            return
        path, tick = found
        if self.open_recording is not None and self.open_recording(path, tick):
            self.status.setText(f"opened {path.name} at tick {tick}")
        else:
            self.status.setText(f"recording of the failure: {path} (tick {tick})")


def install(
    window: Any, open_recording: Callable[[Path, int | None], bool] | None = None
) -> ScenariosPanel:
    """Add the Scenarios tab to the window's bottom strip."""
    panel = ScenariosPanel(open_recording=open_recording)
    window.add_bottom_tab(panel, "Scenarios", "scenarios")
    return panel
