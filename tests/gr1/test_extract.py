"""Explicit extraction: the walk state by state and the extraction in bulk
(``mtdra.gr1.bulk``, arrays written straight to the file) give the same, byte-identical strategy
file, under both semantics, all initial modes and both backends; and that strategy is the one
chosen point by point, as the docstring of ``mtdra.gr1.extraction`` says, from the solver's
rings alone (no strategy relation, no narrowing)."""

from __future__ import annotations

import importlib
import itertools
from pathlib import Path

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.gr1 import Solution, SolverOptions, solve
from mtdra.gr1.bulk import extract_table
from mtdra.gr1.moves import chosen_moves, initial_states, smallest_answers
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import InitMode, Semantics, Variable
from mtdra.strategy import ExplicitStrategy

# The module itself: ``mtdra.gr1.extraction`` names the function once ``mtdra.gr1`` is imported.
extract_module = importlib.import_module("mtdra.gr1.extraction")

EXAMPLE = """
spec walk
env e : 0..3
sys s : 0..3
sys b : bool
assume G (e' = e + 1 | e' = e - 1 | e' = e)
guarantee s = 0 & !b
guarantee G (s' = s + 1 | s' = s - 1 | s' = s)
guarantee G F s = e
guarantee G F b
"""

Values = tuple[bool | int, ...]


def _valuations(variables: tuple[Variable, ...]) -> list[Values]:
    """Every valuation of ``variables``, ascending (the first variable most significant)."""
    return list(itertools.product(*(
        (False, True) if v.is_bool else range(v.lo, v.hi + 1) for v in variables)))


def _point_by_point(solution: Solution) -> tuple[list[tuple[Values, int]],
                                                 list[tuple[int, Values, int]]]:
    """The states (values, memory) and transitions (source, inputs, target) of the explicit
    strategy, chosen state by state and input by input by evaluating the solver's BDDs at
    points: from the first non-empty level (each including the ones above it), the smallest
    answer; breadth first from the initial states, successors by ascending inputs."""
    game, m, table = solution.game, solution.game.manager, solution.game.table
    order, env_vars, sys_vars = game.spec.variables, game.env_vars, game.sys_vars
    goals = len(game.sys_goals)
    mealy = solution.semantics is Semantics.MEALY
    env_values, sys_values = _valuations(env_vars), _valuations(sys_vars)
    winning_next = table.prime(solution.winning)

    def holds(node: object, now: Values, inputs: Values = (), answer: Values = ()) -> bool:
        bits = table.assignment(dict(zip([v.name for v in order], now, strict=True)))
        nxt = dict(zip([v.name for v in env_vars], inputs, strict=False))
        nxt.update(zip([v.name for v in sys_vars], answer, strict=False))
        bits.update(table.assignment(nxt, primed=True))
        return m.let(bits, node) == m.true

    def step(inputs: Values, answer: Values) -> Values:
        values = dict(zip([v.name for v in env_vars], inputs, strict=True))
        values.update(zip([v.name for v in sys_vars], answer, strict=True))
        return tuple(values[v.name] for v in order)

    def choices(now: Values, j: int) -> list[tuple[Values, Values]]:
        ring = next(r for r, y in enumerate(solution.y[j]) if holds(y, now))
        xs = solution.x[j][ring]
        i = next(k for k, x in enumerate(xs) if holds(x, now))
        targets = [game.sys_goals[j] & winning_next]
        if ring > 0:
            targets.append(table.prime(solution.y[j][ring - 1]))
        targets.append(~game.env_goals[i] & table.prime(xs[i]))
        levels = []
        union = m.false
        for target in targets:
            union |= target
            levels.append(game.sys_trans & union)
        legal = [x for x in env_values if holds(game.env_trans, now, x)]

        def answer(inputs: list[Values]) -> Values:
            """The smallest answer of the first level with one good for all ``inputs``."""
            for level in levels:
                for y in sys_values:
                    if all(holds(level, now, x, y) for x in inputs):
                        return y
            raise AssertionError("no answer from a winning state")

        if mealy:
            return [(x, answer([x])) for x in legal]
        chosen = answer(legal)
        return [(x, chosen) for x in legal]

    ids: dict[tuple[Values, int], int] = {}
    queue: list[tuple[Values, int]] = []

    def visit(now: Values, memory: int) -> int:
        if (now, memory) not in ids:
            ids[(now, memory)] = len(ids)
            queue.append((now, memory))
        return ids[(now, memory)]

    for values in initial_states(solution):
        visit(tuple(values[v.name] for v in order), 0)
    transitions = []
    for now, j in queue:  # the queue grows while it is read: breadth first
        for inputs, answer in choices(now, j):
            met = holds(game.sys_goals[j], now, inputs, answer)
            target = visit(step(inputs, answer), (j + 1) % goals if met else j)
            transitions.append((ids[(now, j)], inputs, target))
    return queue, transitions


def _as_lists(strategy: ExplicitStrategy) -> tuple[list[tuple[Values, int]],
                                                   list[tuple[int, Values, int]]]:
    return ([(s.values, s.memory) for s in strategy.states],
            [(t.source, t.inputs, t.target) for t in strategy.transitions])


