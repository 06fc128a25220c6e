"""A located problem in an input file, and the error that carries a list of them."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Problem:
    """One problem found in a file: where it is and what was expected.

    ``line`` and ``column`` are 1-based; 0 means "unknown" (e.g. a missing file or an
    in-memory tree). ``node_id`` names the tree node the problem belongs to, so the editor
    can select it; ``field`` names the part of the node or file (``"type"``, ``"children"``,
    ``"params.count"``, ``"steering.calm"``), so the inspector can highlight it.
    ``severity`` is ``"error"`` (the file is refused) or ``"warning"`` (it loads, but
    probably does not do what was meant, e.g. a condition that is always true).
    """

    file: str
    line: int
    column: int
    message: str
    node_id: str | None = None
    field: str | None = None
    severity: str = "error"

    @property
    def is_warning(self) -> bool:
        return self.severity == "warning"

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}"
        node = f" [node '{self.node_id}']" if self.node_id else ""
        message = f"warning: {self.message}" if self.is_warning else self.message
        return f"{where}:{node} {message}" if node else f"{where}: {message}"


class LoadError(Exception):
    """Raised when a file cannot be loaded; holds every problem found (at least one)."""

    def __init__(self, problems: list[Problem]) -> None:
        if not problems:
            raise ValueError("LoadError needs at least one problem")
        self.problems = list(problems)
        super().__init__(str(self.problems[0]))

    def lines(self) -> list[str]:
        """One line of text per problem, ready for stderr."""
        return [str(p) for p in self.problems]
