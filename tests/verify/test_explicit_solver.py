"""The brute-force explicit solver and its evaluator, on hand-made specs with known verdicts."""

from __future__ import annotations

import pytest

from mtdra.errors import SpecError
from mtdra.spec import parse_spec
from mtdra.spec.ast import (
    Arith,
    ArithOp,
    Binary,
    BinOp,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    IntConst,
    Name,
    Next,
    Not,
    Owner,
    Side,
    TempOp,
    Temporal,
)
from mtdra.spec.gr1spec import GR1Part, GR1Spec, InitMode, Kind, Semantics, Variable
from mtdra.verify.evaluate import EvaluationError, evaluate, holds, names_read
from mtdra.verify.explicit_solver import build_game, explicit_realizable, explicit_solve

MEALY, MOORE = Semantics.MEALY, Semantics.MOORE
FE, FF, EF, EE = (
    InitMode.FORALL_EXISTS, InitMode.FORALL_FORALL, InitMode.EXISTS_FORALL, InitMode.EXISTS_EXISTS
)


def verdicts(text: str, semantics: Semantics) -> tuple[bool, bool, bool, bool]:
    """Realizability under (forall-exists, forall-forall, exists-forall, exists-exists)."""
    solution = explicit_solve(parse_spec(text), semantics)
    return (
        solution.realizable(FE), solution.realizable(FF),
        solution.realizable(EF), solution.realizable(EE),
    )


ARBITER = """
spec arbiter
env r1, r2 : bool
sys g1, g2 : bool
assume init: !r1 & !r2
guarantee mutex: G !(g1' & g2')
guarantee G F (r1 -> g1)
guarantee G F (r2 -> g2)
"""


def test_arbiter_is_realizable_in_both_semantics() -> None:
    assert verdicts(ARBITER, MEALY) == (True, True, True, True)
    assert verdicts(ARBITER, MOORE) == (True, True, True, True)


def test_arbiter_needing_both_grants_at_once_is_unrealizable() -> None:
    spec = ARBITER.replace("guarantee G F (r2 -> g2)", "guarantee G F (r1 & r2 -> g1 & g2)")
    # The environment keeps both requests up; mutex forbids granting both.
    assert verdicts(spec, MEALY) == (False, False, False, False)


MATCH = """
spec match
env x : bool
sys y : bool
guarantee G F (x = y)
"""


def test_seeing_the_input_matters_mealy_wins_moore_loses() -> None:
    # Mealy: answer y' = x'. Moore: the environment picks x' != y' after seeing y'.
    assert verdicts(MATCH, MEALY) == (True, True, True, True)
    assert verdicts(MATCH, MOORE) == (False, False, False, False)


def test_moore_can_win_when_the_input_is_announced_one_step_ahead() -> None:
    # The environment must keep x' = x; then the system can match without seeing x'.
    spec = MATCH + "assume G (x' = x)\n"
    assert verdicts(spec, MOORE) == (True, True, True, True)


COUNTER = """
spec counter
sys p : 0..5
guarantee G F p = 5
"""


def test_counter_with_reset_is_realizable() -> None:
    spec = COUNTER + "guarantee G (p' = p + 1 | p' = 0)\n"
    assert verdicts(spec, MEALY) == (True, True, True, True)


def test_counter_without_reset_runs_out_of_domain() -> None:
    # Arithmetic is unbounded: at p = 5, p' = 6 is outside 0..5, so there is no legal move;
    # nothing wraps around to 0.
    spec = COUNTER + "guarantee G p' = p + 1\n"
    solution = explicit_solve(parse_spec(spec), MEALY)
    assert solution.winning == frozenset()
    assert not solution.realizable(FE)


def test_environment_without_legal_move_loses() -> None:
    # No legal x' at all: the system wins, even with impossible guarantees afterwards.
    spec = MATCH + "assume G false\nguarantee G false\nguarantee G F false\n"
    for semantics in Semantics:
        assert verdicts(spec, semantics) == (True, True, True, True)


def test_system_without_legal_answer_loses() -> None:
    spec = MATCH.replace("guarantee G F (x = y)", "guarantee G false")
    for semantics in Semantics:
        assert verdicts(spec, semantics) == (False, False, False, False)


