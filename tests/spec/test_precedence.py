"""Operator precedence and grouping of the DSL (README, "Precedence, loosest first").

Each row is an input formula and the tree it must parse to; spans are not compared.
"""

from __future__ import annotations

import pytest

from mtdra.spec import SpecError, ast, parse_text
from mtdra.spec.ast import ArithOp, BinOp, CmpOp, QuantKind, TempOp

a, b, c, x = ast.Name("a"), ast.Name("b"), ast.Name("c"), ast.Name("x")


def i(v: int) -> ast.IntConst:
    return ast.IntConst(v)


def bin_(op: BinOp, left: ast.Expr, right: ast.Expr) -> ast.Binary:
    return ast.Binary(op, left, right)


def AND(left: ast.Expr, right: ast.Expr) -> ast.Binary:
    return bin_(BinOp.AND, left, right)


def OR(left: ast.Expr, right: ast.Expr) -> ast.Binary:
    return bin_(BinOp.OR, left, right)


def IMP(left: ast.Expr, right: ast.Expr) -> ast.Binary:
    return bin_(BinOp.IMPLIES, left, right)


def IFF(left: ast.Expr, right: ast.Expr) -> ast.Binary:
    return bin_(BinOp.IFF, left, right)


def EQ(left: ast.Expr, right: ast.Expr) -> ast.Compare:
    return ast.Compare(CmpOp.EQ, left, right)


def G(arg: ast.Expr) -> ast.Temporal:
    return ast.Temporal(TempOp.ALWAYS, arg)


def F(arg: ast.Expr) -> ast.Temporal:
    return ast.Temporal(TempOp.EVENTUALLY, arg)


def formula(text: str) -> ast.Expr:
    (part,) = parse_text(f"guarantee {text}\n").statements
    assert isinstance(part, ast.Part)
    return part.formula


TABLE: list[tuple[str, ast.Expr]] = [
    ("a | b & c", OR(a, AND(b, c))),
    ("a & b | c", OR(AND(a, b), c)),
    ("a | b | c", OR(OR(a, b), c)),
    ("a & b & c", AND(AND(a, b), c)),
    ("a -> b -> c", IMP(a, IMP(b, c))),
    ("a <-> b <-> c", IFF(a, IFF(b, c))),
    ("a -> b <-> c", IFF(IMP(a, b), c)),
    ("a <-> b -> c", IFF(a, IMP(b, c))),
    ("a | b -> c", IMP(OR(a, b), c)),
    ("a & b U c", AND(a, ast.Until(b, c))),
    ("a U b & c", AND(ast.Until(a, b), c)),
    ("a U b U c", ast.Until(a, ast.Until(b, c))),
    ("!a U b", ast.Until(ast.Not(a), b)),
    ("!a & b", AND(ast.Not(a), b)),
    ("!!a", ast.Not(ast.Not(a))),
    ("G a -> b", IMP(G(a), b)),
    ("G F a", G(F(a))),
    ("F G a", F(G(a))),
    ("G (a -> F b)", G(IMP(a, F(b)))),
    ("!x = 3", ast.Not(EQ(x, i(3)))),
    ("x + 1 - 2", ast.Arith(ArithOp.SUB, ast.Arith(ArithOp.ADD, x, i(1)), i(2))),
    ("x - (1 - 2)", ast.Arith(ArithOp.SUB, x, ast.Arith(ArithOp.SUB, i(1), i(2)))),
    ("x - -1 = -2", EQ(ast.Arith(ArithOp.SUB, x, i(-1)), i(-2))),
    ("x' = x + 1", EQ(ast.Next(x), ast.Arith(ArithOp.ADD, x, i(1)))),
    ("x + 1 = x'", EQ(ast.Arith(ArithOp.ADD, x, i(1)), ast.Next(x))),
    ("x'' = 1", EQ(ast.Next(ast.Next(x)), i(1))),
    ("X x = 3", ast.Next(EQ(x, i(3)))),
    ("next(x) = 3", EQ(ast.Next(x), i(3))),
    ("next(a & b)", ast.Next(AND(a, b))),
    ("G x' = x", G(EQ(ast.Next(x), x))),
    ("x != 1 & x <= 2 | x > 0",
     OR(AND(ast.Compare(CmpOp.NE, x, i(1)), ast.Compare(CmpOp.LE, x, i(2))),
        ast.Compare(CmpOp.GT, x, i(0)))),
    ("a = b", EQ(a, b)),
    ("(a, b) != (1, x)", ast.Compare(CmpOp.NE, ast.Tuple((a, b)), ast.Tuple((i(1), x)))),
    ("a[1][x + 1]'", ast.Next(ast.Index(a, (i(1), ast.Arith(ArithOp.ADD, x, i(1)))))),
    # Unicode spellings.
    ("¬a ∧ b ∨ c", OR(AND(ast.Not(a), b), c)),
    ("a → b ↔ c", IFF(IMP(a, b), c)),
    ("□ ◇ a", G(F(a))),
    ("◯a", ast.Next(a)),
    ("○a", ast.Next(a)),
    ("□(a → ◯b)", G(IMP(a, ast.Next(b)))),
    ("[]<>a", G(F(a))),
    ("[] (a -> <> b)", G(IMP(a, F(b)))),
    # A quantifier's body extends as far to the right as possible.
    ("forall k in 1..2: a & b -> c",
     ast.Quantifier(QuantKind.FORALL, (ast.Binder("k", i(1), i(2)),), None,
                    IMP(AND(a, b), c))),
    ("exists k in 1..2, m in k..3 if k != m: a <-> b",
     ast.Quantifier(QuantKind.EXISTS,
                    (ast.Binder("k", i(1), i(2)), ast.Binder("m", ast.Name("k"), i(3))),
                    ast.Compare(CmpOp.NE, ast.Name("k"), ast.Name("m")), IFF(a, b))),
    ("a & (forall k in 1..2: b) | c",
     OR(AND(a, ast.Quantifier(QuantKind.FORALL, (ast.Binder("k", i(1), i(2)),), None, b)),
        c)),
    ("forall k in 1..2: exists m in 1..2: a",
     ast.Quantifier(QuantKind.FORALL, (ast.Binder("k", i(1), i(2)),), None,
                    ast.Quantifier(QuantKind.EXISTS, (ast.Binder("m", i(1), i(2)),), None, a))),
    # Comments and layout do not matter.
    ("a # & b\n  & c", AND(a, c)),
    ("a\n&\nb", AND(a, b)),
    ("(((a)))", a),
]


