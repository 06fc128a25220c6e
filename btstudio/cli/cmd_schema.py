"""``btstudio schema``: print the JSON Schema of tree files (sorted keys, indented).

The schema covers every node type of the session's registry. ``--output FILE`` writes
it atomically instead, e.g. to refresh the copy shipped in the package:
``btstudio schema --output btstudio/doc/tree_schema.json``.
"""

from __future__ import annotations

import argparse
import sys

from btstudio.cli.errors import CliError
from btstudio.doc.tree_file import schema_text, tree_schema
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import atomic_write_text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--output", metavar="FILE", help="write the schema to FILE instead")


def run(args: argparse.Namespace) -> int:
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
