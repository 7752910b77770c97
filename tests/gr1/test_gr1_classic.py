"""Classic small GR(1) games with known verdicts, on both BDD backends."""

from __future__ import annotations

from dataclasses import dataclass

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.errors import SpecError
from mtdra.gr1 import SolverOptions, solve
from mtdra.gr1.counter import counterstrategy, env_fixpoint
from mtdra.gr1.extraction import extract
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
)
from mtdra.spec.gr1spec import GR1Part, GR1Spec, InitMode, Kind, Semantics, Variable

BACKENDS = ["cudd", "autoref"]
M, MO = Semantics.MEALY, Semantics.MOORE
FE, FF, EF, EE = (InitMode.FORALL_EXISTS, InitMode.FORALL_FORALL, InitMode.EXISTS_FORALL,
                  InitMode.EXISTS_EXISTS)


# -- building specs ------------------------------------------------------------------------

def env(name: str) -> Variable:
    return Variable(name, Owner.ENV, 0, 1, True)


def sys(name: str, lo: int | None = None, hi: int | None = None) -> Variable:
    if lo is None or hi is None:
        return Variable(name, Owner.SYS, 0, 1, True)
    return Variable(name, Owner.SYS, lo, hi, False)


def n(name: str) -> Name:
    return Name(name)


def x(e: Expr) -> Next:
    return Next(e)


def and_(a: Expr, b: Expr) -> Expr:
    return Binary(BinOp.AND, a, b)


def or_(a: Expr, b: Expr) -> Expr:
    return Binary(BinOp.OR, a, b)


def imp(a: Expr, b: Expr) -> Expr:
    return Binary(BinOp.IMPLIES, a, b)


def iff(a: Expr, b: Expr) -> Expr:
    return Binary(BinOp.IFF, a, b)


def eq(a: Expr, b: Expr) -> Expr:
    return Compare(CmpOp.EQ, a, b)


def assume(kind: Kind, f: Expr) -> GR1Part:
    return GR1Part(Side.ASSUME, kind, None, f)


def guarantee(kind: Kind, f: Expr) -> GR1Part:
    return GR1Part(Side.GUARANTEE, kind, None, f)


INIT, S, L = Kind.INIT, Kind.SAFETY, Kind.LIVENESS


def spec(name: str, variables: list[Variable], parts: list[GR1Part]) -> GR1Spec:
    return GR1Spec(name, tuple(variables), tuple(parts))


ARBITER = spec("arbiter", [env("r1"), env("r2"), sys("g1"), sys("g2")], [
    assume(INIT, and_(Not(n("r1")), Not(n("r2")))),
    guarantee(S, Not(and_(x(n("g1")), x(n("g2"))))),
    guarantee(L, imp(n("r1"), n("g1"))),
    guarantee(L, imp(n("r2"), n("g2"))),
])
# Grants only after a request; the environment need not request: lost through liveness only.
ONLY_LIVENESS = spec("only-liveness", [env("r"), sys("g")], [
    guarantee(S, imp(x(n("g")), n("r"))),
    guarantee(L, n("g")),
])
ONLY_LIVENESS_SAFETY = spec("only-liveness-safety", [env("r"), sys("g")], [
    guarantee(S, imp(x(n("g")), n("r"))),
])
ONLY_LIVENESS_FAIR = spec("only-liveness-fair", [env("r"), sys("g")], [
    assume(L, n("r")),
    guarantee(S, imp(x(n("g")), n("r"))),
    guarantee(L, n("g")),
])
# The environment's own safety leaves it no move: the system wins even an impossible goal.
ENV_DEADLOCK = spec("env-deadlock", [env("r"), sys("g")], [
    assume(S, and_(x(n("r")), Not(x(n("r"))))),
    guarantee(L, BoolConst(False)),
])
# The environment must set r infinitely often, but has no move after r: it always loses.
ENV_DEADLOCK_LATER = spec("env-deadlock-later", [env("r"), sys("g")], [
    assume(S, imp(n("r"), BoolConst(False))),
    assume(L, n("r")),
    guarantee(L, BoolConst(False)),
])
SYS_DEADLOCK = spec("sys-deadlock", [env("r"), sys("g")], [
    guarantee(S, and_(x(n("g")), Not(x(n("g"))))),
])
# A counter without wrap-around: p' = p + 1 has no answer at p = 2 (no modular arithmetic).
COUNTER = spec("counter", [env("r"), sys("p", 0, 2)], [
    guarantee(INIT, eq(n("p"), IntConst(0))),
    guarantee(S, eq(x(n("p")), Arith(ArithOp.ADD, n("p"), IntConst(1)))),
])
COUNTER_RESET = spec("counter-reset", [env("r"), sys("p", 0, 2)], [
    guarantee(S, or_(eq(x(n("p")), Arith(ArithOp.ADD, n("p"), IntConst(1))),
                     eq(x(n("p")), IntConst(0)))),
    guarantee(L, eq(n("p"), IntConst(2))),
])
# Matching the environment's next value needs to see it: Mealy yes, Moore no.
MATCH = spec("match", [env("r"), sys("g")], [guarantee(L, iff(n("r"), n("g")))])
# W = {g = r}: the initial g must depend on r.
COPY = spec("copy", [env("r"), sys("g")], [guarantee(S, iff(n("g"), n("r")))])
# W = {g}: some but not every initial valuation is winning.
STAY = spec("stay", [env("r"), sys("g")], [guarantee(S, n("g"))])
NO_SYS_INIT = spec("no-sys-init", [env("r"), sys("g")], [guarantee(INIT, BoolConst(False))])
NO_ENV_INIT = spec("no-env-init", [env("r"), sys("g")], [
    assume(INIT, BoolConst(False)), guarantee(S, BoolConst(False))])


