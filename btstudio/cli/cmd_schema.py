"""``btstudio schema``: print the JSON Schema of tree files (sorted keys, indented).

The schema covers every node type of the session's registry. ``--output FILE`` writes
it atomically instead, e.g. to refresh the copy shipped in the package:
``btstudio schema --output btstudio/doc/tree_schema.json``. ``--docs DIR`` refreshes
the generated parts of the format documentation instead: ``DIR/node-types.md`` and the
species tables of ``DIR/formats.md`` (:mod:`btstudio.doc.format_reference`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from btstudio.cli.errors import CliError
from btstudio.doc.tree_file import schema_text, tree_schema
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import atomic_write_text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--output", metavar="FILE", help="write the schema to FILE instead")
    parser.add_argument(
        "--docs", metavar="DIR", help="refresh DIR/node-types.md and DIR/formats.md instead"
    )
    parser.add_argument(
        "--scenario", action="store_true", help="the schema of scenario files instead"
    )


def _write_docs(folder: Path) -> None:
    from btstudio.doc import format_reference as ref

    formats = folder / "formats.md"
    try:
        text = ref.refresh_formats(formats.read_text(encoding="utf-8"))
        atomic_write_text(folder / "node-types.md", ref.node_types_markdown(make_registry()))
        atomic_write_text(formats, text)
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) else str(exc)
        raise CliError(
            f"btstudio schema: cannot refresh the docs in '{folder}': {reason}", 1
        ) from None


def run(args: argparse.Namespace) -> int:
    if args.docs:
        _write_docs(Path(args.docs))
        return 0
    if getattr(args, "scenario", False):
        from btstudio.scenario.scenario_schema import scenario_schema

        text = schema_text(scenario_schema())
    else:
        text = schema_text(tree_schema(make_registry()))
    if args.output:
        try:
            atomic_write_text(args.output, text)
        except OSError as exc:
            message = f"btstudio schema: cannot write '{args.output}': {exc.strerror}"
            raise CliError(message, 1) from None
    else:
        sys.stdout.write(text)
    return 0
