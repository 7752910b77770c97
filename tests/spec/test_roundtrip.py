"""Printing and parsing are inverse: ``parse_text(print_spec(s)) == s`` (spans are not compared).

Random surface trees come from ``spec_gen``; the printer must insert exactly the parentheses
the grammar needs, so any precedence slip on either side shows up as an inequality.
"""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from profiles import examples
from spec_gen import exprs, specs

from mtdra.errors import Span
from mtdra.spec import ast, parse_text, print_expr, print_spec

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_example1.gr1"


@settings(max_examples=examples(300), deadline=None)
@given(specs)
def test_spec_round_trip(spec: ast.Spec) -> None:
    text = print_spec(spec)
    assert parse_text(text) == spec, text


@settings(max_examples=examples(400), deadline=None)
@given(exprs)
def test_expr_round_trip_and_canonical_text(expr: ast.Expr) -> None:
    text = print_expr(expr)
    parsed = parse_text(f"guarantee {text}").statements[0]
    assert isinstance(parsed, ast.Part)
    assert parsed.formula == expr, text
    # Printing is canonical: the reparsed tree prints to the same text.
    assert print_expr(parsed.formula) == text


def test_equality_ignores_spans() -> None:
    a = ast.Name("x", Span(1, 1, 1, 2))
    b = ast.Name("x", Span(7, 3, 7, 4))
    assert a == b
    assert ast.Name("x") != ast.Name("y")


def test_paper_example_round_trip() -> None:
    tree = parse_text(EXAMPLE.read_text(encoding="utf-8"))
    text = print_spec(tree)
    assert parse_text(text) == tree
    assert text.startswith("spec paper_example1\n")
    assert len(tree.statements) == 17  # 4 declarations, 3 defines, 10 parts


def test_spec_name_is_printed_first_wherever_it_was() -> None:
    tree = parse_text("sys x\nspec late\nguarantee x\n")
    assert tree.name == "late"
    assert print_spec(tree) == "spec late\nsys x\nguarantee x\n"


def test_printer_inserts_only_needed_parentheses() -> None:
    x, y = ast.Name("x"), ast.Name("y")
    one = ast.IntConst(1)
    cases = [
        (ast.Not(ast.Compare(ast.CmpOp.EQ, x, one)), "!(x = 1)"),
        (ast.Binary(ast.BinOp.AND, ast.Binary(ast.BinOp.OR, x, y), x), "(x | y) & x"),
        (ast.Binary(ast.BinOp.OR, x, ast.Binary(ast.BinOp.AND, y, x)), "x | y & x"),
        (ast.Binary(ast.BinOp.IMPLIES, ast.Binary(ast.BinOp.IMPLIES, x, y), x), "(x -> y) -> x"),
        (ast.Binary(ast.BinOp.IMPLIES, x, ast.Binary(ast.BinOp.IMPLIES, y, x)), "x -> y -> x"),
        (ast.Arith(ast.ArithOp.SUB, x, ast.Arith(ast.ArithOp.SUB, y, one)), "x - (y - 1)"),
        (ast.Arith(ast.ArithOp.SUB, ast.Arith(ast.ArithOp.SUB, x, y), one), "x - y - 1"),
        (ast.Next(x), "x'"),
        (ast.Next(ast.Binary(ast.BinOp.AND, x, y)), "X (x & y)"),
        (ast.Until(ast.Until(x, y), x), "(x U y) U x"),
        (ast.Temporal(ast.TempOp.ALWAYS, ast.Temporal(ast.TempOp.EVENTUALLY, x)), "G F x"),
        (ast.Arith(ast.ArithOp.SUB, x, ast.IntConst(-3)), "x - -3"),
        (ast.Binary(ast.BinOp.AND, x, ast.Quantifier(
            ast.QuantKind.FORALL, (ast.Binder("i", one, ast.IntConst(3)),), None, y)),
         "x & (forall i in 1..3: y)"),
        (ast.Tuple((x, y)), "(x, y)"),
    ]
    for expr, text in cases:
        assert print_expr(expr) == text
