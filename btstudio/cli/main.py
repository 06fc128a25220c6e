"""The ``btstudio`` command: dispatches to one module per subcommand.

Each command module ``btstudio.cli.cmd_<name>`` defines ``add_arguments(parser)`` and
``run(args) -> int`` and is imported only when its command runs, so ``validate`` never
loads Qt. Errors are one line on stderr (a traceback only with ``--debug``); exit codes
follow FORMATS.md §3: 0 success, 1 invalid input or failed check, 2 usage error.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback
from collections.abc import Sequence
from types import ModuleType

from btstudio.cli.errors import CliError

COMMANDS: dict[str, str] = {
    "validate": "check tree, species and aquarium files",
    "trace": "run a tree for one agent with no world; print one JSON line per tick",
    "schema": "print the JSON Schema of the tree format",
    "sim": "run an aquarium headless and print a JSON metrics report",
    "replay": "re-run a recording (sim --record) and print the report it printed",
    "shot": "render the aquarium (or with --window the studio) offscreen to a PNG",
    "test": "run behaviour scenarios over many seeds and check their expectations",
    "sweep": "vary species or steering parameters over a scenario; CSV and plots",
    "demo": "a guided tour of every behaviour (the studio, or headless: report + renders)",
    "bench": "run the benchmark suite",
    "studio": "open the studio (the default when no command is given)",
}


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors in one line with exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"btstudio: usage error: {message}\n")
        raise SystemExit(2)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The whole command line; ``only`` names the one command whose arguments are added
    (its module is the only one imported), so ``--help`` and each command start fast."""
    parser = _Parser(prog="btstudio", description="Behaviour-tree studio for fish AI.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    for name, help_text in COMMANDS.items():
        command = sub.add_parser(name, help=help_text, description=help_text)
        # SUPPRESS: an absent sub-command --debug must not reset ``btstudio --debug CMD``
        command.add_argument(
            "--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS
        )
        module = _command_module(name) if only in (None, name) else None
        if module is not None:
            module.add_arguments(command)
    return parser


def _chosen_command(args: Sequence[str]) -> str:
    """The command named in ``args`` (the first word that is not an option), else studio."""
    for word in args:
        if not word.startswith("-"):
            return word if word in COMMANDS else "studio"
    return "studio"


def _command_module(name: str) -> ModuleType | None:
    try:
        return importlib.import_module(f"btstudio.cli.cmd_{name}")
    except ModuleNotFoundError as exc:
        if exc.name == f"btstudio.cli.cmd_{name}":
            return None
        raise


NUMBA_PLAIN_ERRORS = "NUMBA_DISABLE_ERROR_MESSAGE_HIGHLIGHTING"
"""numba colours each typing failure it formats through colorama, re-wrapping stdout and
stderr every time; a cold compile formats ~20,000 of them (candidate overloads that do
not match), ~10 % of its CPU time. The commands leave them plain unless the user set it."""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``btstudio`` command; returns the exit code."""
    os.environ.setdefault(NUMBA_PLAIN_ERRORS, "1")  # before any command imports numba
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(only=_chosen_command(args_list))
    args = parser.parse_args(args_list)
    name = args.command or "studio"
    debug = bool(getattr(args, "debug", False))
    module = _command_module(name)
    if module is None:
        sys.stderr.write(f"btstudio: '{name}' is not available in this build\n")
        return 2
    if args.command is None:
        args = parser.parse_args(["studio", *args_list])
    try:
        return int(module.run(args))
    except CliError as exc:
        if debug:
            traceback.print_exc()
        for line in exc.lines:
            sys.stderr.write(f"{line}\n")
        return exc.code
    except KeyboardInterrupt:
        sys.stderr.write("btstudio: interrupted\n")
        return 130
    except Exception as exc:  # noqa: BLE001 - the one place that turns crashes into a line
        if debug:
            traceback.print_exc()
        else:
            sys.stderr.write(f"btstudio: internal error: {type(exc).__name__}: {exc}\n")
        return 1