@dataclass(frozen=True)
class Case:
    spec: GR1Spec
    semantics: Semantics
    init: InitMode
    realizable: bool


CASES = [
    Case(ARBITER, M, FE, True),
    Case(ARBITER, MO, FE, True),
    Case(ONLY_LIVENESS, M, FE, False),
    Case(ONLY_LIVENESS_SAFETY, M, FE, True),
    Case(ONLY_LIVENESS_FAIR, M, FE, True),
    Case(ONLY_LIVENESS_FAIR, MO, FE, True),
    Case(ONLY_LIVENESS, MO, FE, False),
    Case(ENV_DEADLOCK, M, FE, True),
    Case(ENV_DEADLOCK, MO, FE, True),
    Case(ENV_DEADLOCK_LATER, M, FE, True),
    Case(SYS_DEADLOCK, M, FE, False),
    Case(SYS_DEADLOCK, MO, FE, False),
    Case(COUNTER, M, FE, False),
    Case(COUNTER_RESET, M, FE, True),
    Case(COUNTER_RESET, MO, FE, True),
    Case(MATCH, M, FE, True),
    Case(MATCH, MO, FE, False),
    Case(COPY, M, FE, True),
    Case(COPY, M, FF, False),
    Case(COPY, M, EF, False),
    Case(COPY, M, EE, True),
    Case(STAY, M, FE, True),
    Case(STAY, M, FF, False),
    Case(STAY, M, EF, True),
    Case(STAY, M, EE, True),
    Case(NO_SYS_INIT, M, FE, False),
    Case(NO_SYS_INIT, M, FF, False),
    Case(NO_SYS_INIT, M, EE, False),
    Case(NO_ENV_INIT, M, FE, True),
    Case(NO_ENV_INIT, M, FF, True),
    Case(NO_ENV_INIT, M, EF, True),
    Case(NO_ENV_INIT, M, EE, False),
]


def _id(case: Case) -> str:
    return f"{case.spec.name}-{case.semantics.value}-{case.init.value}"


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("case", CASES, ids=_id)
def test_classic_verdicts(case: Case, backend: str) -> None:
    for early_stop in (True, False):
        solution = solve(case.spec, SolverOptions(semantics=case.semantics, init=case.init,
                                                  backend=backend), early_stop=early_stop)
        assert solution.realizable is case.realizable
    if case.realizable:
        strategy = extract(solution)
        assert strategy.initial or case.init in (FE, FF, EF)
    else:
        counter = counterstrategy(solution)
        assert counter.play or not counter.initial


@pytest.mark.parametrize("backend", BACKENDS)
def test_moore_rejects_reading_next_env_values(backend: str) -> None:
    with pytest.raises(SpecError, match="Moore"):
        solve(ONLY_LIVENESS_SAFETY.__class__(
            "bad", ONLY_LIVENESS_SAFETY.variables,
            (guarantee(S, imp(x(n("g")), x(n("r")))),)), SolverOptions(semantics=MO,
                                                                       backend=backend))


