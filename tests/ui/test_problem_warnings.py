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
