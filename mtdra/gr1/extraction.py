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

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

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
from mtdra.symbolic import Manager, Node, Valuation, and_exists

if TYPE_CHECKING:
    from mtdra.gr1.bulk import StrategyTable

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


SMALL = 12_000
"""Strategies of at most this many transitions are listed in plain Python (:func:`walk`);
larger ones in bulk with numpy arrays (``mtdra.gr1.bulk``). Listing and writing took, in one
process (numpy imported): 16 x 16, 8,453 transitions, 0.058 s against 0.012 s; 24 x 24,
30,903 transitions, 0.237 s against 0.037 s; about 7 and 1 microseconds a transition. Importing
numpy costs 0.06 to 0.1 s and 15 MiB, so the two ways break even near 10,000 to 15,000."""


def extract(solution: Solution) -> ExplicitStrategy:
    """The explicit strategy of a realizable, complete Solution (breadth-first, deterministic).
    Raises ``ValueError`` if the solution is not realizable or was stopped early."""
    listed = strategy_of(solution)
    return listed if isinstance(listed, ExplicitStrategy) else listed.to_explicit()


def strategy_of(solution: Solution) -> ExplicitStrategy | StrategyTable:
    """The explicit strategy of a realizable, complete Solution: listed by :func:`walk` when
    it has at most SMALL transitions or its states do not fit the bulk extraction's keys, else
    by ``mtdra.gr1.bulk.extract_table`` as arrays, which write the same file faster. Raises
    ``ValueError`` if the solution is not realizable or was stopped early."""
    if not (solution.realizable and solution.complete):
        raise ValueError("extract needs a complete solution of a realizable spec")
    starts = initial_states(solution)
    chosen = chosen_transitions(solution, starts)
    if chosen.count() > SMALL:
        from mtdra.gr1.bulk import extract_table

        table = extract_table(solution, starts, chosen)
        if table is not None:
            return table
    return walk(solution, starts, chosen)


def walk(solution: Solution, starts: list[Valuation] | None = None,
         chosen: ChosenTransitions | None = None) -> ExplicitStrategy:
    """The explicit strategy of a realizable, complete Solution, listed in plain Python.

    How: :func:`chosen_transitions` gives, for each memory j, the transitions the strategy
    takes; each transition is one satisfying assignment of those BDDs, listed at once by
    :func:`minterms` as packed keys (:class:`KeyLayout`). The states are then numbered in the
    file's order: breadth first from the initial states, the successors of a state by
    ascending inputs, a new state numbered when first met. ``starts`` and ``chosen``, when
    given, are ``initial_states(solution)`` and its ``chosen_transitions``.

    Raises ``ValueError`` if the solution is not realizable or was stopped early.
    """
    if not (solution.realizable and solution.complete):
        raise ValueError("extract needs a complete solution of a realizable spec")
    if starts is None:
        starts = initial_states(solution)
    if chosen is None:
        chosen = chosen_transitions(solution, starts)
    layout = KeyLayout.of(solution)
    decode = layout.decoder()
    split = layout.memory_offset
    low = (1 << split) - 1
    # What a target key (without memory) decodes to, once per key.
    targets: dict[int, Decoded] = {}
    # The moves of each state (its key with its memory): (packed inputs, target key with
    # memory, the inputs).
    moves: dict[int, list[tuple[int, int, tuple[bool | int, ...]]]] = {}
    for j, part, memory in chosen.pieces():
        for code in minterms(solution.game.manager, part, layout.weights):
            target = code & low
            decoded = targets.get(target)
            if decoded is None:
                decoded = targets[target] = decode(target)
            moves.setdefault((code >> split) | (j << split), []).append(
                (decoded[0], target | (memory << split), decoded[2]))
    ids: dict[int, int] = {}
    order: list[int] = []

    def visit(key: int) -> int:
        number = ids.get(key)
        if number is None:
            number = ids[key] = len(order)
            order.append(key)
        return number

    initial = tuple(dict.fromkeys(visit(layout.key(values, 0)) for values in starts))
    transitions: list[StrategyTransition] = []
    for source in order:  # the list grows while it is read: breadth first
        number = ids[source]
        for _, target, inputs in sorted(moves.get(source, ())):
            transitions.append(StrategyTransition(number, inputs, visit(target)))
    # Every state but the initial ones was met as a target, and decoded then.
    states = [StrategyState(k, (targets.get(key & low) or decode(key & low))[1], key >> split)
              for k, key in enumerate(order)]
    return explicit_strategy(solution, initial, states, transitions)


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

    def decoder(self) -> Callable[[int], Decoded]:
        """A function of a state key: its packed environment values, its values in spec order
        and the environment's among them (the inputs of a transition into the state)."""
        fields = [(offset, (1 << v.bits) - 1, v.lo, v.is_bool)
                  for v, offset in zip(self.variables, self.offsets, strict=True)]
        env = list(self.input_offsets)
        moves = [(self.offsets[k], (1 << self.variables[k].bits) - 1, at)
                 for k, at in self.input_offsets.items()]

        def decode(key: int) -> Decoded:
            values = tuple(bool(key >> offset & mask) if is_bool else lo + (key >> offset & mask)
                           for offset, mask, lo, is_bool in fields)
            packed = 0
            for offset, mask, at in moves:
                packed |= (key >> offset & mask) << at
            return packed, values, tuple(values[k] for k in env)

        return decode


