"""The Python API: the few entry points a script needs, re-exported by ``mtdra``.

Each takes and returns the same objects the command line uses, so a script and ``mtdra synth``
give the same answers and write the same files::

    import mtdra

    spec = mtdra.load("my_spec.gr1")        # a spec (.gr1) or a grid scenario (.yaml)
    strategy = mtdra.synthesize(spec)       # None when unrealizable
    if strategy is not None:
        print(mtdra.verify_strategy(strategy).report())  # the independent check
        strategy.write("strategy.json")  # the file `mtdra synth -o` writes

Errors in the input raise :class:`mtdra.MtdraError` (a ``SpecError`` or an ``InputError``)
whose text is the located message the command line prints.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from mtdra.exporters.registry import SPEC_FORMATS, spec_exporters
from mtdra.formats.strategy_file import read_spec_source
from mtdra.gr1.counter import CounterStrategy
from mtdra.gr1.options import DEFAULT_OPTIONS, SolverOptions
from mtdra.gr1.pipeline import Products, Result
from mtdra.gr1.pipeline import synthesize as _synthesize
from mtdra.hybrid.automaton import ControllerOptions, HybridRun, Samples, sample
from mtdra.hybrid.closed_loop import DiscreteRun, drive, run_strategy
from mtdra.hybrid.defenders import CounterDefender, parse_defender
from mtdra.inputs import example_path, load_spec_or_scenario
from mtdra.scenario.model import Scenario
from mtdra.scenario.model import load_scenario as _load_scenario
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import GR1Spec
from mtdra.strategy import ExplicitStrategy
from mtdra.verify.report import CheckResult
from mtdra.verify.strategy_check import check_strategy

__all__ = [
    "Simulation",
    "SolverOptions",
    "counterstrategy",
    "example_path",
    "export",
    "load",
    "load_scenario",
    "simulate",
    "solve",
    "synthesize",
    "verify_strategy",
]


def load(path: str | Path) -> GR1Spec:
    """The checked spec of a spec file (``.gr1``) or of a grid scenario (``.yaml``, whose spec
    is generated in the integer encoding, as ``mtdra generate`` writes it)."""
    return load_spec_or_scenario(path)


def load_scenario(path: str | Path) -> Scenario:
    """A grid scenario read from its YAML file and validated."""
    return _load_scenario(path)


def solve(spec: GR1Spec, options: SolverOptions = DEFAULT_OPTIONS, **choices: Any) -> Result:
    """The verdict of ``spec``'s game with its winning region and statistics (``.realizable``,
    ``.winning``, ``.stats``), as ``mtdra synth SPEC`` finds it. ``choices`` override fields of
    ``options`` by name: ``solve(spec, semantics=Semantics.MOORE)``."""
    return _synthesize(spec, replace(options, **choices))


def synthesize(spec: GR1Spec, options: SolverOptions = DEFAULT_OPTIONS,
               **choices: Any) -> ExplicitStrategy | None:
    """The explicit strategy of ``spec`` (write it with ``.write(path)``: the file
    ``mtdra synth -o`` writes), or None when the spec is unrealizable. ``choices`` override
    fields of ``options``, as for :func:`solve`."""
    return _synthesize(spec, replace(options, **choices), Products(strategy=True)).explicit()


def counterstrategy(spec: GR1Spec, options: SolverOptions = DEFAULT_OPTIONS,
                    **choices: Any) -> CounterStrategy:
    """The environment's winning strategy of an unrealizable spec, with a play the system
    loses (the file ``mtdra synth --counterstrategy`` writes). ``choices`` override fields of
    ``options``, as for :func:`solve`. Raises ``ValueError`` when the spec is realizable."""
    result = _synthesize(spec, replace(options, **choices), Products(counterstrategy=True))
    if result.counterstrategy is None:
        raise ValueError("the spec is realizable: the environment has no winning strategy")
    return result.counterstrategy


def verify_strategy(strategy: ExplicitStrategy | Mapping[str, Any] | str | Path,
           spec: GR1Spec | None = None) -> CheckResult:
    """Check a strategy against every environment of ``spec``, with the independent verifier
    (the code behind ``mtdra-verify``, which shares nothing with the solver). ``strategy`` is an
    :class:`ExplicitStrategy`, its JSON data, or the path of a strategy file; ``spec`` defaults
    to the spec the strategy embeds. ``.ok`` is the verdict, ``.report()`` its text."""
    if isinstance(strategy, ExplicitStrategy):
        data: Any = strategy.to_dict()
    elif isinstance(strategy, (str, Path)):
        data = json.loads(Path(strategy).read_text(encoding="utf-8"))
    else:
        data = strategy
    if spec is None:
        source = read_spec_source(data)  # InputError if the file is not a strategy
        spec = parse_spec(source.text, source.filename)
    return check_strategy(data, spec)


def export(spec: GR1Spec, format: str) -> str:
    """The spec's text in another tool's format: one of ``SPEC_FORMATS`` (``structuredslugs``,
    ``slugsin``, ``smv``, ``tlsf``), as ``mtdra export --format`` writes it."""
    exporters = spec_exporters()
    if format not in exporters:
        raise ValueError(f"unknown format {format!r}; one of {', '.join(SPEC_FORMATS)}")
    return exporters[format](spec)


@dataclass(frozen=True)
class Simulation:
    """One closed-loop run: the discrete play on the grid, the continuous trajectories of every
    vehicle (attacker first), and their samples in time."""

    discrete: DiscreteRun
    hybrid: HybridRun
    samples: Samples


def simulate(strategy: ExplicitStrategy | Mapping[str, Any], scenario: Scenario,
             defender: str = "greedy", steps: int = 100,
             options: ControllerOptions | None = None) -> Simulation:
    """Drive the attacker by ``strategy`` against a defender behaviour (the texts of
    ``mtdra simulate --defender``: ``greedy``, ``camp``, ``random:SEED``,
    ``sequence:P41,P31,...``) for at most ``steps`` moves, then through the hybrid controller in
    continuous space. The strategy is not verified here: call :func:`verify_strategy` first."""
    data = strategy.to_dict() if isinstance(strategy, ExplicitStrategy) else strategy
    behaviour = parse_defender(defender, scenario)
    if isinstance(behaviour, CounterDefender):
        raise ValueError("a counterstrategy drives the defenders of an unrealizable scenario; "
                         "use mtdra simulate for that")
    discrete = run_strategy(data, scenario, behaviour, steps)
    hybrid = drive(scenario, discrete, options)
    return Simulation(discrete, hybrid, sample(hybrid))
