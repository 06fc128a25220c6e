"""A constant Breakpoint condition shows in the live Problems panel as a warning row."""

from __future__ import annotations

from PySide6.QtCore import Qt

from btstudio.doc.commands import SetParam
from btstudio.doc.edits import wrap


def test_constant_condition_is_listed_as_a_warning(make_window, tree_file) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    tab = window.open_file(tree_file)
    command, stop = wrap(tab.doc, ["idle"], "Breakpoint")
    assert tab.push(command)
    assert tab.push(SetParam(stop, "condition", "True"))
    tab.revalidate()
    rows = [window.problems.topLevelItem(i) for i in range(window.problems.topLevelItemCount())]
    warned = [r for r in rows if r.text(0) == stop]
    assert [r.text(2) for r in warned] == [
        "warning: condition 'True' is constant: it is always true, as it names none of "
        "agent, time, tick, dt, status"
    ]
    assert warned[0].foreground(0).color() == Qt.GlobalColor.yellow
    tab.push(SetParam(stop, "condition", "tick > 3"))
    tab.revalidate()
    assert window.problems.count() == 0


def test_constant_debugger_breakpoint_condition_is_set_with_a_warning(
    make_window, tree_file
) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    tab = window.open_file(tree_file)
    window.breakpoints.toggle(tab, "idle")
    assert window.breakpoints.update(tab, "idle", condition="5") is None
    assert window.breakpoints.of(tab.doc)["idle"].condition == "5"
    assert window.statusBar().currentMessage() == (
        "breakpoint condition set — warning: condition '5' is constant: it is always true, "
        "as it names none of agent, time, tick, dt, status"
    )
    assert window.breakpoints.update(tab, "idle", condition="status == 'runing'") == (
        "condition not set: condition \"status == 'runing'\": 'runing' is not a status; "
        "did you mean 'RUNNING'? (statuses: SUCCESS, FAILED, RUNNING, ERROR, NONE) (at column 11)"
    )
