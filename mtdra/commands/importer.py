"""``mtdra import FILE -o SPEC.gr1``: read a Slugs file (structuredslugs or slugsin) into our DSL.
Exit 0 on success, 2 on what cannot be read (``file:line:col: error: ...``).

The format is read from the content (``mtdra.exporters.slugs_import.detect_format``), so that a
slugsin file named ``.txt``, as Slugs ships some, is read too; the extension decides only where
the content reads alike in both formats. Where the content contradicts the extension, the content
wins and a note on stderr says so."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from mtdra.exporters.registry import importers
from mtdra.output import write_text
from mtdra.spec import read_source


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "import", help="read a Slugs spec (.structuredslugs, .slugsin) into our DSL",
        description="Translate a Slugs specification into mtdra's DSL. Exit 0 on success, "
                    "2 on input it cannot read.")
    parser.add_argument("input", help="a structuredslugs or slugsin file (the format is read "
                                      "from the content, whatever the extension)")
    parser.add_argument("-o", "--output", metavar="SPEC", help="write here instead of stdout")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mtdra.exporters.slugs_import import SlugsImportError, detect_format

    readers = importers()
    suffix = Path(args.input).suffix.lower()
    source = read_source(args.input)
    try:
        found = detect_format(source, args.input)
    except SlugsImportError:
        if suffix not in readers:
            raise
        found = None  # no Slugs section: the extension's reader says where it goes wrong
    if found is None:
        chosen = suffix if suffix in readers else ".slugsin"  # both read it alike
    else:
        chosen = f".{found}"
        if suffix in readers and suffix != chosen:
            sys.stderr.write(f"note: {args.input} reads as {found} (from its content), not as "
                             f"its extension {suffix} says\n")
    text = readers[chosen](source, args.input)
    if args.output:
        write_text(args.output, text)
    else:
        sys.stdout.write(text)
    return 0