OUTSIDE_THE_GAME = "internal error: the relation depends on a digit outside the game"
"""What listing a strategy's transitions raises if a BDD reads a digit that is not the game's."""


def minterms(m: Manager, root: Node, weights: Mapping[str, int]) -> list[int]:
    """Every satisfying assignment of ``root`` over the BDD variables of ``weights``, each as
    the sum of the weights of its variables at 1, in no particular order.

    The list of a node is made once for each digit it is reached at (its BDD is copied into
    lists first, as ``mtdra.gr1.bulk`` does), so the work is about the size of the answer
    times the few nodes that share each of its suffixes. Raises ``RuntimeError`` if ``root``
    depends on a variable outside ``weights``."""
    if root == m.false:
        return []
    levels, lows, highs, start = node_lists(m, root)
    digits = sorted(weights, key=m.level_of_var)
    position = {m.level_of_var(d): k for k, d in enumerate(digits)}
    weight = [weights[d] for d in digits]
    last = len(digits)
    done: dict[tuple[int, int], list[int]] = {}
    # An edge is 2 * node + c (see node_lists); edge 0 is true, edge 1 false.
    todo = [(start, 0)]
    while todo:
        edge, k = todo[-1]
        if (edge, k) in done:
            todo.pop()
            continue
        node = edge >> 1
        if edge == 1:
            done[(edge, k)] = []
        elif k == last:
            if edge != 0:
                raise RuntimeError(OUTSIDE_THE_GAME)
            done[(edge, k)] = [0]
        else:
            at = position.get(levels[node], -1) if node != 0 else None
            if at == -1:
                raise RuntimeError(OUTSIDE_THE_GAME)
            tested = at == k
            zero, one = ((lows[node] ^ (edge & 1), highs[node] ^ (edge & 1)) if tested
                         else (edge, edge))
            missing = [(e, k + 1) for e in {zero, one} if (e, k + 1) not in done]
            if missing:
                todo.extend(missing)
                continue
            w = weight[k]
            done[(edge, k)] = done[(zero, k + 1)] + [code + w for code in done[(one, k + 1)]]
        todo.pop()
    return done[(start, 0)]


def node_lists(m: Manager, root: Node) -> tuple[list[int], list[int], list[int], int]:
    """The BDD of ``root`` as lists: node 0 is the true constant; node k > 0 tests the
    variable at ``level[k]`` and has the child edges ``low[k]`` and ``high[k]``. An edge is
    ``2 * node + c``, c = 1 where it complements; the last item is the root's edge."""
    true = m.true
    index = {int(true): 0}
    levels, lows, highs = [-1], [0], [0]
    children: list[tuple[Node, Node]] = [(true, true)]

    def regular(u: Node) -> Node:
        return ~u if u.negated else u

    todo = [regular(root)]
    while todo:
        u = todo.pop()
        if int(u) in index:
            continue
        index[int(u)] = len(levels)
        levels.append(u.level)
        pair = (u.low, u.high)
        children.append(pair)
        lows.append(0)
        highs.append(0)
        for child in pair:
            child = regular(child)
            if int(child) not in index:
                todo.append(child)

    def edge(u: Node) -> int:
        return 2 * index[int(regular(u))] + int(bool(u.negated))

    for k in range(1, len(levels)):
        low_child, high_child = children[k]
        lows[k], highs[k] = edge(low_child), edge(high_child)
    return levels, lows, highs, edge(root)


@dataclass(frozen=True)
class ChosenTransitions:
    """The transitions the explicit strategy takes from the states it reaches, for each
    memory j: ``parts[j]``, as predicates of (s, x', y'), holds those that meet J_s^j (the
    memory becomes j+1 mod n), then the others (it stays j)."""

    manager: Manager
    parts: tuple[tuple[Node, Node], ...]
    digits: int
    """The number of BDD variables of the game, current and next."""

    def count(self) -> int:
        """The number of transitions."""
        return sum(int(self.manager.count(part, nvars=self.digits))
                   for pair in self.parts for part in pair)

    def pieces(self) -> Iterator[tuple[int, Node, int]]:
        """Each part with the memory before and after its transitions: (j, the transitions
        that meet J_s^j, j+1 mod n), then (j, the others, j), for each memory j."""
        goals = len(self.parts)
        for j, (meet, miss) in enumerate(self.parts):
            yield j, meet, (j + 1) % goals
            yield j, miss, j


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
    return ChosenTransitions(m, tuple(zip(meet, miss, strict=True)), 2 * len(current))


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


def explicit_strategy(
    solution: Solution,
    initial: tuple[int, ...],
    states: list[StrategyState],
    transitions: list[StrategyTransition],
) -> ExplicitStrategy:
    """The ``ExplicitStrategy`` of a solution with these initial states, states and
    transitions (in file order)."""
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
        transitions=tuple(transitions),
    )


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