def test_deadlock_for_some_input_only_loses() -> None:
    # The system cannot answer x' = true; the environment may play it.
    spec = MATCH.replace("guarantee G F (x = y)", "guarantee G !x'")
    assert verdicts(spec, MEALY) == (False, False, False, False)
    # Unless the environment may not play it.
    assert verdicts(spec + "assume G !x'\n", MEALY) == (True, True, True, True)


def test_unsatisfiable_assumption_liveness_makes_anything_live_realizable() -> None:
    spec = MATCH.replace("guarantee G F (x = y)", "guarantee G F false")
    assert verdicts(spec, MEALY) == (False, False, False, False)
    assert verdicts(spec + "assume G F false\n", MEALY) == (True, True, True, True)


TOGGLE = """
spec toggle
env x : bool
sys y : bool
guarantee may: G (y' != y -> x' != x)
guarantee G F (y' != y)
"""


def test_liveness_is_a_transition_predicate() -> None:
    # The system may toggle only when the environment does; GF (y' != y) needs toggling.
    assert verdicts(TOGGLE, MEALY) == (False, False, False, False)
    # If the environment toggles infinitely often, the system (seeing x') toggles with it.
    fair = TOGGLE + "assume G F (x' != x)\n"
    assert verdicts(fair, MEALY) == (True, True, True, True)
    # Under Moore the system must commit first; toggling is never safe.
    assert verdicts(fair, MOORE) == (False, False, False, False)


def test_init_modes_forall_exists_versus_exists_forall() -> None:
    spec = MATCH.replace("guarantee G F (x = y)", "guarantee init: y = x")
    # Each initial x has its y, but no single y fits both values of x.
    assert verdicts(spec, MEALY) == (True, True, False, True)


def test_init_modes_forall_forall_needs_every_joint_start_winning() -> None:
    spec = MATCH.replace("guarantee G F (x = y)", "guarantee G y' = y\nguarantee G F y")
    # Only y = true wins; forall-forall also needs the start y = false to win.
    assert verdicts(spec, MEALY) == (True, False, True, True)


def test_init_modes_exists_exists_alone() -> None:
    spec = """
    spec stuck
    env x : bool
    sys y : bool
    assume G x' = x
    guarantee init: !y
    guarantee G y' = y
    guarantee G F (x = y)
    """
    # Winning iff x = y from the start; y must start false, so only x = false wins.
    assert verdicts(spec, MEALY) == (False, False, False, True)


def test_init_modes_with_empty_initial_conditions() -> None:
    no_joint = MATCH + "guarantee init: false\n"
    assert verdicts(no_joint, MEALY) == (False, False, False, False)
    # With an unsatisfiable env init the forall modes (and exists-forall) hold vacuously.
    vacuous = no_joint + "assume init: false\n"
    assert verdicts(vacuous, MEALY) == (True, True, True, False)


def test_winning_region_of_the_counter() -> None:
    spec = parse_spec(COUNTER + "guarantee G (p' = p + 1 | p' = 0)\nguarantee G p != 3\n")
    # "G p != 3" reads the current value: no move is legal from p = 3. From p = 2 the system
    # must reset, so p = 5 is reached at most once: nothing wins.
    solution = explicit_solve(spec, MEALY)
    assert not solution.realizable(FE)
    assert solution.winning == frozenset()
    assert explicit_realizable(parse_spec(COUNTER + "guarantee G p' = 5\n"))


def test_winning_valuations_are_reported_by_name() -> None:
    spec = parse_spec(MATCH.replace("guarantee G F (x = y)", "guarantee G y' = y\nguarantee G F y"))
    solution = explicit_solve(spec, MEALY)
    assert solution.winning_valuations() == ({"x": False, "y": True}, {"x": True, "y": True})
    assert solution.is_winning({"x": True, "y": True})
    assert not solution.is_winning({"x": True, "y": False})


def test_game_moves_respect_the_deadlock_rules() -> None:
    spec = parse_spec(MATCH + "assume G !x'\nguarantee G y'\n")
    game = build_game(spec)
    assert game.state_count == 4
    for moves in game.moves:
        # Only x' = false is legal; only y' = true answers it.
        assert [env for env, _ in moves] == [0]
        assert [list(answers) for _, answers in moves] == [[1]]


# --- rule checks --------------------------------------------------------------------------

X = Variable("x", Owner.ENV, 0, 1, True)
Y = Variable("y", Owner.SYS, 0, 1, True)


def _spec(*parts: GR1Part) -> GR1Spec:
    return GR1Spec("direct", (X, Y), parts)


