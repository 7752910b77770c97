"""Explicit strategy extraction from the rings of Bloem et al. 2012 (Sect. 5).

Names follow the paper (see ``mtdra.gr1.solver``): W the winning region, ``y[j][r]`` and
``x[j][r][i]`` the rings of the final z iteration. The memory is ``j``, the index of the
system goal J_s^j being pursued. From a state s with memory j, let r be the least ring with
s ∈ y[j][r] and i the least index with s ∈ x[j][r][i]. The system's next values y' are chosen
from the first non-empty level

1. ρs ∧ J_s^j ∧ W'                        (reach the goal, stay winning);
2. ρs ∧ y[j][r-1]'                         (move to a lower ring; absent for r = 0);
3. ρs ∧ ¬J_e^i ∧ x[j][r][i]'               (stay, violating assumption i),

each level including the ones above it, and within it the smallest y' (spec order, values
ascending, false < true). Under Mealy the choice is made for each legal x' separately; under
Moore once per state, requiring it to work for every legal x' (∀x'. ρe → level). The memory
becomes j+1 mod n when the transition taken satisfies J_s^j, else stays j. Every successor
lies in W, so the ring argument of the paper applies at every step.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping

from mtdra.gr1.solver import Solution, solve
from mtdra.spec.ast import Side
from mtdra.spec.gr1spec import GR1Spec, InitMode, Kind, Semantics, Variable
from mtdra.strategy import (
    ExplicitStrategy,
    StrategyState,
    StrategyTransition,
    StrategyVariable,
)
from mtdra.symbolic import Node, Valuation, VarTable

State = tuple[tuple[int, ...], int]
"""A strategy state: the values of all variables in spec order (booleans as 0/1) and memory."""


def synthesize(
    spec: GR1Spec,
    semantics: Semantics = Semantics.MEALY,
    init: InitMode = InitMode.FORALL_EXISTS,
    backend: str = "cudd",
    reorder: bool = False,
) -> ExplicitStrategy | None:
    """Solve ``spec`` and return its explicit strategy, or None if it is unrealizable."""
    solution = solve(spec, semantics, init, backend, reorder)
    if not solution.realizable:
        return None
    return extract(solution)


def initial_states(solution: Solution) -> list[Valuation]:
    """The strategy's initial valuations per the InitMode, sorted, duplicates removed.

    FORALL_EXISTS: for each legal initial env valuation, the smallest sys valuation with
    θs ∧ W. FORALL_FORALL: every joint valuation of θe ∧ θs. EXISTS_FORALL: the smallest sys
    valuation that is good for every legal env valuation, paired with each of them.
    EXISTS_EXISTS: the smallest joint valuation of θe ∧ θs ∧ W.
    """
    game, m = solution.game, solution.game.manager
    table, env_vars, sys_vars = game.table, game.env_vars, game.sys_vars
    theta_e, theta_s, winning = game.env_init, game.sys_init, solution.winning
    order = game.spec.variables
    result: list[Valuation] = []
    if solution.init is InitMode.FORALL_EXISTS:
        for env in table.enumerate(theta_e, env_vars):
            good = table.restrict(theta_s & winning, env)
            sys = table.pick(good, sys_vars)
            if sys is not None:
                result.append(_merge(order, env, sys))
    elif solution.init is InitMode.FORALL_FORALL:
        result.extend(table.enumerate(theta_e & theta_s, order))
    elif solution.init is InitMode.EXISTS_FORALL:
        env_digits = game.digits(env_vars, False)
        good = m.forall(env_digits, ~theta_e | (theta_s & winning))
        sys = table.pick(good, sys_vars)
        if sys is not None:
            for env in table.enumerate(theta_e, env_vars):
                result.append(_merge(order, env, sys))
    else:
        joint = table.pick(theta_e & theta_s & winning, order)
        if joint is not None:
            result.append(joint)
    return sorted(result, key=lambda values: _key(order, values))


def _merge(order: tuple[Variable, ...], *parts: Mapping[str, bool | int]) -> Valuation:
    merged: dict[str, bool | int] = {}
    for part in parts:
        merged.update(part)
    return {v.name: merged[v.name] for v in order}


def _key(order: tuple[Variable, ...], values: Mapping[str, bool | int]) -> tuple[int, ...]:
    return tuple(int(values[v.name]) for v in order)


class _Chooser:
    """The system's choice function of the module docstring, with per-(j, r, i) caches."""

    def __init__(self, solution: Solution) -> None:
        self.solution = solution
        self.game = solution.game
        self.table = solution.game.table
        self._levels: dict[tuple[int, int, int], tuple[Node, Node, Node]] = {}
        self._winning_next = self.table.prime(solution.winning)

    def rank(self, state: Valuation, j: int) -> tuple[int, int]:
        """The least ring r with state ∈ y[j][r] and the least i with state ∈ x[j][r][i]."""
        m = self.game.manager
        for r, ring in enumerate(self.solution.y[j]):
            if self.table.restrict(ring, state) == m.true:
                for i, x in enumerate(self.solution.x[j][r]):
                    if self.table.restrict(x, state) == m.true:
                        return r, i
        raise RuntimeError(f"internal error: state {state} outside the rings of goal {j}")

    def levels(self, j: int, r: int, i: int) -> tuple[Node, Node, Node]:
        key = (j, r, i)
        if key not in self._levels:
            game, table, sol = self.game, self.table, self.solution
            first = game.sys_goals[j] & self._winning_next
            second = first | table.prime(sol.y[j][r - 1]) if r > 0 else first
            third = second | (~game.env_goals[i] & table.prime(sol.x[j][r][i]))
            self._levels[key] = (first, second, third)
        return self._levels[key]


