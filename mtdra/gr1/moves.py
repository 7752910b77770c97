"""The moves of the explicit strategy: its initial states and the transitions it takes.

Names follow the paper (see ``mtdra.gr1.solver``): W the winning region, ``y[j][r]`` and
``x[j][r][i]`` the rings of the final z iteration. The memory is ``j``, the index of the
system goal J_s^j being pursued. From a state s with memory j the system's next values y' are
the smallest answer (spec order, values ascending, false < true) of the first non-empty level
of the strategy relation (``mtdra.gr1.relation``). The memory becomes j+1 mod n when the
transition taken satisfies J_s^j, else stays j.

Both listings of the strategy, in plain Python (``mtdra.gr1.extraction``) and on arrays
(``mtdra.gr1.bulk``), take their moves and their key layout from here, so they list the same
strategy.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from mtdra.gr1.relation import StrategyRelation
from mtdra.gr1.solver import Solution
from mtdra.spec.ast import Side
from mtdra.spec.gr1spec import InitMode, Kind, Variable
from mtdra.strategy import ExplicitStrategy, StrategyVariable
from mtdra.symbolic import Manager, Node, Valuation, and_exists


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


Decoded = tuple[int, tuple[bool | int, ...], tuple[bool | int, ...]]
"""A state key decoded: its environment values packed, its values, the environment's values."""


@dataclass(frozen=True)
class KeyLayout:
    """A state's values and memory packed in one integer key: the first variable in spec
    order is the most significant, each variable's code ``value - lo`` in its width, and the
    memory above all values. The environment's next values (the inputs of a transition) are
    packed the same way on their own, so packed inputs compare as the file orders them.

    ``offsets[k]`` is where variable k's code sits in a key, ``input_offsets[k]`` where an
    environment variable's sits in packed inputs. ``weights`` gives, for each BDD variable of
    the game, what its value 1 adds to the pair (source key, target key) of a transition,
    packed as ``source << memory_offset | target``."""

    variables: tuple[Variable, ...]
    offsets: tuple[int, ...]
    input_offsets: dict[int, int]
    memory_offset: int
    bits: int
    weights: dict[str, int]

    @staticmethod
    def of(solution: Solution) -> KeyLayout:
        table = solution.game.table
        variables = solution.game.spec.variables
        widths = [len(table.digits(v.name)) for v in variables]
        offsets, total = [], 0
        for width in reversed(widths):
            offsets.append(total)
            total += width
        offsets.reverse()
        env = [k for k, v in enumerate(variables) if v in solution.game.env_vars]
        input_offsets, at = {}, 0
        for k in reversed(env):
            input_offsets[k] = at
            at += widths[k]
        weights: dict[str, int] = {}
        for k, variable in enumerate(variables):
            for primed in (False, True):
                digits = table.digits(variable.name, primed)
                for position, digit in enumerate(digits):
                    weight = 1 << (offsets[k] + len(digits) - 1 - position)
                    weights[digit] = weight if primed else weight << total
        memory_bits = (len(solution.game.sys_goals) - 1).bit_length()
        return KeyLayout(variables, tuple(offsets), dict(sorted(input_offsets.items())), total,
                         total + memory_bits, weights)

    def key(self, values: Mapping[str, bool | int], memory: int) -> int:
        code = memory << self.memory_offset
        for variable, offset in zip(self.variables, self.offsets, strict=True):
            code |= (int(values[variable.name]) - variable.lo) << offset
        return code


OUTSIDE_THE_GAME = "internal error: the relation depends on a digit outside the game"
"""What listing a strategy's transitions raises if a BDD reads a digit that is not the game's."""


@dataclass(frozen=True)
class Moves:
    """Everything a listing of the explicit strategy needs, computed once.

    ``parts`` holds, for each memory j, the transitions the strategy takes from the states it
    reaches with that memory, as predicates of (s, x', y') over the BDD variables of
    ``manager``: ``(j, those that meet J_s^j, j+1 mod n)`` then ``(j, the others, j)``.
    ``count`` is their number; ``start_keys`` the keys (``layout``) of the initial states with
    memory 0, in the order of :func:`initial_states`; ``header`` the strategy without its
    initial states, states and transitions."""

    manager: Manager
    layout: KeyLayout
    start_keys: tuple[int, ...]
    parts: tuple[tuple[int, Node, int], ...]
    count: int
    header: ExplicitStrategy


def chosen_moves(solution: Solution) -> Moves:
    """The :class:`Moves` of a realizable, complete Solution. Raises ``ValueError`` if it is
    not realizable or was stopped early."""
    if not (solution.realizable and solution.complete):
        raise ValueError("a strategy needs a complete solution of a realizable spec")
    header = explicit_strategy(solution)
    starts = initial_states(solution)
    meet_miss = chosen_transitions(solution, starts)
    m = solution.game.manager
    digits = 2 * len(solution.game.digits(solution.game.spec.variables, False))
    goals = len(meet_miss)
    parts = tuple(piece for j, (meet, miss) in enumerate(meet_miss)
                  for piece in ((j, meet, (j + 1) % goals), (j, miss, j)))
    count = sum(int(m.count(part, nvars=digits)) for _, part, _ in parts)
    layout = KeyLayout.of(solution)
    return Moves(m, layout, tuple(layout.key(values, 0) for values in starts), parts, count,
                 header)


def chosen_transitions(solution: Solution, starts: list[Valuation]
                       ) -> list[tuple[Node, Node]]:
    """The transitions taken from the states reached from ``starts`` (with memory 0), for each
    memory j: those that meet J_s^j, then the others. Found breadth first: for each layer of
    new states, the strategy relation is built for those states only and narrowed to the
    smallest answer of each (s, x') (see :func:`smallest_answers`).

    The explicit strategy reaches few of the winning states, so this is much cheaper than
    building and narrowing the relation of the whole region first. The answers of a state
    depend only on that state, so they are the same either way."""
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
    return list(zip(meet, miss, strict=True))


def smallest_answers(manager: Manager, relation: Node, sys_next: list[str]) -> Node:
    """The part of ``relation`` (a predicate of s, x', y') that keeps, for each (s, x'), only
    the smallest y': digits taken in the order of ``sys_next`` (spec order, most significant
    first, so values ascending, false < true), each made 0 wherever some answer allows it.

    Whether an answer with the digit at 0 exists quantifies only that digit and the later
    ones: once the earlier digits are narrowed, all the answers of one (s, x') agree on them,
    so keeping them in the test changes nothing where the relation holds, and the products
    are cheaper."""
    result = relation
    for k, digit in enumerate(sys_next):
        low = manager.var(digit)
        can_be_low = and_exists(manager, result, ~low, sys_next[k:])
        result &= ~(can_be_low & low)
    return result


def explicit_strategy(solution: Solution) -> ExplicitStrategy:
    """The ``ExplicitStrategy`` of a solution without initial states, states and
    transitions: what the spec, the semantics and the goals say."""
    spec = solution.game.spec
    goal_names = tuple(p.name for p in spec.parts_of(Side.GUARANTEE, Kind.LIVENESS))
    return ExplicitStrategy(
        spec_name=spec.name,
        spec_filename=spec.filename,
        spec_text=spec.source,
        semantics=solution.semantics.value,
        init=solution.init.value,
        variables=tuple(StrategyVariable.of(v) for v in spec.variables),
        goals=goal_names,
        initial=(),
        states=(),
        transitions=(),
    )
