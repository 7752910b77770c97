"""The symbolic layer: AST → BDD compiler against direct evaluation, domains, order, picks."""

from __future__ import annotations

import itertools
import operator
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.errors import InputError, SpecError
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
)
from mtdra.spec.gr1spec import Variable
from mtdra.symbolic import Compiler, VarTable, make_manager, variable_order
from mtdra.symbolic.compiler import compare_terms

BACKENDS = ["cudd", "autoref"]

# a : bool, p : 1..3 (2 bits, one code out of domain), q : -1..1 (2 bits, one code out).
VARIABLES = (
    Variable("a", Owner.ENV, 0, 1, True),
    Variable("p", Owner.SYS, 1, 3, False),
    Variable("q", Owner.ENV, -1, 1, False),
)
BOOL_NAMES = ["a"]
INT_NAMES = ["p", "q"]


def table_for(backend: str, variables: tuple[Variable, ...] = VARIABLES) -> VarTable:
    return VarTable(make_manager(backend), variables)


# -- a tiny reference evaluator --------------------------------------------------------------

Env = dict[str, int]

_CMP = {CmpOp.EQ: operator.eq, CmpOp.NE: operator.ne, CmpOp.LT: operator.lt,
        CmpOp.LE: operator.le, CmpOp.GT: operator.gt, CmpOp.GE: operator.ge}


def evaluate(e: Expr, cur: Env, nxt: Env, primed: bool = False) -> Any:
    match e:
        case BoolConst(value=v):
            return v
        case IntConst(value=v):
            return v
        case Name(name=n):
            value = (nxt if primed else cur)[n]
            return bool(value) if n in BOOL_NAMES else value
        case Next(arg=arg):
            return evaluate(arg, cur, nxt, True)
        case Not(arg=arg):
            return not evaluate(arg, cur, nxt, primed)
        case Binary(op=op, left=l, right=r):
            x, y = evaluate(l, cur, nxt, primed), evaluate(r, cur, nxt, primed)
            return {BinOp.AND: x and y, BinOp.OR: x or y, BinOp.IMPLIES: (not x) or y,
                    BinOp.IFF: x == y}[op]
        case Compare(op=op, left=l, right=r):
            return _CMP[op](evaluate(l, cur, nxt, primed), evaluate(r, cur, nxt, primed))
        case Arith(op=op, left=l, right=r):
            x, y = evaluate(l, cur, nxt, primed), evaluate(r, cur, nxt, primed)
            return x + y if op is ArithOp.ADD else x - y
    raise AssertionError(e)


def valuations(variables: tuple[Variable, ...] = VARIABLES) -> Iterator[Env]:
    for values in itertools.product(*(v.values() for v in variables)):
        yield dict(zip((v.name for v in variables), values, strict=True))


# -- random core formulas ----------------------------------------------------------------------

def _maybe_next(s: st.SearchStrategy[Expr]) -> st.SearchStrategy[Expr]:
    return st.one_of(s, s.map(Next))


int_atoms = st.one_of(
    st.integers(-2, 4).map(IntConst),
    _maybe_next(st.sampled_from(INT_NAMES).map(Name)),
)
int_terms = st.recursive(
    int_atoms,
    lambda inner: st.builds(Arith, st.sampled_from(list(ArithOp)), inner, inner),
    max_leaves=4,
)
bool_atoms = st.one_of(
    st.booleans().map(BoolConst),
    _maybe_next(st.sampled_from(BOOL_NAMES).map(Name)),
    st.builds(Compare, st.sampled_from(list(CmpOp)), int_terms, int_terms),
)
formulas = st.recursive(
    bool_atoms,
    lambda inner: st.one_of(
        inner.map(Not),
        st.builds(Binary, st.sampled_from(list(BinOp)), inner, inner),
        st.builds(Compare, st.sampled_from([CmpOp.EQ, CmpOp.NE]), inner, inner),
    ),
    max_leaves=8,
)


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=examples(60), deadline=None)
@given(formula=formulas)
def test_compiler_agrees_with_evaluation_on_every_valuation(backend: str, formula: Expr) -> None:
    table = table_for(backend)
    m = table.manager
    compiled = Compiler(table).formula(formula)
    expected = m.false
    for cur in valuations():
        for nxt in valuations():
            if evaluate(formula, cur, nxt):
                expected |= table.cube(cur) & table.cube(nxt, primed=True)
    in_domain = table.domain(VARIABLES) & table.domain(VARIABLES, primed=True)
    assert (compiled & in_domain) == expected


