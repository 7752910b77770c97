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
from dataclasses import dataclass

from mtdra.gr1.solver import Solution, solve
from mtdra.gr1.symbolic_strategy import StrategyRelation
from mtdra.spec.ast import Side
from mtdra.spec.gr1spec import GR1Spec, InitMode, Kind, Semantics, Variable
from mtdra.strategy import (
    ExplicitStrategy,
    StrategyState,
    StrategyTransition,
    StrategyVariable,
)
from mtdra.symbolic import Manager, Node, Valuation, VarTable, and_exists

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


def extract(solution: Solution) -> ExplicitStrategy:
    """The explicit strategy of a realizable, complete Solution (breadth-first, deterministic):
    built in bulk by ``mtdra.gr1.bulk`` where that applies, else by :func:`walk`; the two give
    the same strategy. Raises ``ValueError`` if the solution is not realizable or was stopped
    early."""
    from mtdra.gr1.bulk import extract_table

    table = extract_table(solution)
    return table.to_explicit() if table is not None else walk(solution)


def walk(solution: Solution) -> ExplicitStrategy:
    """The explicit strategy of a realizable, complete Solution, state by state.

    How: :func:`chosen_transitions` gives, for each memory j, the states the strategy reaches
    and the transitions it takes from them; each state then needs a cofactor or two and an
    enumeration of its few transitions, in place of a search per legal x'.

    Raises ``ValueError`` if the solution is not realizable or was stopped early.
    """
    if not (solution.realizable and solution.complete):
        raise ValueError("extract needs a complete solution of a realizable spec")
    game, table = solution.game, solution.game.table
    m = game.manager
    order, env_vars = game.spec.variables, game.env_vars
    starts = initial_states(solution)
    chosen = chosen_transitions(solution, starts)
    care = set(game.digits(env_vars, True)) | set(game.digits(game.sys_vars, True))
    env_decode = _Decoder(table, env_vars)
    step_decode = _Decoder(table, order)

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

    initial = tuple(dict.fromkeys(visit(v, 0) for v in starts))
    while queue:
        values, j = queue.popleft()
        source = ids[(_key(order, values), j)]
        steps: list[tuple[tuple[int, ...], Valuation, Valuation, int]] = []
        for moves, memory in chosen.moves(table.assignment(values), j):
            for bits in m.pick_iter(moves, care_vars=care):
                inputs = env_decode(bits)
                steps.append((_key(env_vars, inputs), inputs, step_decode(bits), memory))
        # Successors in ascending order of the inputs: the numbers of new states depend on the
        # order in which they are first met.
        steps.sort(key=lambda item: item[0])
        for _, inputs, step, memory in steps:
            target = visit(step, memory)
            transitions.append(
                StrategyTransition(source, tuple(inputs[v.name] for v in env_vars), target)
            )
    return _explicit(solution, initial, states, transitions)


@dataclass(frozen=True)
class ChosenTransitions:
    """The transitions the explicit strategy takes, for each memory j: ``reached[j]`` the states
    it reaches with memory j, and ``parts[j]`` its transitions from them, as predicates of
    (s, x', y'): those that meet J_s^j (the memory becomes j+1 mod n), then the others (it
    stays j)."""

    manager: Manager
    reached: tuple[Node, ...]
    parts: tuple[tuple[Node, Node], ...]

    def moves(self, here: Mapping[str, bool], j: int) -> list[tuple[Node, int]]:
        """The chosen transitions from the reached state ``here`` (its digits) with memory j,
        as predicates of (x', y'), each with the memory after it."""
        m = self.manager
        following = (j + 1) % len(self.parts)
        meet, miss = (m.let(here, part) for part in self.parts[j])
        return [(node, memory) for node, memory in ((meet, following), (miss, j))
                if node != m.false]


def chosen_transitions(solution: Solution, starts: list[Valuation]) -> ChosenTransitions:
    """The states reached from ``starts`` (with memory 0) and the transitions taken, found
    breadth first: for each layer of new states, the strategy relation is built for those
    states only and narrowed to the smallest answer of each (s, x') (see
    :func:`smallest_answers`).

    The explicit strategy reaches few of the winning states (2,123 of the 16 x 16 grid's), so
    this is several times cheaper than building and narrowing the relation of the whole region
    first (16 x 16: 0.13 -> 0.02 s; 64 x 64: 0.96 -> 0.20 s). The answers of a state depend
    only on that state, so they are the same either way."""
    game, m = solution.game, solution.game.manager
    relation = StrategyRelation(solution)
    sys_next = game.digits(game.sys_vars, True)
    current = game.digits(game.spec.variables, False)
    goals = len(game.sys_goals)
    initial = m.false
    for values in starts:
        initial |= game.table.cube(values)
    reached = [m.false] * goals
    frontier = [m.false] * goals
    reached[0] = frontier[0] = initial
    meet, miss = [m.false] * goals, [m.false] * goals
    while any(f != m.false for f in frontier):
        found = [m.false] * goals
        for j in range(goals):
            if frontier[j] == m.false:
                continue
            chosen = smallest_answers(m, relation.for_states(j, frontier[j]), sys_next)
            # Every legal x' of every reached state must have an answer.
            unanswered = frontier[j] & game.env_trans & ~m.exist(sys_next, chosen)
            if unanswered != m.false:
                raise RuntimeError("internal error: no winning answer from a winning state")
            goal = game.sys_goals[j]
            meeting, missing = chosen & goal, chosen & ~goal
            meet[j] |= meeting
            miss[j] |= missing
            for part, memory in ((meeting, (j + 1) % goals), (missing, j)):
                found[memory] |= game.table.unprime(m.exist(current, part))
        frontier = [found[k] & ~reached[k] for k in range(goals)]
        reached = [reached[k] | frontier[k] for k in range(goals)]
    return ChosenTransitions(m, tuple(reached), tuple(zip(meet, miss, strict=True)))


def smallest_answers(manager: Manager, relation: Node, sys_next: list[str]) -> Node:
    """The part of ``relation`` (a predicate of s, x', y') that keeps, for each (s, x'), only
    the smallest y': digits taken in the order of ``sys_next`` (spec order, most significant
    first, so values ascending, false < true), each made 0 wherever some answer allows it.

    Whether an answer with the digit at 0 exists quantifies only that digit and the later
    ones: once the earlier digits are narrowed, all the answers of one (s, x') agree on them,
    so keeping them in the test changes nothing where the relation holds, and the products
    are cheaper (16 x 16: 53 -> 43 ms; 64 x 64: 0.37 -> 0.28 s)."""
    result = relation
    for k, digit in enumerate(sys_next):
        low = manager.var(digit)
        can_be_low = and_exists(manager, result, ~low, sys_next[k:])
        result &= ~(can_be_low & low)
    return result


class _Decoder:
    """Values of next-step variables from a digit assignment (``pick_iter``'s dictionaries)."""

    def __init__(self, table: VarTable, variables: tuple[Variable, ...]) -> None:
        self._fields = [(v.name, v.is_bool, v.lo, table.digits(v.name, primed=True))
                        for v in variables]

    def __call__(self, bits: Mapping[str, bool]) -> Valuation:
        values: Valuation = {}
        for name, is_bool, lo, digits in self._fields:
            code = 0
            for digit in digits:
                code = 2 * code + bits[digit]
            values[name] = bool(code) if is_bool else lo + code
        return values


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
