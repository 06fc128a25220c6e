"""The exception commands raise to end with one-line messages and an exit code."""

from __future__ import annotations


class CliError(Exception):
    """Stop the command: print ``lines`` to stderr (one per problem) and exit ``code``."""

    def __init__(self, lines: str | list[str], code: int = 1) -> None:
        self.lines = [lines] if isinstance(lines, str) else list(lines)
        self.code = code
        super().__init__(self.lines[0] if self.lines else "")