@settings(max_examples=examples(150), deadline=None)
@given(op=st.sampled_from(list(CmpOp)),
       sides=st.tuples(*[st.lists(st.one_of(st.none(), st.integers(-3, 3)), min_size=8,
                                  max_size=8)] * 2))
def test_a_comparison_of_terms_is_the_disjunction_over_the_pairs_that_pass(
        op: CmpOp, sides: tuple[list[int | None], list[int | None]]) -> None:
    # Each term gives the valuation k of three digits (its own) the value sides[i][k], or no
    # value; its conditions are disjoint, as a compiled term's are.
    m = make_manager("autoref")
    m.declare("a0", "a1", "a2", "b0", "b1", "b2")
    terms: list[dict[int, Any]] = []
    for prefix, values in zip("ab", sides, strict=True):
        term: dict[int, Any] = {}
        for k, value in enumerate(values):
            if value is not None:
                cube = m.cube({f"{prefix}{d}": bool(k >> d & 1) for d in range(3)})
                term[value] = term.get(value, m.false) | cube
        terms.append(term)
    left, right = terms
    expected = m.false
    for a, a_cond in left.items():
        for b, b_cond in right.items():
            if _CMP[op](a, b):
                expected |= a_cond & b_cond
    assert compare_terms(m, op, left, right) == expected


@pytest.mark.parametrize("backend", BACKENDS)
def test_arithmetic_is_unbounded(backend: str) -> None:
    # p : 1..3; p + 1 = 4 is satisfiable only through p = 3, and p - 5 < -3 for every p.
    table = table_for(backend)
    compiler = Compiler(table)
    top = compiler.formula(Compare(CmpOp.EQ, Arith(ArithOp.ADD, Name("p"), IntConst(1)),
                                   IntConst(4)))
    assert top == table.eq("p", 3)
    assert compiler.formula(Compare(CmpOp.LT, Arith(ArithOp.SUB, Name("p"), IntConst(5)),
                                    IntConst(-1))) & table.domain(VARIABLES) == \
        table.domain(VARIABLES)
    assert compiler.term(Arith(ArithOp.SUB, Name("q"), Name("p"))).keys() == set(range(-4, 1))


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_value_conditions_of_a_variable_are_its_equalities(backend: str) -> None:
    variables = (Variable("r", Owner.ENV, 1, 64, False), Variable("s", Owner.SYS, -2, 2, False),
                 Variable("t", Owner.SYS, 0, 0, False), Variable("u", Owner.SYS, 3, 7, False))
    table = table_for(backend, variables)
    for variable in variables:
        for primed in (False, True):
            values = table.values(variable.name, primed)
            assert list(values) == list(variable.values())
            assert values == {v: table.eq(variable.name, v, primed) for v in variable.values()}
            assert table.values(variable.name, primed) is values  # made once


@pytest.mark.parametrize("backend", BACKENDS)
def test_int_domain_is_enforced(backend: str) -> None:
    table = table_for(backend)
    m = table.manager
    for primed in (False, True):
        # p : 1..3 has 4 codes; the domain keeps exactly 3, q : -1..1 likewise.
        assert list(table.enumerate(m.true, [VARIABLES[1]], primed)) == \
            [{"p": 1}, {"p": 2}, {"p": 3}]
        assert table.eq("p", 0, primed) == m.false
        assert table.eq("p", 4, primed) == m.false
        domain = table.domain([VARIABLES[1]], primed)
        assert m.count(domain, nvars=2) == 3
    with pytest.raises(ValueError):
        table.cube({"p": 4})


@pytest.mark.parametrize("backend", BACKENDS)
def test_variable_order_is_declaration_order_interleaved(backend: str) -> None:
    table = table_for(backend)
    m = table.manager
    expected = ["a", "a'", "p.1", "p.1'", "p.0", "p.0'", "q.1", "q.1'", "q.0", "q.0'"]
    assert list(table.order) == expected
    assert [m.level_of_var(name) for name in expected] == list(range(len(expected)))
    assert m.configure()["reordering"] is False


@pytest.mark.parametrize("backend", BACKENDS)
def test_pick_and_enumerate_are_sorted_and_minimal(backend: str) -> None:
    table = table_for(backend)
    m = table.manager
    some = (table.eq("p", 2) | table.eq("p", 3)) & (table.eq("q", 0) | table.eq("q", 1))
    some = some & (table.var("a") | table.eq("q", 1))
    everything = list(table.enumerate(some, VARIABLES))
    brute = [v for v in valuations()
             if v["p"] in (2, 3) and v["q"] in (0, 1) and (v["a"] or v["q"] == 1)]
    decoded = [{k: int(x) for k, x in v.items()} for v in everything]
    assert decoded == brute  # itertools.product order is the documented order
    assert table.pick(some, VARIABLES) == everything[0] == {"a": False, "p": 2, "q": 1}
    assert table.pick(m.false, VARIABLES) is None
    # Projection: variables not asked for are quantified away.
    assert list(table.enumerate(some, [VARIABLES[2]])) == [{"q": 0}, {"q": 1}]


