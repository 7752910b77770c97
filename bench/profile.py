"""Where ``mtdra synth`` spends its time: per phase, per kind of code and per BDD operation.

``python -m bench.profile SPEC [-o STRATEGY | --symbolic FILE] [--rate HZ] [--runs N] [--raw
FILE]`` runs ``mtdra synth SPEC`` (with ``-o`` it writes the explicit strategy too, with
``--symbolic`` the strategy as BDDs; ``--runs`` times, samples pooled)
under py-spy (``pip install py-spy``; it is not one of mtdra's dependencies), sampling native
frames as well as Python ones, and prints three tables from the samples:

* phases: which step of the run each sample is in, found from the mtdra functions on its stack
  (imports, parse, build, solve, and the extraction's steps);
* kinds: what the sample's innermost frame is running: CUDD's C code (the library itself,
  inside dd's extension), dd's Cython glue, numpy's C code, the C library (system calls such
  as writing the file), or the Python interpreter (our code, lark, the json and other
  modules). The share outside CUDD is everything but the first; the interpreter's share is
  the Python overhead proper;
* operations: for the samples in CUDD, the dd call they are in (``and_exists``, ``exist``,
  ``let``, the operators ``&``, ``|``, ``~``, ...).

``--raw FILE`` reads a py-spy raw file (``--format raw``) instead of running anything.
"""

from __future__ import annotations

import argparse
import collections
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

PHASES = (
    # (name, a function on the stack that marks it), the first found from the top wins.
    ("write the file", ("json_chunks", "item_blocks", "write_chunks", "bdd_json")),
    ("extract: number the states", ("_number",)),
    ("extract: enumerate transitions", ("_assignments", "_arrays")),
    ("extract: smallest answers", ("smallest_answers",)),
    ("extract: strategy relation", ("StrategyRelation", "for_states", "strategy_relation",
                                    "disjunction")),
    ("extract: reached states", ("chosen_transitions",)),
    ("extract: groups written back", ("expand_symbolic", "expand_strategy",
                                      "expand_counterstrategy")),
    ("extract: other", ("extract_table", "extract", "walk", "_explicit_strategy",
                        "_symbolic_strategy", "symbolic_strategy")),
    ("build", ("build_game",)),
    ("solve", ("_Fixpoint", "initial_condition_holds", "solve")),
    ("exclusive groups", ("find_groups",)),
    ("parse", ("parse_spec", "load_spec_or_scenario")),
    ("imports", ("_find_and_load",)),
)
KINDS = ("CUDD", "dd glue (Cython)", "numpy", "C library", "Python interpreter")


@dataclass(frozen=True)
class Frame:
    name: str
    where: str


def parse_raw(lines: Iterable[str]) -> list[tuple[list[Frame], int]]:
    """py-spy's raw format: one stack per line, frames outermost first, separated by ``;``,
    then a space and the sample count."""
    stacks = []
    for line in lines:
        line = line.rstrip("\n")
        if not line:
            continue
        text, _, count = line.rpartition(" ")
        frames = []
        for part in text.split(";"):
            name, _, where = part.partition(" (")
            frames.append(Frame(name, where.rstrip(")")))
        stacks.append((frames, int(count)))
    return stacks


def phase_of(frames: Sequence[Frame]) -> str:
    names = {part for f in frames if ".py:" in f.where or f.where.startswith("<")
             for part in f.name.split(".")}
    for phase, markers in PHASES:
        if names.intersection(markers):
            return phase
    return "other"


def kind_of(frames: Sequence[Frame]) -> str:
    """The kind of code of the innermost frame; a frame of the C library counts as such only
    when the frame that called it is Python's (else as its caller, e.g. CUDD reading the
    clock)."""
    for depth, frame in enumerate(reversed(frames)):
        where = frame.where
        if "libc.so" in where or "libm.so" in where or "ld-linux" in where:
            continue
        kind = _kind(frame)
        if depth and kind == "Python interpreter":
            return "C library"
        return kind
    return "C library"


def _kind(frame: Frame) -> str:
    where = frame.where
    if "dd/cudd" in where and ".so" in where:
        return "CUDD"
    if where.startswith("dd/") and ".pyx" in where:
        return "dd glue (Cython)"
    if "numpy" in where and ".so" in where:
        return "numpy"
    return "Python interpreter"


