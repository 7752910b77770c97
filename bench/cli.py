"""``python -m bench``: measure mtdra against omega and Slugs on grid games.

Writes into ``--out`` (default ``out/bench``): the instances (scenario, spec, Slugs input,
omega's translation) under ``instances/``, every run's output under ``runs/``, and
``results.csv`` (one row per instance, tool and phase), ``runs.csv`` (one row per process, in
the order they ran), ``table.md`` (the table for ``docs/performance.md``, with the command and
the machine) and ``scaling.png`` (time against grid size). The table also goes to standard
output; progress goes to standard error.

Exit codes: 0 when every verdict agrees (timeouts allowed), 1 when verdicts differ or a run
failed, 2 on bad usage.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import shlex
import shutil
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from bench.instances import MIN_GRID, Instance, grid_instances, paper_instances, prepare
from bench.report import (
    Header,
    markdown,
    text_table,
    write_plot,
    write_results_csv,
    write_runs_csv,
)
from bench.runner import ERROR, Schedule, disagreements, run_schedule
from bench.tools import (
    DEFAULT_PHASES,
    PHASES,
    TOOL_NAMES,
    Mtdra,
    Omega,
    Slugs,
    Tool,
    compile_sources,
    installed_versions,
    omega_problem,
    slugs_binary,
    slugs_knows_only_realizability,
    warm_up,
)

EXIT_OK = 0
EXIT_DISAGREE = 1
EXIT_USAGE = 2


def _sizes(text: str) -> list[int]:
    try:
        sizes = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a list of integers: {text!r}") from None
    if any(n < MIN_GRID for n in sizes):
        raise argparse.ArgumentTypeError(f"grid sizes must be at least {MIN_GRID}")
    return sizes


def _names(text: str, known: Sequence[str], what: str) -> list[str]:
    """The comma-separated names of ``text``, each once, in their order; all in ``known``."""
    names = [part.strip() for part in text.split(",") if part.strip()]
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"unknown {what} {', '.join(unknown) or '(none)'}; choose from {','.join(known)}")
    return list(dict.fromkeys(names))


def _tools(text: str) -> list[str]:
    return _names(text, TOOL_NAMES, "tool")


def _phases(text: str) -> tuple[str, ...]:
    names = _names(text, PHASES, "phase")
    return tuple(p for p in PHASES if p in names)


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError("must be positive")
    return value


def _repeat(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m bench",
        description="Measure mtdra, omega and Slugs on the n x n scaling family and the "
                    "paper's Example 1: the verdict alone (realizability), the verdict and "
                    "an explicit strategy (synthesis), and, if asked, the verdict and a "
                    "symbolic strategy (symbolic), each run in a fresh process.")
    parser.add_argument("--sizes", type=_sizes, default=[16, 32, 64, 128], metavar="N,N,...",
                        help="grid sizes of the scaling family (default: 16,32,64,128; "
                             "an empty list for none)")
    parser.add_argument("--repeat", type=_repeat, default=3, metavar="N",
                        help="runs per tool, instance and phase; the table shows their median "
                             "(default: 3)")
    parser.add_argument("--timeout", type=_positive, default=600.0, metavar="SECONDS",
                        help="time limit of one run (default: 600)")
    parser.add_argument("--tools", type=_tools, default=list(TOOL_NAMES), metavar="T,T,...",
                        help="tools to measure, in the order they take turns (default: "
                             "mtdra,omega,slugs; omega needs 'import omega' to work, slugs "
                             "the environment variable SLUGS)")
    parser.add_argument("--phases", type=_phases, default=DEFAULT_PHASES, metavar="P,P,...",
                        help="what to measure, from realizability,synthesis,symbolic, measured "
                             "in that order (default: realizability,synthesis)")
    parser.add_argument("--out", type=Path, default=Path("out/bench"), metavar="DIR",
                        help="output folder (default: out/bench)")
    parser.add_argument("--python", metavar="PATH",
                        help="run mtdra and omega under this interpreter, with the packages "
                             "installed for it (for example a venv with a regular install, "
                             "pip install '.[bench]', as users have it); default: this "
                             "checkout under this interpreter")
    parser.add_argument("--paper", action=argparse.BooleanOptionalAction, default=True,
                        help="also measure the paper's Example 1 in both encodings and both "
                             "semantics (default: yes)")
    return parser


def _progress(text: str) -> None:
    sys.stderr.write(text + "\n")
    sys.stderr.flush()


def _choose_tools(names: list[str], out: Path, timeout: float,
                  python: str | None) -> tuple[list[Tool], list[str]]:
    """The tools that can run here, and a note for each one that cannot."""
    tools: list[Tool] = []
    notes: list[str] = []
    for name in names:
        if name == "mtdra":
            tools.append(Mtdra(python))
        elif name == "omega":
            problem = omega_problem(python)
            if problem is None:
                tools.append(Omega(python))
            else:
                notes.append(f"omega not measured: {problem}")
        elif name == "slugs":
            binary, problem = slugs_binary()
            if binary is None:
                notes.append(f"Slugs not measured: {problem}")
            else:
                flag = slugs_knows_only_realizability(binary, out / "runs" / "slugs-probe",
                                                      timeout)
                tools.append(Slugs(binary, flag))
    return tools, notes


def _command_line(argv: Sequence[str]) -> str:
    prefix = f"SLUGS={shlex.quote(os.environ['SLUGS'])} " if os.environ.get("SLUGS") else ""
    return prefix + shlex.join(["python", "-m", "bench", *argv])


def _standing_notes(tools: list[Tool], repeat: int, phases: Sequence[str]) -> list[str]:
    names = {t.name for t in tools}
    notes = [
        f"Times are wall times of a fresh process (median and minimum of {repeat} runs), "
        "interpreter start and imports included; peak RSS is that process's maximum resident "
        "set size. ratio = median time / mtdra's median time on the same instance and phase.",
        "realizability: the verdict only; synthesis: the verdict and a strategy. mtdra "
        "(`mtdra synth SPEC -o strategy.json`) writes an explicit strategy (reachable states), "
        "and so does Slugs (`--explicitStrategy --jsonOutput`).",
        *(["symbolic: the verdict and a strategy as BDDs, not listing states: mtdra `mtdra "
           "synth SPEC --symbolic FILE`, Slugs `--symbolicStrategy SPEC FILE`, omega its "
           "synthesis again."] if "symbolic" in phases else []),
        "A run over the time limit is killed and shown as `> T s`; that tool's remaining "
        "repetitions, and its runs of the same phase on larger grids, are skipped (after a "
        "timeout of the verdict, also its strategy).",
        "mtdra runs with its defaults (variable order `related`, no dynamic reordering); omega "
        "and Slugs run with theirs (CUDD with dynamic reordering).",
    ]
    if "omega" in names:
        notes.append("omega reads the spec translated beforehand (`bench/omega_peer.py`, as "
                     "`tests/exporters/test_omega.py`), so its time leaves out mtdra's parser; "
                     "its synthesis is `make_streett_transducer`, a strategy as one BDD that does "
                     "not list states, so it does less than the other two.")
    if "slugs" in names:
        notes.append("Slugs reads `mtdra export --format slugsin`; it solves Mealy games "
                     "only and has no rows for the Moore instances.")
    return notes


def main(argv: Sequence[str] | None = None) -> int:
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except SystemExit as stop:
        return EXIT_OK if stop.code == 0 else EXIT_USAGE
    started = time.perf_counter()
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    python = None
    if args.python is not None:
        found = shutil.which(args.python)
        if found is None:
            _progress(f"error: --python {args.python}: not an executable")
            return EXIT_USAGE
        python = os.path.abspath(found)
    tools, notes = _choose_tools(args.tools, out, args.timeout, python)
    for note in notes:
        _progress(note)
    if not tools:
        _progress("error: no tool can run")
        return EXIT_USAGE
    instances: list[Instance] = grid_instances(args.sizes)
    if args.paper:
        instances += paper_instances()
    names = {t.name for t in tools}
    compile_sources()
    warm_up(out, python)
    prepared = []
    for instance in instances:
        _progress(f"preparing {instance.name}")
        files = prepare(instance, out / "instances", slugs="slugs" in names,
                        omega="omega" in names)
        prepared.append((instance, files))
    schedule = Schedule(prepared, tools, args.repeat, args.timeout, out / "runs", python,
                        args.phases)
    results, records = run_schedule(schedule, _progress)

    disagree = disagreements(results)
    failed = [r for r in results if r.status == ERROR]
    header = Header(
        command=_command_line(args_list),
        date=datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        machine=platform.machine(),
        python=installed_versions(python, "python")[0],
        cpus=os.cpu_count() or 0,
        tools=[t.describe() for t in tools],
        notes=notes + _standing_notes(tools, args.repeat, args.phases),
    )
    write_results_csv(out / "results.csv", results, args.timeout)
    write_runs_csv(out / "runs.csv", records)
    (out / "table.md").write_text(markdown(results, args.timeout, header, disagree),
                                  encoding="utf-8")
    write_plot(out / "scaling.png", results, args.timeout)

    sys.stdout.write(text_table(results, args.timeout))
    for line in disagree:
        sys.stdout.write(line + "\n")
    for r in failed:
        sys.stdout.write(f"FAILED {r.instance.name} {r.tool} {r.phase}: {r.note}\n")
    elapsed = time.perf_counter() - started
    sys.stdout.write(f"{len(records)} runs in {elapsed:.1f} s; results in {out}/ "
                     "(results.csv, runs.csv, table.md, scaling.png)\n")
    return EXIT_DISAGREE if disagree or failed else EXIT_OK
