"""``btstudio validate FILE...``: check tree, species and aquarium files.

Each file is dispatched on its ``btstudio:`` format tag through :data:`FORMATS`; every
problem is printed to stdout as ``file:line:col: message`` (one line each) and, when
there are any, a one-line summary goes to stderr. Warnings (``file:line:col: warning:
message``, e.g. a constant Breakpoint condition) are printed too but do not fail. Exit
0 when all files are valid, 1 otherwise, 2 on a usage error. A directory stands for the
``*.yaml``/``*.yml`` files in it. Files are only read, never modified.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import os
import sys
from collections.abc import Callable
from pathlib import Path

from btstudio.cli.errors import CliError
from btstudio.engine.node_types import make_registry
from btstudio.registry import Registry
from btstudio.yamlio import LoadError, Located, Problem, load_located

#: Format tag -> ``"module:function"`` with ``function(path, registry) -> list[Problem]``;
#: a function that also takes ``located=`` gets the file as already read (each file is
#: read once). Adding a format is one line here; the module is imported only when a file
#: needs it.
FORMATS: dict[str, str] = {
    "tree/1": "btstudio.doc.tree_file:validate_tree_file",
    "species/1": "btstudio.engine.species_check:check_species_file",
    "aquarium/1": "btstudio.sim.aquarium_file:check_aquarium_file",
    "scenario/1": "btstudio.scenario.scenario_file:check_scenario_file",
}

Validator = Callable[..., list[Problem]]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "files", metavar="FILE", nargs="+", help="files (or folders of *.yaml files) to check"
    )


def _validator(tag: str) -> Validator:
    module_name, _, function = FORMATS[tag].partition(":")
    found: Validator = getattr(importlib.import_module(module_name), function)
    return found


def format_tag_problem(path: str) -> tuple[str | None, Located | None, list[Problem]]:
    """The file's format tag and its parsed text, or the located problem that stops us
    from knowing it (a FIFO or device is refused here, never read)."""
    try:
        located = load_located(path)
    except LoadError as exc:
        return None, None, exc.problems
    known = ", ".join(sorted(FORMATS))
    data = located.data
    if not isinstance(data, dict) or "btstudio" not in data:
        what = "file" if isinstance(data, dict) else "file is not a mapping; it"
        message = f"{what} has no 'btstudio:' format tag (known formats: {known})"
        return None, located, [located.problem((), message)]
    tag = data["btstudio"]
    if tag not in FORMATS:
        written = located.as_written(("btstudio",))
        message = f"unknown format tag {written} (known formats: {known})"
        return None, located, [located.problem(("btstudio",), message)]
    return str(tag), located, []


def validate_file(path: str, registry: Registry) -> list[Problem]:
    """Every problem of one file, whatever its format (the file is read once)."""
    tag, located, problems = format_tag_problem(path)
    if tag is None:
        return problems
    check = _validator(tag)
    if "located" in inspect.signature(check).parameters:
        return check(path, registry, located=located)
    return check(path, registry)


def expand(paths: list[str]) -> list[str]:
    """Files as given; a directory becomes its YAML files, sorted."""
    out: list[str] = []
    for given in paths:
        if os.path.isdir(given):
            found = sorted(
                p for p in Path(given).iterdir() if p.suffix in (".yaml", ".yml") and p.is_file()
            )
            if not found:
                raise CliError(f"{given}: the folder has no .yaml files to check", 1)
            out.extend(os.path.join(given, p.name) for p in found)
        else:
            out.append(given)
    return out


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'s' if n != 1 else ''}"


def run(args: argparse.Namespace) -> int:
    registry = make_registry()
    files = expand(list(args.files))
    total = warned = 0
    bad_files = warned_files = 0
    for path in files:
        problems = validate_file(path, registry)
        for problem in problems:
            sys.stdout.write(f"{problem}\n")
        warnings = sum(p.is_warning for p in problems)
        total += len(problems) - warnings
        warned += warnings
        bad_files += len(problems) > warnings
        warned_files += warnings > 0
    sys.stdout.flush()
    of = f"of {_count(len(files), 'file')}"
    if total:
        also = f" (and {_count(warned, 'warning')})" if warned else ""
        sys.stderr.write(
            f"btstudio validate: {_count(total, 'problem')} in {bad_files} {of}{also}\n"
        )
        return 1
    if warned:  # warnings alone do not fail: the files load and run
        sys.stderr.write(f"btstudio validate: {_count(warned, 'warning')} in {warned_files} {of}\n")
    return 0