def test_env_safety_may_not_read_next_system_values() -> None:
    bad = _spec(GR1Part(Side.ASSUME, Kind.SAFETY, None, Next(Name("y"))))
    with pytest.raises(SpecError, match="next value y'"):
        build_game(bad)


def test_env_init_reads_env_variables_only() -> None:
    bad = _spec(GR1Part(Side.ASSUME, Kind.INIT, None, Name("y")))
    with pytest.raises(SpecError, match="environment init reads y"):
        build_game(bad)


def test_a_non_core_formula_is_rejected() -> None:
    bad = _spec(GR1Part(Side.GUARANTEE, Kind.SAFETY, None, Temporal(TempOp.ALWAYS, Name("y"))))
    with pytest.raises(EvaluationError, match="not a core formula"):
        build_game(bad)


# --- the evaluator ------------------------------------------------------------------------

P = Name("p")


def test_arithmetic_is_unbounded() -> None:
    plus_one = Compare(CmpOp.EQ, Arith(ArithOp.ADD, P, IntConst(1)), IntConst(48))
    assert not holds(plus_one, {"p": 46})
    assert holds(plus_one, {"p": 47})
    assert evaluate(Arith(ArithOp.SUB, P, IntConst(5)), {"p": 2}) == -3


def test_next_reads_the_next_valuation() -> None:
    step = Compare(CmpOp.EQ, Next(P), Arith(ArithOp.ADD, P, IntConst(1)))
    assert holds(step, {"p": 2}, {"p": 3})
    assert not holds(step, {"p": 2}, {"p": 2})
    compound = Next(Binary(BinOp.AND, Name("a"), Not(Name("b"))))
    assert holds(compound, {"a": False, "b": True}, {"a": True, "b": False})


def test_connectives_and_boolean_equality() -> None:
    a, b = Name("a"), Name("b")
    table = [(x, y) for x in (False, True) for y in (False, True)]
    for x, y in table:
        values = {"a": x, "b": y}
        assert holds(Binary(BinOp.IFF, a, b), values) == (x == y)
        assert holds(Binary(BinOp.IMPLIES, a, b), values) == ((not x) or y)
        assert holds(Binary(BinOp.OR, a, b), values) == (x or y)
        assert holds(Binary(BinOp.AND, a, b), values) == (x and y)
        assert holds(Compare(CmpOp.EQ, a, b), values) == (x == y)
        assert holds(Compare(CmpOp.NE, a, b), values) == (x != y)


@pytest.mark.parametrize(
    ("op", "expected"),
    [(CmpOp.LT, [True, False, False]), (CmpOp.LE, [True, True, False]),
     (CmpOp.GT, [False, False, True]), (CmpOp.GE, [False, True, True]),
     (CmpOp.EQ, [False, True, False]), (CmpOp.NE, [True, False, True])],
)
def test_integer_comparisons(op: CmpOp, expected: list[bool]) -> None:
    assert [holds(Compare(op, P, IntConst(1)), {"p": p}) for p in (0, 1, 2)] == expected


@pytest.mark.parametrize(
    ("formula", "message"),
    [
        (Not(P), "expected a truth value"),
        (Arith(ArithOp.ADD, Name("a"), IntConst(1)), "expected an integer"),
        (Compare(CmpOp.EQ, Name("a"), P), "truth value with an integer"),
        (Compare(CmpOp.LT, Name("a"), P), "expected an integer"),
        (Name("zz"), "current valuation has no value for 'zz'"),
        (Next(Name("a")), "next valuation has no value for 'a'"),
        (Next(Not(Next(Name("a")))), "nested next"),
        (Temporal(TempOp.EVENTUALLY, Name("a")), "not a core formula"),
    ],
)
def test_evaluation_errors(formula: Expr, message: str) -> None:
    with pytest.raises(EvaluationError, match=message):
        holds(formula, {"a": True, "p": 1}, {})


def test_an_integer_term_is_not_a_formula() -> None:
    with pytest.raises(EvaluationError, match="expected a truth value"):
        holds(P, {"p": 1})
    assert evaluate(BoolConst(True), {}) is True


def test_names_read_separates_current_and_next() -> None:
    formula = Binary(BinOp.AND, Name("a"), Next(Compare(CmpOp.EQ, P, Name("q"))))
    assert names_read(formula) == (frozenset({"a"}), frozenset({"p", "q"}))
