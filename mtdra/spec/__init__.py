"""The specification language: parse, check, print.

``parse_spec(text, filename)`` and ``load_spec(path)`` return the checked ``GR1Spec`` or raise
``SpecError``; ``parse_text`` returns the surface AST only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mtdra.errors import InputError, SpecError
from mtdra.spec.check import Checked, check_spec
from mtdra.spec.gr1spec import GR1Part, GR1Spec, InitMode, Kind, Semantics, Variable
from mtdra.spec.parser import DEPTH_HINT, MAX_DEPTH, parse_text, too_deep
from mtdra.spec.printer import print_expr, print_spec

if TYPE_CHECKING:
    from pathlib import Path

__all__ = [
    "Checked", "GR1Part", "GR1Spec", "InitMode", "Kind", "Semantics", "SpecError", "Variable",
    "check_text", "load_spec", "parse_spec", "parse_text", "print_expr", "print_spec",
    "read_source",
]


def check_text(text: str, filename: str | None = None) -> Checked:
    """Parse and check; the result also lists the rewrites the checker made. A part whose
    formula, once its defines are expanded, nests deeper than the parser's ``MAX_DEPTH`` is
    an error too: the stages after the checker recurse on formulas."""
    checked = check_spec(parse_text(text, filename), text, filename)
    for part in checked.spec.parts:
        if too_deep(part.formula) is not None:
            raise SpecError(f"with its defines expanded, this part nests more than {MAX_DEPTH} "
                            "operators deep", part.span, filename=filename, source=text,
                            hint=DEPTH_HINT)
    return checked


def parse_spec(text: str, filename: str | None = None) -> GR1Spec:
    """Parse and check specification text."""
    return check_text(text, filename).spec


def read_source(path: str | Path) -> str:
    """Read a spec file as UTF-8; a missing or unreadable file is an ``InputError``."""
    try:
        with open(path, encoding="utf-8") as source:
            return source.read()
    except OSError as error:
        raise InputError(f"cannot read the file: {error.strerror or error}",
                         filename=str(path)) from None
    except UnicodeDecodeError as error:
        raise InputError(f"not UTF-8 text ({error.reason} at byte {error.start})",
                         filename=str(path)) from None


def load_spec(path: str | Path) -> GR1Spec:
    """Read and check a spec file."""
    return parse_spec(read_source(path), str(path))
