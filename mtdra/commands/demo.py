"""``mtdra demo``: the paper's Example 1 through every stage of the pipeline that exists.

Each stage writes its artefact into the output folder and the command ends with a summary
listing them. Stages are added as the pipeline grows.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
from pathlib import Path
from typing import Any

from mtdra.errors import InputError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "demo", help="run the paper's Example 1 end to end",
        description="Run the pipeline on the paper's Example 1 and write every artefact "
                    "into the output folder.")
    parser.add_argument("--out", default="out", help="output folder (default: out)")
    parser.set_defaults(func=run)


def _stage(title: str, artefacts: list[Path], path: Path, text: str) -> None:
    path.write_text(text, encoding="utf-8")
    artefacts.append(path)
    sys.stdout.write(f"[{title}] {path}\n")


def run(args: argparse.Namespace) -> int:
    from mtdra.commands import check

    source = EXAMPLES / "paper_example1.gr1"
    if not source.is_file():
        raise InputError(f"example spec not found at {source} (run from a source checkout)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    artefacts: list[Path] = []

    spec_path = out / "paper_example1.gr1"
    _stage("spec", artefacts, spec_path, source.read_text(encoding="utf-8"))

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        check.run(argparse.Namespace(spec=str(spec_path), explain=False))
    _stage("check", artefacts, out / "check.txt", buffer.getvalue())

    sys.stdout.write("\nsummary:\n")
    for path in artefacts:
        sys.stdout.write(f"  {path}\n")
    return 0