def extract(solution: Solution) -> ExplicitStrategy:
    """The explicit strategy of a realizable, complete Solution (breadth-first, deterministic).

    Raises ``ValueError`` if the solution is not realizable or was stopped early.
    """
    if not (solution.realizable and solution.complete):
        raise ValueError("extract needs a complete solution of a realizable spec")
    game, table = solution.game, solution.game.table
    m = game.manager
    order, env_vars, sys_vars = game.spec.variables, game.env_vars, game.sys_vars
    n_goals = len(game.sys_goals)
    chooser = _Chooser(solution)
    env_digits = game.digits(env_vars, True)

    ids: dict[State, int] = {}
    queue: deque[tuple[Valuation, int]] = deque()
    states: list[StrategyState] = []
    transitions: list[StrategyTransition] = []

    def visit(values: Valuation, memory: int) -> int:
        key = (_key(order, values), memory)
        if key not in ids:
            ids[key] = len(ids)
            queue.append((values, memory))
            states.append(StrategyState(ids[key], _json_values(order, values), memory))
        return ids[key]

    initial = tuple(dict.fromkeys(visit(v, 0) for v in initial_states(solution)))
    while queue:
        values, j = queue.popleft()
        source = ids[(_key(order, values), j)]
        r, i = chooser.rank(values, j)
        levels = [table.restrict(level, values) for level in chooser.levels(j, r, i)]
        env_moves = table.restrict(game.env_trans, values)
        sys_moves = table.restrict(game.sys_trans, values)
        goal = table.restrict(game.sys_goals[j], values)
        moore_answer: Valuation | None = None
        if solution.semantics is Semantics.MOORE and env_moves != m.false:
            moore_answer = _first_pick(
                table,
                [m.forall(env_digits, ~env_moves | (sys_moves & lv)) for lv in levels],
                sys_vars,
            )
        for inputs in table.enumerate(env_moves, env_vars, primed=True):
            if moore_answer is None:
                answer_sets = [table.restrict(sys_moves & lv, inputs, True) for lv in levels]
                answer = _first_pick(table, answer_sets, sys_vars)
            else:
                answer = moore_answer
            step = {**inputs, **answer}
            hit = table.restrict(goal, step, primed=True) == m.true
            target = visit(_merge(order, step), (j + 1) % n_goals if hit else j)
            transitions.append(
                StrategyTransition(source, tuple(inputs[v.name] for v in env_vars), target)
            )
    return _explicit(solution, initial, states, transitions)


def _first_pick(
    table: VarTable, candidates: list[Node], sys_vars: tuple[Variable, ...]
) -> Valuation:
    for candidate in candidates:
        answer = table.pick(candidate, sys_vars, primed=True)
        if answer is not None:
            return answer
    raise RuntimeError("internal error: no winning answer from a winning state")


def _json_values(
    order: tuple[Variable, ...], values: Mapping[str, bool | int]
) -> tuple[bool | int, ...]:
    return tuple(bool(values[v.name]) if v.is_bool else int(values[v.name]) for v in order)


def _explicit(
    solution: Solution,
    initial: tuple[int, ...],
    states: list[StrategyState],
    transitions: list[StrategyTransition],
) -> ExplicitStrategy:
    spec = solution.game.spec
    goal_names = tuple(p.name for p in spec.parts_of(Side.GUARANTEE, Kind.LIVENESS))
    return ExplicitStrategy(
        spec_name=spec.name,
        spec_filename=spec.filename,
        spec_text=spec.source,
        semantics=solution.semantics.value,
        init=solution.init.value,
        variables=tuple(strategy_variable(v) for v in spec.variables),
        goals=goal_names,
        initial=initial,
        states=tuple(states),
        transitions=tuple(sorted(transitions, key=lambda t: (t.source, _order(t.inputs)))),
    )


def _order(values: tuple[bool | int, ...]) -> tuple[int, ...]:
    return tuple(int(v) for v in values)


def strategy_variable(variable: Variable) -> StrategyVariable:
    """The strategy-file record of a specification variable."""
    return StrategyVariable(
        name=variable.name,
        owner=variable.owner.value,
        is_bool=variable.is_bool,
        lo=variable.lo,
        hi=variable.hi,
        auxiliary=variable.auxiliary,
    )
