"""GR(1) games: the fixpoint solver, strategy and counterstrategy extraction.

Algorithms and names (z, y[j][r], x[j][r][i]) follow Bloem, Jobstmann, Piterman, Pnueli, Sa'ar,
"Synthesis of Reactive(1) Designs", Journal of Computer and System Sciences 78(3), 2012.

``solve(spec)`` returns a ``Solution``; ``synthesize(spec)`` an ``ExplicitStrategy`` or None;
``extract(solution)`` the explicit strategy of a solution; ``counterstrategy(solution)`` the
environment's strategy and a losing play; ``dump_symbolic`` the strategy as BDDs.
"""

from mtdra.gr1.counter import CounterStrategy, counterstrategy, env_fixpoint
from mtdra.gr1.extract import extract, initial_states, synthesize
from mtdra.gr1.solver import Cpre, Solution, Statistics, initial_condition_holds, solve
from mtdra.gr1.symbolic_strategy import dump_symbolic, strategy_relation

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
