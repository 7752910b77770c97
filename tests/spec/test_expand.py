"""Compile-time guards and indices: the compiled functions of ``Expander`` against its tree walk.

``const_int`` and ``const_bool`` run a function compiled once per expression and fall back to
the tree walk (``_eval_int``, ``_eval_bool``) where it fails. On random expressions, over bound
and unbound names, defines, tuples and every operator, both must give the same value or the
same error.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.errors import SpecError
from mtdra.spec import ast
from mtdra.spec.expand import Expander

# i and j are bound in every binding, k in none; c and b are defines (an integer, a guard),
# x a declared variable (never a constant).
DEFINES = {
    "c": ast.Define("c", ast.Arith(ast.ArithOp.ADD, ast.Name("i"), ast.IntConst(1))),
    "b": ast.Define("b", ast.Compare(ast.CmpOp.LT, ast.Name("i"), ast.Name("j"))),
}
EXPANDER = Expander({"x": False}, {}, DEFINES)

ints = st.recursive(
    st.one_of(st.integers(-3, 3).map(ast.IntConst),
              st.sampled_from(["i", "j", "k", "c", "x", "b"]).map(ast.Name)),
    lambda inner: st.builds(ast.Arith, st.sampled_from(list(ast.ArithOp)), inner, inner),
    max_leaves=6)

tuples = st.lists(ints, min_size=1, max_size=3).map(lambda items: ast.Tuple(tuple(items)))

comparisons = st.one_of(
    st.builds(ast.Compare, st.sampled_from(list(ast.CmpOp)), ints, ints),
    st.builds(ast.Compare, st.sampled_from(list(ast.CmpOp)), tuples, tuples),
    st.builds(ast.Compare, st.sampled_from(list(ast.CmpOp)), tuples, ints))

guards = st.recursive(
    st.one_of(comparisons, st.booleans().map(ast.BoolConst),
              st.sampled_from(["b", "i", "x"]).map(ast.Name)),
    lambda inner: st.one_of(
        st.builds(ast.Not, inner),
        st.builds(ast.Binary, st.sampled_from(list(ast.BinOp)), inner, inner)),
    max_leaves=6)

bindings = st.fixed_dictionaries({"i": st.integers(-2, 2), "j": st.integers(-2, 2)})


def _outcome(fn, *args):  # type: ignore[no-untyped-def]
    try:
        return "value", fn(*args)
    except SpecError as error:
        return "error", str(error), error.span


@settings(max_examples=examples(400), deadline=None)
@given(expr=guards, env=bindings)
def test_compiled_guard_matches_the_tree_walk(expr: ast.Expr, env: dict[str, int]) -> None:
    expected = _outcome(EXPANDER._eval_bool, expr, env)
    assert _outcome(EXPANDER.const_bool, expr, env) == expected
    # Twice: the second call runs the cached function.
    assert _outcome(EXPANDER.const_bool, expr, env) == expected


@settings(max_examples=examples(300), deadline=None)
@given(expr=ints, env=bindings)
def test_compiled_index_matches_the_tree_walk(expr: ast.Expr, env: dict[str, int]) -> None:
    expected = _outcome(EXPANDER._eval_int, expr, env)
    assert _outcome(EXPANDER.const_int, expr, env) == expected


def test_a_guard_is_compiled_once() -> None:
    expander = Expander({}, {}, {})
    guard = ast.Compare(ast.CmpOp.NE, ast.Tuple((ast.Name("i"), ast.Name("j"))),
                        ast.Tuple((ast.IntConst(1), ast.IntConst(2))))
    values = [expander.const_bool(guard, {"i": i, "j": j}) for i in (1, 2) for j in (1, 2)]
    assert values == [True, False, True, True]
    assert len(expander._bool_fns) == 1


SINGULARITY = """
spec sing
sys a[1..6][1..8]
guarantee G (exists i in 1..6, j in 1..8:
               a[i][j]' & (forall k in 1..6, l in 1..8 if (k, l) != (i, j): !a[k][l]'))
"""


def _nodes(spec: object) -> tuple[int, int]:
    """(nodes met walking every path, distinct nodes) of the spec's formulas."""
    stack = [part.formula for part in spec.parts]  # type: ignore[attr-defined]
    met, distinct = 0, set()
    while stack:
        node = stack.pop()
        met += 1
        distinct.add(id(node))
        stack.extend(ast.children(node))
    return met, len(distinct)


def test_the_singularity_rule_has_n_log_n_distinct_nodes_not_n_squared(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from mtdra.spec import parse_spec

    # The paper's singularity rule on its 6 x 8 grid: !a[k][l]' for every other cell of every
    # cell, 48 x 47 terms. Solved and shared: each cell adds only the path to its hole.
    shared = parse_spec(SINGULARITY)
    met, distinct = _nodes(shared)
    assert met == 48 * (47 * 3 + 46 + 3) + 47  # every path: 48 cells, 47 others each
    assert distinct < 700
    # Tried binding by binding and without shared bodies, every node is a copy of its own.
    monkeypatch.setattr(Expander, "grid", lambda self, binders, env: None)
    monkeypatch.setattr(Expander, "body", lambda self, body, binding: self.expand(body, binding))
    fresh = parse_spec(SINGULARITY)
    assert _nodes(fresh) == (met, met)
