"""Integer comparisons compiled as circuits over the binary digits, against brute force.

The reference evaluates a comparison on every in-domain valuation of the integer variables it
reads (each with its copy, current or next) and builds the disjunction of the satisfying
valuations; BDDs are canonical, so the compiled node must be that very node, whichever form
(circuits or value maps) the compiler chooses.
"""

from __future__ import annotations

import itertools
import operator
from collections.abc import Callable

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.bdd import Node
from mtdra.spec.ast import Arith, ArithOp, CmpOp, Compare, Expr, IntConst, Name, Next, Owner
from mtdra.spec.gr1spec import Variable
from mtdra.symbolic import Compiler, VarTable, make_manager

BACKENDS = ["cudd", "autoref"]
NAMES = ("x", "y", "z")

_CMP: dict[CmpOp, Callable[[int, int], bool]] = {
    CmpOp.EQ: operator.eq, CmpOp.NE: operator.ne, CmpOp.LT: operator.lt,
    CmpOp.LE: operator.le, CmpOp.GT: operator.gt, CmpOp.GE: operator.ge}

Copy = tuple[str, bool]  # a variable's name and whether it is the next-step copy


def _value(e: Expr, env: dict[Copy, int], primed: bool = False) -> int:
    match e:
        case IntConst(value=v):
            return v
        case Name(name=n):
            return env[(n, primed)]
        case Next(arg=arg):
            return _value(arg, env, True)
        case Arith(op=op, left=left, right=right):
            a, b = _value(left, env, primed), _value(right, env, primed)
            return a + b if op is ArithOp.ADD else a - b
    raise AssertionError(e)


def _copies(e: Expr, primed: bool = False) -> set[Copy]:
    match e:
        case Name(name=n):
            return {(n, primed)}
        case Next(arg=arg):
            return _copies(arg, True)
        case Arith(left=left, right=right):
            return _copies(left, primed) | _copies(right, primed)
    return set()


def reference(table: VarTable, comparison: Compare) -> Node:
    """The satisfying in-domain valuations of the copies ``comparison`` reads, one by one."""
    m = table.manager
    copies = sorted(_copies(comparison.left) | _copies(comparison.right))
    result = m.false
    domains = [table.variable(name).values() for name, _ in copies]
    for values in itertools.product(*domains):
        env = dict(zip(copies, values, strict=True))
        if _CMP[comparison.op](_value(comparison.left, env), _value(comparison.right, env)):
            cube = m.true
            for (name, primed), value in env.items():
                cube &= table.eq(name, value, primed)
            result |= cube
    return result


# Domains: negative bounds, one-value domains, and sizes that fill their digits or not.
domains = st.tuples(st.integers(-6, 6), st.integers(1, 9)).map(lambda t: (t[0], t[0] + t[1] - 1))


def _terms(names: st.SearchStrategy[str]) -> st.SearchStrategy[Expr]:
    atom = st.one_of(st.integers(-12, 12).map(IntConst), names.map(Name),
                     names.map(lambda n: Next(Name(n))))
    return st.recursive(
        atom,
        lambda inner: st.one_of(
            st.builds(Arith, st.sampled_from(list(ArithOp)), inner, inner),
            # Next over a whole sum, as the spec's x' applied to a term gives.
            st.builds(Arith, st.sampled_from(list(ArithOp)), names.map(Name),
                      names.map(Name)).map(Next),
        ),
        max_leaves=4,
    )


@st.composite
def cases(draw: st.DrawFn) -> tuple[tuple[Variable, ...], Compare]:
    count = draw(st.integers(1, 3))
    variables = tuple(Variable(NAMES[k], Owner.SYS, *draw(domains), False) for k in range(count))
    names = st.sampled_from(NAMES[:count])
    terms = _terms(names)
    return variables, Compare(draw(st.sampled_from(list(CmpOp))), draw(terms), draw(terms))


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=examples(200), deadline=None)
@given(case=cases())
def test_circuits_and_value_maps_give_the_node_of_the_satisfying_valuations(
        backend: str, case: tuple[tuple[Variable, ...], Compare]) -> None:
    variables, comparison = case
    table = VarTable(make_manager(backend), variables)
    expected = reference(table, comparison)
    circuits = Compiler(table, value_map_limit=0).formula(comparison)
    value_maps = Compiler(table, value_map_limit=10**9).formula(comparison)
    assert circuits == expected
    assert value_maps == expected
    assert Compiler(table).formula(comparison) == expected


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_large_domain_is_compiled_by_circuits_that_do_not_wrap_around(backend: str) -> None:
    # 0..99 is above the value map limit: a + 1 = 0 holds nowhere, a' = a + 1 | a' = 0 is the
    # successor relation on 0..99 with its domains.
    variables = (Variable("a", Owner.SYS, 0, 99, False),)
    table = VarTable(make_manager(backend), variables)
    m = table.manager
    compiler = Compiler(table)
    a, after = Name("a"), Next(Name("a"))
    assert compiler.formula(Compare(CmpOp.EQ, Arith(ArithOp.ADD, a, IntConst(1)),
                                    IntConst(0))) == m.false
    successor = compiler.formula(Compare(CmpOp.EQ, after, Arith(ArithOp.ADD, a, IntConst(1))))
    expected = m.false
    for v in range(99):
        expected |= table.eq("a", v) & table.eq("a", v + 1, primed=True)
    assert successor == expected
    # The difference of two copies may be negative.
    below = compiler.formula(Compare(CmpOp.LT, Arith(ArithOp.SUB, after, a), IntConst(-97)))
    assert below == (table.eq("a", 99) & table.eq("a", 0, primed=True)) | \
        (table.eq("a", 99) & table.eq("a", 1, primed=True)) | \
        (table.eq("a", 98) & table.eq("a", 0, primed=True))