def _both_ways(spec_text_or_spec: object, semantics: Semantics, init: InitMode,
               backend: str) -> None:
    spec = (parse_spec(spec_text_or_spec) if isinstance(spec_text_or_spec, str)
            else spec_text_or_spec)
    solution = solve(spec, SolverOptions(semantics=semantics, init=init, backend=backend),
                     early_stop=False)
    if not solution.realizable:
        return
    walked = extract_module.walk(chosen_moves(solution))
    assert _as_lists(walked) == _point_by_point(solution)
    table = extract_table(chosen_moves(solution))
    if table is not None:
        assert "".join(table.json_chunks()) == walked.to_json()
        assert table.to_explicit() == walked
    assert extract_module.extract(solution).to_json() == walked.to_json()


@pytest.mark.parametrize("backend", ["cudd", "autoref"])
@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_both_ways_agree_on_an_example(semantics: Semantics, backend: str) -> None:
    _both_ways(EXAMPLE, semantics, InitMode.FORALL_EXISTS, backend)


# Small games, found by hypothesis, in which a state has answers on two levels and the lower
# level's smallest answer is the smaller: they fail if a level does not take priority over the
# ones below it (level 1 over 2, then 2 over 3).
PRIORITY_EXAMPLES = {
    "level 1 over level 2": """
spec first_over_second
env e0 : bool
sys s0 : bool
guarantee G F s0'
guarantee G F ((e0' & s0') <-> s0)
""",
    "level 2 over level 3": """
spec second_over_third
env e0 : bool
sys s0 : bool
assume G F e0
guarantee G F s0'
""",
}


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
@pytest.mark.parametrize("text", PRIORITY_EXAMPLES.values(), ids=PRIORITY_EXAMPLES.keys())
def test_each_level_takes_priority_over_the_ones_below(text: str, semantics: Semantics) -> None:
    _both_ways(text, semantics, InitMode.FORALL_EXISTS, "cudd")


@settings(max_examples=examples(60), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), semantics=st.sampled_from(list(Semantics)),
       init=st.sampled_from(list(InitMode)))
def test_both_ways_agree_on_random_specs(data: st.DataObject, semantics: Semantics,
                                         init: InitMode) -> None:
    spec = data.draw(gr1_specs(moore=semantics is Semantics.MOORE), label="spec")
    _both_ways(spec, semantics, init, "cudd")


def test_the_file_is_written_in_pieces_the_same(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    import mtdra.strategy

    solution = solve(parse_spec(EXAMPLE), SolverOptions(
        semantics=Semantics.MEALY, init=InitMode.FORALL_FORALL, backend="cudd"))
    table = extract_table(chosen_moves(solution))
    walked = extract_module.walk(chosen_moves(solution))
    assert table is not None and table.state_count > 3
    whole = walked.to_json()
    monkeypatch.setattr(mtdra.strategy, "CHUNK", 2)  # several pieces of states and transitions
    table.write(tmp_path / "table.json")
    walked.write(tmp_path / "walked.json")
    assert (tmp_path / "table.json").read_text(encoding="utf-8") == whole
    assert (tmp_path / "walked.json").read_text(encoding="utf-8") == whole


def test_states_too_wide_to_pack_are_walked() -> None:
    wide = "env e : 0..1\n" + "".join(f"sys s{k} : 0..3\n" for k in range(32)) + (
        "guarantee G F s0 = e\n")
    solution = solve(parse_spec(wide), SolverOptions(semantics=Semantics.MEALY,
                                                     init=InitMode.FORALL_EXISTS, backend="cudd"))
    assert solution.realizable
    assert extract_table(chosen_moves(solution)) is None  # 65 bits of values
    assert len(extract_module.extract(solution).states) > 0


@settings(max_examples=examples(200), deadline=None)
@given(rows=st.lists(st.lists(st.booleans(), min_size=8, max_size=8), min_size=4, max_size=4))
def test_the_smallest_answers_keep_the_least_answer_of_each_state(
        rows: list[list[bool]]) -> None:
    # A relation of two state digits s0 s1 and three answer digits y0 y1 y2: rows[s][y] says
    # whether answer y (y0 most significant) is allowed from state s.
    from mtdra.symbolic import make_manager

    m = make_manager("autoref")
    m.declare("s0", "y0", "s1", "y1", "y2")  # answer digits between the state's, as in games

    def cube(prefix: str, value: int, width: int) -> object:
        return m.cube({f"{prefix}{k}": bool(value >> (width - 1 - k) & 1) for k in range(width)})

    relation = m.false
    expected = m.false
    for s, allowed in enumerate(rows):
        answers = [y for y in range(8) if allowed[y]]
        for y in answers:
            relation |= cube("s", s, 2) & cube("y", y, 3)
        if answers:
            expected |= cube("s", s, 2) & cube("y", min(answers), 3)
    chosen = smallest_answers(m, relation, ["y0", "y1", "y2"])
    assert chosen == expected