def operation_of(frames: Sequence[Frame]) -> str:
    """The innermost dd call (a frame of dd's Cython source) of a sample."""
    for frame in reversed(frames):
        if frame.where.startswith("dd/") and ".pyx" in frame.where:
            return frame.name
    return "?"


def tables(stacks: list[tuple[list[Frame], int]]) -> str:
    total = sum(count for _, count in stacks) or 1
    by_phase: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
    operations: collections.Counter[str] = collections.Counter()
    for frames, count in stacks:
        kind = kind_of(frames)
        by_phase[phase_of(frames)][kind] += count
        if kind == "CUDD":
            operations[operation_of(frames)] += count
    order = [p for p, _ in PHASES] + ["other"]
    lines = ["| phase | share | " + " | ".join(KINDS) + " |",
             "|---|---:|" + "---:|" * len(KINDS)]
    kinds_total: collections.Counter[str] = collections.Counter()
    for phase in order:
        counts = by_phase.get(phase)
        if not counts:
            continue
        kinds_total.update(counts)
        phase_total = sum(counts.values())
        lines.append(f"| {phase} | {_pct(phase_total, total)} | "
                     + " | ".join(_pct(counts[k], total) for k in KINDS) + " |")
    lines.append("| all | 100.0% | " + " | ".join(_pct(kinds_total[k], total) for k in KINDS)
                 + " |")
    lines += ["", f"samples: {total}; outside CUDD: {_pct(total - kinds_total['CUDD'], total)}; "
              f"in the Python interpreter: {_pct(kinds_total['Python interpreter'], total)}", "",
              "| dd operation (samples in CUDD) | share of all samples |", "|---|---:|"]
    for name, count in operations.most_common(12):
        lines.append(f"| {name} | {_pct(count, total)} |")
    return "\n".join(lines) + "\n"


def _pct(part: int, whole: int) -> str:
    return f"{100.0 * part / whole:.1f}%"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.profile", description=__doc__.split(
        "\n")[0])
    parser.add_argument("spec", nargs="?", help="the .gr1 specification to synthesize")
    written = parser.add_mutually_exclusive_group()
    written.add_argument("-o", "--output", help="also write the explicit strategy (synthesis)")
    written.add_argument("--symbolic", metavar="FILE",
                         help="also write the strategy as BDDs (synthesis, symbolic)")
    parser.add_argument("--rate", type=int, default=250, help="samples per second (250)")
    parser.add_argument("--runs", type=int, default=1,
                        help="run it this many times and pool the samples (1); on a shared "
                             "machine a single run's shares vary by several points")
    parser.add_argument("--raw", type=Path, help="read this py-spy raw file instead")
    args = parser.parse_args(argv)
    if args.raw is not None:
        try:
            text = args.raw.read_text(encoding="utf-8")
        except OSError as error:
            sys.stderr.write(f"{args.raw}: error: {error.strerror}\n")
            return 2
        sys.stdout.write(tables(parse_raw(text.splitlines())))
        return 0
    if args.spec is None:
        parser.error("give a SPEC, or --raw FILE")
    spy = shutil.which("py-spy") or str(Path(sys.executable).with_name("py-spy"))
    if not Path(spy).exists():
        sys.stderr.write("error: py-spy is not installed (pip install py-spy)\n")
        return 2
    if args.runs < 1:
        parser.error("--runs must be at least 1")
    synth = [sys.executable, "-m", "mtdra.cli", "synth", args.spec]
    if args.output:
        synth += ["-o", args.output]
    if args.symbolic:
        synth += ["--symbolic", args.symbolic]
    samples: list[str] = []
    with tempfile.TemporaryDirectory() as folder:
        raw = Path(folder) / "samples.txt"
        for _ in range(args.runs):
            raw.unlink(missing_ok=True)
            run = subprocess.run([spy, "record", "--native", "--rate", str(args.rate),
                                  "--format", "raw", "-o", str(raw), "--", *synth],
                                 capture_output=True, text=True, check=False)
            if not raw.exists():
                sys.stderr.write(run.stderr)
                return 2
            samples += raw.read_text(encoding="utf-8").splitlines()
    sys.stdout.write(tables(parse_raw(samples)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
