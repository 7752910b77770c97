"""``mtdra demo``: the paper's Example 1 through every stage of the pipeline that exists.

Stages, each writing its artefacts into the output folder: generate the spec from the scenario
(integer encoding), check it, synthesize a strategy, verify it independently; then the variant
where the defender may stay, which is unrealizable, with its counterstrategy. The command ends
with a summary listing every artefact. Each stage runs the same code path as the subcommand of
that name.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import shutil
import sys
from pathlib import Path
from typing import Any

from mtdra.errors import InputError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "demo", help="run the paper's Example 1 end to end",
        description="Run the pipeline on the paper's Example 1 and write every artefact "
                    "into the output folder. Exit 0 when every stage gave the expected answer.")
    parser.add_argument("--out", default="out", help="output folder (default: out)")
    parser.set_defaults(func=run)


def _call(argv: list[str], log: Path) -> int:
    """Run one ``mtdra`` subcommand, saving what it prints to ``log``."""
    from mtdra.cli import main

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer):
        code = main(argv)
    log.write_text(buffer.getvalue(), encoding="utf-8")
    return code


def run(args: argparse.Namespace) -> int:
    out = Path(args.out)
    scenarios = {name: EXAMPLES / f"{name}.yaml" for name in
                 ("paper_example1", "defender_may_stay")}
    for path in scenarios.values():
        if not path.is_file():
            raise InputError(f"example scenario not found at {path} (run from a source checkout)")
    out.mkdir(parents=True, exist_ok=True)
    artefacts: list[tuple[str, Path]] = []
    failures: list[str] = []

    def stage(title: str, argv: list[str], log: Path, expect: int, *files: Path) -> None:
        code = _call(argv, log)
        verdict = "ok" if code == expect else f"FAILED (exit {code}, expected {expect})"
        sys.stdout.write(f"[{title}] {verdict}: {' '.join(a for a in argv)}\n")
        if code != expect:
            failures.append(title)
        artefacts.extend((title, f) for f in (*files, log) if f.exists())

    for source in scenarios.values():
        copy = out / source.name
        shutil.copyfile(source, copy)
        artefacts.append(("scenario", copy))

    spec = out / "paper_example1.gr1"
    strategy = out / "strategy.json"
    stage("generate", ["generate", str(out / "paper_example1.yaml"), "-o", str(spec)],
          out / "generate.log", 0, spec)
    stage("check", ["check", str(spec)], out / "check.txt", 0)
    stage("synth", ["synth", str(spec), "-o", str(strategy)], out / "synth.txt", 0, strategy)
    stage("verify", ["verify", str(strategy)], out / "verify.txt", 0)

    stays = out / "defender_may_stay.gr1"
    counter = out / "counterstrategy.json"
    stage("generate (defender may stay)",
          ["generate", str(out / "defender_may_stay.yaml"), "-o", str(stays)],
          out / "generate_defender_may_stay.log", 0, stays)
    stage("synth (defender may stay)",
          ["synth", str(stays), "--counterstrategy", str(counter)],
          out / "synth_defender_may_stay.txt", 1, counter)

    sys.stdout.write("\nsummary: every artefact of this run\n")
    for title, path in artefacts:
        sys.stdout.write(f"  {title:<30} {path}\n")
    if failures:
        sys.stdout.write("stages that did not give the expected answer: "
                         + ", ".join(failures) + "\n")
        return 1
    return 0
