"""Parameter specifications: type, default, range or choices, and a one-line doc.

``ParamSpec.check`` is the single place a parameter value is validated and normalised;
the file validator, the inspector's editors and the runtime all call it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any

from btstudio.yamlio import is_number
from btstudio.yamlio.limits import PARAM_MAGNITUDE

STATUS_NAMES = ("SUCCESS", "RUNNING", "FAILED", "ERROR")


class _Required:
    """Sentinel default of a parameter that must be given."""

    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()


class ParamType(str, Enum):  # noqa: UP042 - str() behaviour relied upon
    """The editor widget and validation rule of a parameter."""

    INT = "int"
    FLOAT = "float"
    BOOL = "bool"
    STRING = "string"
    ENUM = "enum"  # one of ``choices``
    DURATION = "duration"  # seconds of simulation time, >= 0
    STATUS = "status"  # a status name, restricted by ``choices`` if given
    STATUS_LIST = "status_list"  # a non-empty list of status names
    FLOAT_LIST = "float_list"  # a list of numbers (each within min/max if given)
    PROFILE = "profile"  # the name of a steering profile
    EXPRESSION = "expression"  # a safe condition expression (see bt.expression)
    POINT = "point"  # [x, y, z]


class ParamError(ValueError):
    """A parameter value does not fit its spec; the message says what was expected."""


def _is_real(value: Any) -> bool:
    """The type of a number (int or float, not a boolean); ``_check_range`` then applies
    the number rule of every format (:func:`btstudio.yamlio.is_number`: finite)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


@dataclass(frozen=True)
class ParamSpec:
    """One parameter of a node type."""

    name: str
    type: ParamType
    doc: str
    default: Any = REQUIRED
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] | None = None

    @property
    def required(self) -> bool:
        """True when a node of this type must give the parameter."""
        return self.default is REQUIRED

    def describe_range(self) -> str:
        """Human text for the accepted range, e.g. ``>= 0`` or ``0 .. 1``."""
        if self.minimum is not None and self.maximum is not None:
            return f"{self.minimum:g} .. {self.maximum:g}"
        if self.minimum is not None:
            return f">= {self.minimum:g}"
        if self.maximum is not None:
            return f"<= {self.maximum:g}"
        return ""

    def _check_range(self, value: float) -> None:
        # Python ints compare exactly with floats, so huge ints never need converting.
        if isinstance(value, float) and not is_number(value):
            raise ParamError(f"'{self.name}' must be a finite number, got {value}")
        low = self.minimum
        if self.type is ParamType.DURATION and low is None:
            low = 0.0
        if (low is not None and value < low) or (self.maximum is not None and value > self.maximum):
            rng = self.describe_range() or f">= {low:g}"
            shown = f"{value:g}" if isinstance(value, float) or abs(value) < 10**15 else "a number"
            raise ParamError(f"'{self.name}' must be {rng}, got {shown}")
        bound = PARAM_MAGNITUDE.high  # the documented ceiling of a parameter with no maximum
        if (self.maximum is None and value > bound) or (self.minimum is None and value < -bound):
            shown = f"{value:g}" if isinstance(value, float) or abs(value) < 10**15 else "a number"
            raise ParamError(
                f"'{self.name}' must be within ±{bound:g} (the limit of every parameter), "
                f"got {shown}"
            )

    def _check_status(self, value: Any) -> str:
        allowed = self.choices or STATUS_NAMES
        if not isinstance(value, str) or value not in allowed:
            raise ParamError(f"'{self.name}' must be one of {', '.join(allowed)}, got {value!r}")
        return value

    def check(self, value: Any) -> Any:
        """Return the normalised value or raise :class:`ParamError` saying what was expected."""
        t = self.type
        if value is None and self.default is None:
            return None
        if t is ParamType.BOOL:
            if not isinstance(value, bool):
                raise ParamError(f"'{self.name}' must be true or false, got {value!r}")
            return value
        if t is ParamType.INT:
            if isinstance(value, bool) or not isinstance(value, int):
                raise ParamError(f"'{self.name}' must be a whole number, got {value!r}")
            self._check_range(value)
            return value
        if t in (ParamType.FLOAT, ParamType.DURATION):
            if not _is_real(value):
                raise ParamError(f"'{self.name}' must be a number, got {value!r}")
            self._check_range(value)
            return float(value)
        if t in (ParamType.STRING, ParamType.PROFILE, ParamType.EXPRESSION):
            if not isinstance(value, str) or (t is not ParamType.STRING and not value.strip()):
                raise ParamError(f"'{self.name}' must be a text, got {value!r}")
            return value
        if t is ParamType.ENUM:
            choices = self.choices or ()
            if value not in choices:
                raise ParamError(
                    f"'{self.name}' must be one of {', '.join(choices)}, got {value!r}"
                )
            return value
        if t is ParamType.STATUS:
            return self._check_status(value)
        if t is ParamType.STATUS_LIST:
            if not isinstance(value, list) or not value:
                raise ParamError(f"'{self.name}' must be a non-empty list of statuses")
            return [self._check_status(v) for v in value]
        if t is ParamType.FLOAT_LIST:
            if not isinstance(value, list) or not all(_is_real(v) for v in value):
                raise ParamError(f"'{self.name}' must be a list of numbers, got {value!r}")
            for v in value:
                self._check_range(v)
            return [float(v) for v in value]
        if t is ParamType.POINT:
            if (
                not isinstance(value, list)
                or len(value) != 3
                or not all(_is_real(v) for v in value)
            ):
                raise ParamError(f"'{self.name}' must be a point [x, y, z], got {value!r}")
            for v in value:  # like FLOAT_LIST: finite, and no int beyond float's range
                self._check_range(v)
            return [float(v) for v in value]
        raise ParamError(f"'{self.name}' has an unknown parameter type {t!r}")  # pragma: no cover

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly description (for the schema and the palette)."""
        out: dict[str, Any] = {"name": self.name, "type": self.type.value, "doc": self.doc}
        if not self.required:
            out["default"] = self.default
        if self.minimum is not None:
            out["minimum"] = self.minimum
        if self.maximum is not None:
            out["maximum"] = self.maximum
        if self.choices is not None:
            out["choices"] = list(self.choices)
        return out
