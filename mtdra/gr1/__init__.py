"""GR(1) games: the fixpoint solver, strategy and counterstrategy extraction.

Algorithms and names (z, y[j][r], x[j][r][i]) follow Bloem, Jobstmann, Piterman, Pnueli, Sa'ar,
"Synthesis of Reactive(1) Designs", Journal of Computer and System Sciences 78(3), 2012.

``solve(spec)`` returns a ``Solution``; ``synthesize(spec)`` an ``ExplicitStrategy`` or None;
``extract(solution)`` the explicit strategy of a solution; ``counterstrategy(solution)`` the
environment's strategy and a losing play; ``dump_symbolic`` the strategy as BDDs.

The names are loaded from their modules on first use, so that ``mtdra synth`` asking only for
the verdict does not import the extraction code (about 10 ms of a 0.25 s run).
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from mtdra.gr1.counter import CounterStrategy, counterstrategy, env_fixpoint
    from mtdra.gr1.extraction import extract, initial_states, synthesize
    from mtdra.gr1.solver import Cpre, Solution, Statistics, initial_condition_holds, solve
    from mtdra.gr1.symbolic_strategy import dump_symbolic, strategy_relation

_MODULES = {
    "CounterStrategy": "counter", "counterstrategy": "counter", "env_fixpoint": "counter",
    "extract": "extraction", "initial_states": "extraction", "synthesize": "extraction",
    "Cpre": "solver", "Solution": "solver", "Statistics": "solver",
    "initial_condition_holds": "solver", "solve": "solver",
    "dump_symbolic": "symbolic_strategy", "strategy_relation": "symbolic_strategy",
}

__all__ = [
    "CounterStrategy",
    "Cpre",
    "Solution",
    "Statistics",
    "counterstrategy",
    "dump_symbolic",
    "env_fixpoint",
    "extract",
    "initial_condition_holds",
    "initial_states",
    "solve",
    "strategy_relation",
    "synthesize",
]


def __getattr__(name: str) -> Any:
    module = _MODULES.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value
