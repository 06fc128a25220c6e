"""The safe condition language of Breakpoint: accepted forms, refusals, evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.bt import check_expression, compile_expression
from btstudio.bt.expression import constant_condition, evaluate_for_agents


@pytest.mark.parametrize(
    "text",
    [
        "agent == 3",
        "agent == 3 and time > 10",
        "not (tick < 5) or status == RUNNING",
        "status == 'FAILED'",
        "0 <= agent < 10",
        "time >= -1.5",
        "True",
        "dt != 0.1",
    ],
)
def test_valid_conditions(text: str) -> None:
    assert check_expression(text) is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "__import__('os').system('x')",
            "condition \"__import__('os').system('x')\": function calls are not allowed in a "
            "condition (at column 1)",
        ),
        (
            "agent.__class__",
            "condition 'agent.__class__': attribute access is not allowed in "
            "a condition (at column 1)",
        ),
        (
            "fish == 2",
            "condition 'fish == 2': unknown name 'fish' (allowed: agent, time, tick, "
            "dt, status, SUCCESS, FAILED, RUNNING, ERROR, NONE) (at column 1)",
        ),
        (
            "agent + 1 > 2",
            "condition 'agent + 1 > 2': arithmetic is not allowed in a condition (at column 1)",
        ),
        (
            "agent in [1, 2]",
            "condition 'agent in [1, 2]': only the comparisons == != < <= > >= "
            "are allowed (at column 1)",
        ),
        ("agent ==", "condition 'agent ==': not a valid condition: invalid syntax"),
        (
            "lambda: 1",
            "condition 'lambda: 1': lambdas are not allowed in a condition (at column 1)",
        ),
        ("x := 1", "condition 'x := 1': not a valid condition: invalid syntax (at column 3)"),
        ("None", "condition 'None': constant None is not allowed (at column 1)"),
    ],
)
def test_refused_conditions_name_the_problem(text: str, message: str) -> None:
    assert check_expression(text) == message


def test_deep_nesting_and_long_text_are_refused_cleanly() -> None:
    assert check_expression("(" * 210 + "1" + ")" * 210) == (
        "condition '" + "(" * 37 + "...': not a valid condition: too many "
        "nested parentheses (at column 201)"
    )
    assert check_expression("not " * 120 + "True") is None  # deep but legal: fine
    assert check_expression("agent == 1 or " * 60 + "True") == (
        "condition 'agent == 1 or agent == 1 or agent == ...': a condition must be at most "
        "500 characters"
    )


def test_nothing_is_executed_while_checking(tmp_path) -> None:  # type: ignore[no-untyped-def]
    marker = tmp_path / "ran"
    text = f"open({str(marker)!r}, 'w')"
    assert check_expression(text) is not None
    with pytest.raises(ValueError):
        compile_expression(text)
    assert not marker.exists()


def test_evaluation_is_vectorised_over_agents() -> None:
    fn = compile_expression("agent >= 2 and status == RUNNING or tick == 9")
    agents = np.arange(5)
    status = np.array([3, 3, 3, 2, 3], dtype=np.int8)
    env = {"agent": agents, "time": 1.0, "tick": 3, "dt": 0.1, "status": status}
    assert evaluate_for_agents(fn, env, 5).tolist() == [False, False, True, False, True]
    env["tick"] = 9
    assert evaluate_for_agents(fn, env, 5).all()
    env["time"] = np.array(["a"] * 5)  # a comparison of a number and text is False
    assert evaluate_for_agents(compile_expression("time < 1"), env, 5).tolist() == [False] * 5


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "status == 'runing'",
            "condition \"status == 'runing'\": 'runing' is not a status; did you mean "
            "'RUNNING'? (statuses: SUCCESS, FAILED, RUNNING, ERROR, NONE) (at column 11)",
        ),
        (
            "status != 'succes'",
            "condition \"status != 'succes'\": 'succes' is not a status; did you mean "
            "'SUCCESS'? (statuses: SUCCESS, FAILED, RUNNING, ERROR, NONE) (at column 11)",
        ),
        (
            "time < 'x'",
            "condition \"time < 'x'\": 'x' is not a status "
            "(statuses: SUCCESS, FAILED, RUNNING, ERROR, NONE) (at column 8)",
        ),
        (
            "status == RUNING",
            "condition 'status == RUNING': unknown name 'RUNING'; did you mean 'RUNNING'? "
            "(allowed: agent, time, tick, dt, status, SUCCESS, FAILED, RUNNING, ERROR, NONE) "
            "(at column 11)",
        ),
    ],
)
def test_status_literals_are_checked_against_the_status_names(text: str, message: str) -> None:
    assert check_expression(text) == message


@pytest.mark.parametrize(
    ("text", "always"),
    [("5", True), ("True", True), ("1 < 2", True), ("not 0", True), ("RUNNING == 1", False)],
)
def test_constant_conditions_are_named(text: str, always: bool) -> None:
    assert check_expression(text) is None  # valid, but ...
    assert constant_condition(text) == (
        f"condition {text!r} is constant: it is {'always' if always else 'never'} true, as it "
        "names none of agent, time, tick, dt, status"
    )


@pytest.mark.parametrize("text", ["tick > 5", "status == 'RUNNING'", "agent == 3 or tick > 1"])
def test_conditions_on_a_variable_are_not_constant(text: str) -> None:
    assert constant_condition(text) is None