@pytest.mark.parametrize(("text", "expected"), TABLE, ids=[t for t, _ in TABLE])
def test_precedence(text: str, expected: ast.Expr) -> None:
    assert formula(text) == expected


@pytest.mark.parametrize("text", [
    "a < b < c", "a = b = c", "x = 1 != 2", "a & forall k in 1..2: b", "G forall k in 1..2: b",
    "a b", "-x", "a U", "x'(1)",
])
def test_not_accepted(text: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_text(f"guarantee {text}\n")
    assert info.value.message.startswith("unexpected")


def test_comparisons_do_not_chain_error_position() -> None:
    with pytest.raises(SpecError) as info:
        parse_text("guarantee a < b < c\n")
    span = info.value.span
    assert span is not None and (span.line, span.col) == (1, 17)
    assert info.value.message == "unexpected '<'"


def test_statements_need_no_terminators_even_on_one_line() -> None:
    tree = parse_text("spec s sys a, b guarantee a & b assume l: G F b define d := a")
    assert tree == ast.Spec("s", (
        ast.VarDecl(ast.Owner.SYS, (ast.Declarator("a"), ast.Declarator("b")), None),
        ast.Part(ast.Side.GUARANTEE, None, AND(a, b)),
        ast.Part(ast.Side.ASSUME, "l", G(F(b))),
        ast.Define("d", a),
    ))


def test_a_label_is_a_name_before_a_colon() -> None:
    tree = parse_text("guarantee g: a\nguarantee g\n")
    assert tree.statements == (ast.Part(ast.Side.GUARANTEE, "g", a),
                               ast.Part(ast.Side.GUARANTEE, None, ast.Name("g")))


def test_comments_anywhere() -> None:
    text = "# head\nsys a # the attacker\n# between\nguarantee a # tail"
    assert parse_text(text) == parse_text("sys a guarantee a")