@pytest.mark.parametrize("backend", BACKENDS)
def test_no_env_liveness_skips_the_x_fixpoint(backend: str) -> None:
    solution = solve(COUNTER_RESET, SolverOptions(backend=backend))
    # One cpre per y iteration when there is no assumption to violate.
    assert solution.stats.x_iterations == solution.stats.y_iterations


@pytest.mark.parametrize("backend", BACKENDS)
def test_early_stop_is_reported(backend: str) -> None:
    solution = solve(ONLY_LIVENESS, SolverOptions(backend=backend))
    full = solve(ONLY_LIVENESS, SolverOptions(backend=backend), early_stop=False)
    assert not solution.realizable and not full.realizable
    assert full.complete and not solution.complete
    # Stopped early, the winning set is an over-approximation of W.
    early = set(map(str, solution.game.table.enumerate(solution.winning, ONLY_LIVENESS.variables)))
    exact = set(map(str, full.game.table.enumerate(full.winning, ONLY_LIVENESS.variables)))
    assert exact <= early


@pytest.mark.parametrize("backend", BACKENDS)
def test_losing_play_of_only_liveness_is_a_lasso_without_grants(backend: str) -> None:
    counter = counterstrategy(solve(ONLY_LIVENESS, SolverOptions(backend=backend),
                                    early_stop=False))
    assert counter.loop_start is not None
    g = [v.name for v in counter.variables].index("g")
    assert not any(counter.steps[k].values[g] for k in counter.play[counter.loop_start:])
    assert "forever" in counter.play_table()


@pytest.mark.parametrize("backend", BACKENDS)
def test_system_deadlock_play_ends_in_a_dead_end(backend: str) -> None:
    counter = counterstrategy(solve(SYS_DEADLOCK, SolverOptions(backend=backend)))
    assert counter.loop_start is None
    assert counter.steps[counter.play[-1]].dead_end


# -- random specs: internal consistency of the solver --------------------------------------

RANDOM_VARS = (env("e1"), env("e2"), sys("s1"), sys("s2"))


def _atoms(names: list[str], primed: list[str]) -> st.SearchStrategy[Expr]:
    return st.one_of(st.sampled_from(names).map(Name),
                     st.sampled_from(primed).map(lambda v: Next(Name(v))))


def _formula(names: list[str], primed: list[str]) -> st.SearchStrategy[Expr]:
    return st.recursive(
        _atoms(names, primed),
        lambda inner: st.one_of(inner.map(Not),
                                st.builds(Binary, st.sampled_from(list(BinOp)), inner, inner)),
        max_leaves=5,
    )


ALL = ["e1", "e2", "s1", "s2"]


@st.composite
def random_specs(draw: st.DrawFn) -> GR1Spec:
    parts = []
    for _ in range(draw(st.integers(0, 2))):
        parts.append(assume(S, draw(_formula(ALL, ["e1", "e2"]))))
    for _ in range(draw(st.integers(0, 2))):
        parts.append(assume(L, draw(_formula(ALL, ALL))))
    for _ in range(draw(st.integers(0, 2))):
        parts.append(guarantee(S, draw(_formula(ALL, ["s1", "s2"]))))
    for _ in range(draw(st.integers(0, 2))):
        parts.append(guarantee(L, draw(_formula(ALL, ALL))))
    return GR1Spec("random", RANDOM_VARS, tuple(parts))


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=examples(40), deadline=None)
@given(spec_=random_specs(), semantics=st.sampled_from(list(Semantics)))
def test_warm_start_duality_and_extraction_agree(
    backend: str, spec_: GR1Spec, semantics: Semantics
) -> None:
    cold = solve(spec_, SolverOptions(semantics=semantics, backend=backend, warm_start=False),
                 early_stop=False)
    warm = solve(spec_, SolverOptions(semantics=semantics, backend=backend, warm_start=True),
                 early_stop=False)
    # Different managers: compare the winning states explicitly.
    states = list(cold.game.table.enumerate(cold.winning, spec_.variables))
    assert states == list(warm.game.table.enumerate(warm.winning, spec_.variables))
    assert cold.realizable == warm.realizable
    game = cold.game
    assert env_fixpoint(game, semantics).region == (game.domain & ~cold.winning)
    if cold.realizable:
        strategy = extract(warm)
        names = [v.name for v in strategy.variables]
        for state in strategy.states:
            values = dict(zip(names, state.values, strict=True))
            assert game.table.restrict(cold.winning, values) == game.manager.true
    else:
        counter = counterstrategy(cold)
        assert counter.play or not counter.initial
