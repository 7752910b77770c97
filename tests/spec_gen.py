"""Hypothesis strategies for random *surface* ASTs of the mtdra DSL (``mtdra.spec.ast``).

The trees are syntactic only: they need not type-check or be GR(1); they exist to test that
``parse_text(print_spec(tree)) == tree``. Every node kind appears: constants (negative integers
included), names (never a keyword), indexing, the three spellings of next (one node), every
boolean, comparison and arithmetic operator, G/F, U, tuples of two or more items and
quantifiers with and without guards; statements of every kind, with and without labels.
"""

from __future__ import annotations

from hypothesis import strategies as st

from mtdra.spec import ast

KEYWORDS = frozenset({
    "spec", "env", "sys", "define", "assume", "guarantee", "bool", "forall", "exists", "in", "if",
    "true", "false", "next", "G", "F", "X", "U"})

names: st.SearchStrategy[str] = st.from_regex(
    r"[A-Za-z_][A-Za-z0-9_]{0,5}", fullmatch=True).filter(lambda s: s not in KEYWORDS)
ints = st.integers(min_value=-60, max_value=60)


def _leaves() -> st.SearchStrategy[ast.Expr]:
    return st.one_of(
        st.builds(ast.BoolConst, st.booleans()),
        st.builds(ast.IntConst, ints),
        st.builds(ast.Name, names),
    )


def _branches(sub: st.SearchStrategy[ast.Expr]) -> st.SearchStrategy[ast.Expr]:
    pair = (sub, sub)
    binders = st.lists(st.builds(ast.Binder, names, sub, sub), min_size=1, max_size=2)
    return st.one_of(
        st.builds(ast.Index, st.builds(ast.Name, names),
                  st.lists(sub, min_size=1, max_size=3).map(tuple)),
        st.builds(ast.Next, sub),
        st.builds(ast.Not, sub),
        st.builds(ast.Binary, st.sampled_from(ast.BinOp), *pair),
        st.builds(ast.Compare, st.sampled_from(ast.CmpOp), *pair),
        st.builds(ast.Arith, st.sampled_from(ast.ArithOp), *pair),
        st.builds(ast.Temporal, st.sampled_from(ast.TempOp), sub),
        st.builds(ast.Until, *pair),
        st.builds(ast.Tuple, st.lists(sub, min_size=2, max_size=3).map(tuple)),
        st.builds(ast.Quantifier, st.sampled_from(ast.QuantKind), binders.map(tuple),
                  st.none() | sub, sub),
    )


exprs: st.SearchStrategy[ast.Expr] = st.recursive(_leaves(), _branches, max_leaves=14)

_dims = st.builds(ast.Dim, ints, ints)
_declarators = st.builds(ast.Declarator, names, st.lists(_dims, max_size=2).map(tuple))
_types = st.one_of(st.none(), st.builds(ast.BoolType), st.builds(ast.IntType, ints, ints))

statements: st.SearchStrategy[ast.Statement] = st.one_of(
    st.builds(ast.VarDecl, st.sampled_from(ast.Owner),
              st.lists(_declarators, min_size=1, max_size=3).map(tuple), _types),
    st.builds(ast.Define, names, exprs),
    st.builds(ast.Part, st.sampled_from(ast.Side), st.none() | names, exprs),
)

specs: st.SearchStrategy[ast.Spec] = st.builds(
    ast.Spec, st.none() | names, st.lists(statements, max_size=5).map(tuple))
