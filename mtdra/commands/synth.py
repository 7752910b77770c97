"""``mtdra synth SPEC``: solve a GR(1) specification and write its strategy.

Exit codes: 0 realizable, 1 unrealizable, 2 bad input or I/O, 3 an internal error or an
exhausted ``--time-limit`` / ``--memory-limit``. Every output path is checked before the solve
(``mtdra.output.check_file``). ``-o FILE`` is written (atomically) only when the spec is
realizable; ``--counterstrategy FILE`` only when it is not.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TextIO

from mtdra.errors import InputError
from mtdra.output import check_file, write_text
from mtdra.resources import Progress, add_limit_options, limits
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics

if TYPE_CHECKING:
    from mtdra.gr1.bulk import StrategyTable
    from mtdra.strategy import ExplicitStrategy

EXIT_REALIZABLE = 0
EXIT_UNREALIZABLE = 1


@dataclass(frozen=True)
class SynthOptions:
    """What ``mtdra synth`` was asked to do, independent of argparse."""

    semantics: Semantics = Semantics.MEALY
    init: InitMode = InitMode.FORALL_EXISTS
    backend: str = "cudd"
    reorder: bool = False
    order: str = "related"
    output: str | None = None
    symbolic: str | None = None
    counterstrategy: str | None = None
    verbose: bool = False
    exclusive: bool = True
    progress: bool | None = None


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "synth", help="solve a GR(1) spec and write its strategy",
        description="Solve the GR(1) game of a specification. Exit 0 if it is realizable, "
                    "1 if not, 2 on bad input.")
    parser.add_argument("spec", help="specification file (.gr1)")
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="write the explicit strategy (strategy.json) when realizable")
    parser.add_argument("--semantics", choices=[s.value for s in Semantics], default=None,
                        help="who sees whom within a step (default: the scenario's semantics; "
                             "for a spec file mealy, as Slugs)")
    parser.add_argument("--init", choices=[m.value for m in InitMode], default="forall-exists",
                        help="quantification of the initial states (default: forall-exists)")
    parser.add_argument("--counterstrategy", metavar="FILE",
                        help="when unrealizable, write the environment's strategy as JSON")
    parser.add_argument("--symbolic", metavar="FILE",
                        help="when realizable, write the strategy as BDDs (dd JSON dump) and "
                             "FILE.vars.json; for games too large to enumerate")
    parser.add_argument("--backend", choices=["cudd", "autoref"], default="cudd",
                        help="BDD library (default: cudd)")
    parser.add_argument("--reorder", action="store_true",
                        help="enable dynamic variable reordering (off by default)")
    parser.add_argument("--order", choices=["related", "declaration", "index", "interleave"],
                        default="related",
                        help="BDD variable order: related (default) is the index order whose "
                             "integers compared with each other in the spec (at most three "
                             "together, four when two such groups are compared in one "
                             "conjunction) have their digits interleaved; index puts array "
                             "elements with equal indices side by side; interleave interleaves "
                             "the digits of all integers of equal width (fast on one-defender "
                             "grids, much "
                             "slower with many such integers); declaration keeps the "
                             "declaration order")
    parser.add_argument("--no-exclusive", dest="exclusive", action="store_false",
                        help="solve groups of mutually exclusive booleans (one proposition per "
                             "cell) as written, instead of as one integer each")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="also print BDD sizes of every part and the losing play")
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="report the fixpoint's iterations on stderr (default: for a solve "
                             "longer than a few seconds, when stderr is a terminal)")
    add_limit_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    with limits(args.time_limit, args.memory_limit):
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    from mtdra.inputs import default_semantics, load_spec_or_scenario

    outputs = [args.output, args.counterstrategy, args.symbolic]
    if args.symbolic is not None:
        outputs.append(args.symbolic + ".vars.json")
    given = [path for path in outputs if path is not None]
    if len(set(given)) < len(given):
        raise InputError("two outputs name the same file (-o, --counterstrategy, --symbolic)")
    for path in given:
        check_file(path, inputs=[args.spec])
    spec = load_spec_or_scenario(args.spec)
    options = SynthOptions(
        semantics=(Semantics(args.semantics) if args.semantics is not None
                   else default_semantics(args.spec)),
        init=InitMode(args.init),
        backend=args.backend,
        reorder=args.reorder,
        order=args.order,
        output=args.output,
        symbolic=args.symbolic,
        counterstrategy=args.counterstrategy,
        verbose=args.verbose,
        exclusive=args.exclusive,
        progress=True if args.verbose and args.progress is None else args.progress,
    )
    return synth(spec, options, sys.stdout)


def synth(spec: GR1Spec, options: SynthOptions, out: TextIO) -> int:
    """Solve ``spec``, report on ``out``, write the requested files; return the exit code."""
    import time

    # Each phase imports its own code, so that a run for the verdict loads no extraction.
    from mtdra.gr1.exclusive import compress, find_groups
    from mtdra.gr1.solver import solve

    if options.output is not None and options.output == options.counterstrategy:
        raise InputError("-o and --counterstrategy name the same file")
    progress = Progress("mtdra", options.progress)
    # Groups of exclusive booleans are solved as one integer each, and the strategy (explicit,
    # symbolic or the counterstrategy) is written back in the spec's own variables.
    started = time.perf_counter()
    groups = find_groups(spec, options.backend) if options.exclusive else ()
    grouping = time.perf_counter() - started
    solution = solve(compress(spec, groups) if groups else spec, options.semantics,
                     options.init, options.backend, options.reorder,
                     early_stop=options.counterstrategy is None, order=options.order,
                     progress=progress.report if progress.enabled else None)
    stats = solution.stats
    env_bits = sum(v.bits for v in spec.env_vars)
    sys_bits = sum(v.bits for v in spec.sys_vars)
    out.write(f"spec: {spec.name or spec.filename or '<unnamed>'}\n")
    out.write(f"semantics: {options.semantics.value}, init: {options.init.value}, "
              f"backend: {options.backend}{' (reordering)' if options.reorder else ''}, "
              f"order: {options.order}\n")
    out.write(f"variables: {len(spec.env_vars)} env ({env_bits} bits), "
              f"{len(spec.sys_vars)} sys ({sys_bits} bits)\n")
    if options.verbose:
        for v in spec.variables:
            out.write(f"  {v.owner.value} {v.name} : {v.type_text()}\n")
    if groups:
        out.write("exclusive groups solved as integers: "
                  + ", ".join(f"{g.name} ({g.size} booleans)" for g in groups) + "\n")
    nodes = stats.nodes
    out.write(f"BDD nodes: env_trans {nodes['env_trans']}, sys_trans {nodes['sys_trans']}, "
              f"winning {nodes['winning']}, manager {nodes['manager']}\n")
    if options.verbose:
        for name, count in nodes.items():
            out.write(f"  {name}: {count}\n")
    out.write(f"iterations: z {stats.z_iterations}, y {stats.y_iterations}, "
              f"x {stats.x_iterations}"
              f"{'' if solution.complete else ' (stopped early: initial condition lost)'}\n")
    seconds = ({"groups": grouping} if groups else {}) | dict(stats.seconds)
    if solution.realizable:
        if options.output is not None:
            started = time.perf_counter()
            from mtdra.gr1.extraction import extract, strategy_of

            if groups:
                from mtdra.gr1.exclusive import expand_strategy

                # Written back in the spec's own variables.
                strategy: ExplicitStrategy | StrategyTable = expand_strategy(
                    extract(solution), spec, groups)
            else:
                # Straight from arrays to the file for a large strategy (see strategy_of).
                strategy = strategy_of(solution)
            progress.phase()
            strategy.write(options.output, progress=lambda written: progress.report(
                f"writing {options.output}: {written / 2**20:.0f} MiB"))
            counts = strategy.state_count, strategy.transition_count
            seconds["extract"] = time.perf_counter() - started
            out.write(f"strategy: {counts[0]} states, {counts[1]} transitions -> "
                      f"{options.output}\n")
        if options.symbolic is not None:
            started = time.perf_counter()
            from mtdra.gr1.symbolic_strategy import dump_symbolic

            files = dump_symbolic(solution, options.symbolic, spec, groups)
            seconds["symbolic"] = time.perf_counter() - started
            out.write(f"symbolic strategy -> {files[0]}, {files[1]}\n")
    elif options.counterstrategy is not None:
        started = time.perf_counter()
        from mtdra.gr1.counter import counterstrategy
        from mtdra.gr1.exclusive import expand_counterstrategy

        counter = counterstrategy(solution)
        if groups:
            counter = expand_counterstrategy(counter, spec, groups)
        write_text(options.counterstrategy, counter.to_json())
        seconds["counterstrategy"] = time.perf_counter() - started
        out.write(f"counterstrategy: {len(counter.steps)} states -> "
                  f"{options.counterstrategy}\n")
        out.write("a losing play of the system:\n")
        out.write(counter.play_table() + "\n")
    out.write("time: " + ", ".join(f"{k} {v:.3f}s" for k, v in seconds.items()) + "\n")
    out.write("realizable\n" if solution.realizable else "unrealizable\n")
    return EXIT_REALIZABLE if solution.realizable else EXIT_UNREALIZABLE
