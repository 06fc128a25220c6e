"""A safe, tiny expression language for Breakpoint conditions.

Grammar (a subset of Python expressions, checked on the ``ast`` before anything runs):
comparisons (``== != < <= > >=``, chains allowed), ``and`` / ``or`` / ``not``, numbers,
strings, ``True``/``False``, unary minus, parentheses and these names:

- ``agent`` the agent index, ``time`` simulation seconds, ``tick`` the tick number,
  ``dt`` the step;
- ``status`` the guarded child's status at the previous tick for that agent;
- ``SUCCESS FAILED RUNNING ERROR NONE`` status constants (a string such as
  ``"RUNNING"`` means the same; any other string is an error, with the nearest status
  name suggested: ``status == 'runing'`` would never fire).

Anything else (calls, attributes, subscripts, lambdas ...) is rejected by
:func:`check_expression`, so a tree file can never make us execute code. A condition
that names no variable (``5``, ``True``, ``1 < 2``) is valid but constant:
:func:`constant_condition` says so, and the validator reports it as a warning. Compiled
conditions evaluate vectorised: one boolean per agent.
"""

from __future__ import annotations

import ast
import difflib
import operator
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from btstudio.bt.status import NOT_VISITED, Status

MAX_LENGTH = 500
VARIABLES = ("agent", "time", "tick", "dt", "status")
CONSTANTS: dict[str, int] = {s.name: int(s) for s in Status} | {"NONE": NOT_VISITED}
ALLOWED_NAMES = VARIABLES + tuple(CONSTANTS)

_COMPARE: dict[type[ast.cmpop], Callable[[Any, Any], Any]] = {
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
}
_DESCRIBE = {
    ast.Call: "function calls are",
    ast.Attribute: "attribute access is",
    ast.Subscript: "indexing is",
    ast.Lambda: "lambdas are",
    ast.BinOp: "arithmetic is",
    ast.IfExp: "if-expressions are",
    ast.NamedExpr: "assignments are",
    ast.List: "lists are",
    ast.Tuple: "tuples are",
    ast.Dict: "dicts are",
    ast.Set: "sets are",
    ast.JoinedStr: "f-strings are",
}

Evaluator = Callable[[Mapping[str, Any]], Any]


class ExpressionError(ValueError):
    """The text is not a valid condition; the message says why (and where)."""


def _fail(node: ast.AST | None, message: str) -> ExpressionError:
    col = getattr(node, "col_offset", None)
    where = f" (at column {col + 1})" if col is not None else ""
    return ExpressionError(f"{message}{where}")


def _did_you_mean(word: str, choices: tuple[str, ...]) -> str:
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    if not close:
        upper = {c.upper(): c for c in choices}
        close = [upper[m] for m in difflib.get_close_matches(word.upper(), upper, n=1)]
    return f"; did you mean '{close[0]}'?" if close else ""


def _status_literal(node: ast.Constant) -> Any:
    """A string literal is a status name (its number); any other text is refused."""
    value = node.value
    if not isinstance(value, str):
        return value
    if value in CONSTANTS:
        return CONSTANTS[value]
    names = tuple(CONSTANTS)
    raise _fail(
        node,
        f"'{value}' is not a status{_did_you_mean(value, names)} (statuses: {', '.join(names)})",
    )