@pytest.mark.parametrize("backend", BACKENDS)
def test_compiled_results_are_deterministic_across_managers(backend: str) -> None:
    formula = Compare(CmpOp.LE, Arith(ArithOp.ADD, Name("p"), Next(Name("q"))), IntConst(2))
    picks = []
    for _ in range(2):
        table = table_for(backend)
        node = Compiler(table).formula(formula)
        picks.append((list(table.enumerate(node, VARIABLES)),
                       list(table.enumerate(node, VARIABLES, primed=True))))
    assert picks[0] == picks[1]


def test_compiler_rejects_ill_typed_formulas() -> None:
    compiler = Compiler(table_for("autoref"))
    with pytest.raises(SpecError):
        compiler.formula(Name("nope"))
    with pytest.raises(SpecError):
        compiler.formula(Name("p"))
    with pytest.raises(SpecError):
        compiler.formula(Next(Next(Name("a"))))
    with pytest.raises(SpecError):
        compiler.formula(Compare(CmpOp.EQ, Name("a"), IntConst(1)))


def test_unknown_backend_is_an_input_error() -> None:
    with pytest.raises(InputError):
        make_manager("sylvan")


@pytest.mark.parametrize("backend", BACKENDS)
def test_index_order_puts_equal_indices_side_by_side(backend: str) -> None:
    variables = (
        Variable("d[1][2]", Owner.ENV, 0, 1, True),
        Variable("d[2][1]", Owner.ENV, 0, 1, True),
        Variable("a[1][2]", Owner.SYS, 0, 1, True),
        Variable("a[2][1]", Owner.SYS, 0, 1, True),
        Variable("flag", Owner.SYS, 0, 1, True),
    )
    order = variable_order(variables, "index")
    assert [v.name for v in order] == ["flag", "d[1][2]", "a[1][2]", "d[2][1]", "a[2][1]"]
    assert variable_order(variables) == list(variables)
    table = VarTable(make_manager(backend), variables, order)
    assert table.order[:4] == ("flag", "flag'", "d[1][2]", "d[1][2]'")
    # Valuations still follow spec order.
    assert list(table.pick(table.manager.true, variables) or {}) == [v.name for v in variables]
    with pytest.raises(InputError):
        variable_order(variables, "random")


def test_making_a_manager_leaves_dd_whole_for_a_program_that_uses_it_too() -> None:
    """mtdra imports dd as it is: in a fresh interpreter whose first BDD manager is mtdra's,
    dd's own networkx conversion still works afterwards."""
    import subprocess
    import sys

    code = ("from mtdra.symbolic import make_manager; make_manager('cudd')\n"
            "import dd.bdd\n"
            "b = dd.bdd.BDD(); b.declare('x'); u = b.add_expr('x')\n"
            "print(dd.bdd.to_nx(b, [u]).number_of_nodes())\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) >= 2


def test_a_cudd_manager_starts_with_a_small_computed_table_that_grows(tmp_path: Path) -> None:
    import warnings

    from mtdra.gr1 import solve
    from mtdra.gr1.relation import strategy_relation
    from mtdra.scenario.generate import generate_int
    from mtdra.scenario.model import load_scenario
    from mtdra.spec import parse_spec
    from mtdra.symbolic.manager import CUDD_INITIAL_CACHE

    def cache_size(manager: Any) -> int:
        with warnings.catch_warnings():  # dd warns that the unit of another key changed
            warnings.simplefilter("ignore")
            return int(manager.statistics()["cache_size"])

    assert cache_size(make_manager("cudd")) == CUDD_INITIAL_CACHE
    # Building the strategy relation of a 16 x 16 grid over its whole winning region hits the
    # table often enough that CUDD enlarges it.
    grid = tmp_path / "grid16.yaml"
    grid.write_text("grid: {rows: 16, cols: 16}\nattacker: {start: [1, 1]}\n"
                    "defenders: [{start: [16, 16]}]\ntargets: [[1, 8], [8, 8], [8, 1]]\n",
                    encoding="utf-8")
    solution = solve(parse_spec(generate_int(load_scenario(grid))))
    strategy_relation(solution)
    assert cache_size(solution.game.manager) > CUDD_INITIAL_CACHE
