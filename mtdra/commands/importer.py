"""``mtdra import FILE.structuredslugs|FILE.slugsin -o SPEC.gr1``: read a Slugs file into our
DSL. Exit 0 on success, 2 on what cannot be read (``file:line:col: error: ...``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from mtdra.errors import InputError
from mtdra.exporters.registry import importers
from mtdra.output import write_text
from mtdra.spec import read_source


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "import", help="read a Slugs spec (.structuredslugs, .slugsin) into our DSL",
        description="Translate a Slugs specification into mtdra's DSL. Exit 0 on success, "
                    "2 on input it cannot read.")
    parser.add_argument("input", help="a .structuredslugs or .slugsin file")
    parser.add_argument("-o", "--output", metavar="SPEC", help="write here instead of stdout")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    readers = importers()
    suffix = Path(args.input).suffix.lower()
    if suffix not in readers:
        raise InputError(f"unknown file type {suffix or '(none)'!r}", filename=args.input,
                         hint=f"expected one of {', '.join(readers)}")
    text = readers[suffix](read_source(args.input), args.input)
    if args.output:
        write_text(args.output, text)
    else:
        sys.stdout.write(text)
    return 0