def _compile(node: ast.AST) -> Evaluator:
    if isinstance(node, ast.BoolOp):
        parts = [_compile(v) for v in node.values]
        combine = np.logical_and if isinstance(node.op, ast.And) else np.logical_or

        def boolop(env: Mapping[str, Any]) -> Any:
            result = parts[0](env)
            for part in parts[1:]:
                result = combine(result, part(env))
            return result

        return boolop
    if isinstance(node, ast.UnaryOp):
        inner = _compile(node.operand)
        if isinstance(node.op, ast.Not):
            return lambda env: np.logical_not(inner(env))
        if isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
            return lambda env: -inner(env)
        raise _fail(node, "only 'not' and a minus before a number are allowed")
    if isinstance(node, ast.Compare):
        left = _compile(node.left)
        ops = []
        for op in node.ops:
            fn = _COMPARE.get(type(op))
            if fn is None:
                raise _fail(node, "only the comparisons == != < <= > >= are allowed")
            ops.append(fn)
        rights = [_compile(c) for c in node.comparators]

        def compare(env: Mapping[str, Any]) -> Any:
            result: Any = True
            a = left(env)
            for fn, right in zip(ops, rights, strict=True):
                b = right(env)
                result = np.logical_and(result, fn(a, b))
                a = b
            return result

        return compare
    if isinstance(node, ast.Name):
        if node.id in CONSTANTS:
            constant = CONSTANTS[node.id]
            return lambda env: constant
        if node.id in VARIABLES:
            name = node.id
            return lambda env: env[name]
        hint = _did_you_mean(node.id, ALLOWED_NAMES)
        raise _fail(node, f"unknown name '{node.id}'{hint} (allowed: {', '.join(ALLOWED_NAMES)})")
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, bool | int | float | str) and value is not None:
            literal = _status_literal(node)
            return lambda env: literal
        raise _fail(node, f"constant {value!r} is not allowed")
    what = _DESCRIBE.get(type(node), f"'{type(node).__name__}' expressions are")
    raise _fail(node, f"{what} not allowed in a condition")


def compile_expression(text: str) -> Evaluator:
    """Compile ``text`` into ``evaluate(env) -> bool or bool array``.

    ``env`` maps the variable names to scalars or per-agent arrays. Raises
    :class:`ExpressionError` for anything outside the language.
    """
    return _compile_tree(text)[0]


def _compile_tree(text: str) -> tuple[Evaluator, ast.Expression]:
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError("a condition must be a non-empty text")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"a condition must be at most {MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        col = f" (at column {exc.offset})" if exc.offset else ""
        raise ExpressionError(f"not a valid condition: {exc.msg}{col}") from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError("not a valid condition: too deeply nested") from None
    try:
        return _compile(tree.body), tree
    except RecursionError:
        raise ExpressionError("not a valid condition: too deeply nested") from None


def constant_condition(text: str) -> str | None:
    """Why the valid condition ``text`` is constant (it names none of the variables, so
    it is always or never true), else ``None`` (also for invalid text)."""
    try:
        evaluator, tree = _compile_tree(text)
    except ExpressionError:
        return None
    if any(isinstance(n, ast.Name) and n.id in VARIABLES for n in ast.walk(tree)):
        return None
    try:
        value = bool(np.all(evaluator({})))
    except (TypeError, ValueError):
        value = False  # a mixed comparison is False (see evaluate_for_agents)
    shown = text.strip() if len(text.strip()) <= 40 else text.strip()[:37] + "..."
    return (
        f"condition {shown!r} is constant: it is {'always' if value else 'never'} true, as it "
        f"names none of {', '.join(VARIABLES)}"
    )


def check_expression(text: str) -> str | None:
    """``None`` when ``text`` is a valid condition, else the error message."""
    try:
        compile_expression(text)
    except ExpressionError as exc:
        if not isinstance(text, str):
            return str(exc)
        shown = text if len(text) <= 40 else text[:37] + "..."
        return f"condition {shown!r}: {exc}"
    return None


def evaluate_for_agents(evaluator: Evaluator, env: Mapping[str, Any], count: int) -> np.ndarray:
    """Run a compiled condition; always a boolean array of length ``count``.

    Comparisons between incompatible values (a number and a string) are False.
    """
    try:
        result = evaluator(env)
    except TypeError:
        return np.zeros(count, dtype=bool)
    arr = np.asarray(result)
    if arr.dtype != np.bool_:
        arr = arr.astype(bool) if arr.dtype.kind in "biuf" else np.zeros(arr.shape, dtype=bool)
    return np.broadcast_to(arr, (count,)).copy()
