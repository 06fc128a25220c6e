"""The specification of one node type."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from btstudio.registry.params import ParamError, ParamSpec


class NodeKind(str, Enum):  # noqa: UP042 - str() behaviour relied upon
    """What a node is, which fixes its default arity and how the editor draws it."""

    COMPOSITE = "composite"
    DECORATOR = "decorator"
    CONDITION = "condition"
    ACTION = "action"

    @property
    def is_leaf(self) -> bool:
        return self in (NodeKind.CONDITION, NodeKind.ACTION)


@dataclass(frozen=True)
class Arity:
    """How many children a node takes; ``maximum=None`` means no upper bound."""

    minimum: int
    maximum: int | None

    @staticmethod
    def for_kind(kind: NodeKind) -> Arity:
        if kind is NodeKind.COMPOSITE:
            return Arity(1, None)
        if kind is NodeKind.DECORATOR:
            return Arity(1, 1)
        return Arity(0, 0)

    def accepts(self, count: int) -> bool:
        return count >= self.minimum and (self.maximum is None or count <= self.maximum)

    def describe(self) -> str:
        if self.maximum == self.minimum:
            return (
                "no children"
                if self.minimum == 0
                else f"exactly {self.minimum} child" + ("ren" if self.minimum != 1 else "")
            )
        if self.maximum is None:
            return f"{self.minimum} or more children"
        return f"{self.minimum} to {self.maximum} children"


# A cross-parameter check: (params, number of children) -> list of (param name, message).
NodeCheck = Callable[[Mapping[str, Any], int], list[tuple[str | None, str]]]


@dataclass(frozen=True)
class NodeSpec:
    """Everything the runtime, validator, palette and inspector know about a node type.

    ``factory`` builds the runtime node (the bt layer defines its signature);
    ``key_params`` are shown on the canvas node; ``check`` validates relations between
    parameters and the child count that a single :class:`ParamSpec` cannot.
    """

    type_name: str
    kind: NodeKind
    category: str
    doc: str
    description: str = ""
    params: tuple[ParamSpec, ...] = ()
    arity: Arity | None = None
    factory: Any = None
    key_params: tuple[str, ...] = ()
    check: NodeCheck | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    @property
    def children(self) -> Arity:
        """The arity, defaulting to the kind's."""
        return self.arity or Arity.for_kind(self.kind)

    def param(self, name: str) -> ParamSpec | None:
        for p in self.params:
            if p.name == name:
                return p
        return None

    def defaults(self) -> dict[str, Any]:
        """Parameter defaults (required parameters are absent)."""
        return {p.name: p.default for p in self.params if not p.required}

    def check_params(
        self, params: Mapping[str, Any], child_count: int | None = None
    ) -> tuple[dict[str, Any], list[tuple[str | None, str]]]:
        """Validate ``params``: returns (defaults merged with normalised values, problems).

        Each problem is ``(param name or None, message)``; unknown and missing
        parameters are problems too. With ``child_count`` the cross-check runs as well.
        """
        problems: list[tuple[str | None, str]] = []
        values = self.defaults()
        known = {p.name: p for p in self.params}
        for name, value in params.items():
            spec = known.get(name)
            if spec is None:
                expected = ", ".join(known) or "none"
                message = f"unknown parameter '{name}' for {self.type_name} (expected: {expected})"
                problems.append((name, message))
                continue
            try:
                values[name] = spec.check(value)
            except ParamError as exc:
                problems.append((name, str(exc)))
        for spec in self.params:
            if spec.required and spec.name not in params:
                problems.append(
                    (None, f"missing required parameter '{spec.name}' ({spec.type.value})")
                )
        if self.check is not None and child_count is not None and not problems:
            problems.extend(self.check(values, child_count))
        return values, problems

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly manifest entry."""
        arity = self.children
        return {
            "type": self.type_name,
            "kind": self.kind.value,
            "category": self.category,
            "doc": self.doc,
            "description": self.description,
            "children": {"min": arity.minimum, "max": arity.maximum},
            "params": [p.to_dict() for p in self.params],
        }
