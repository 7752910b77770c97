"""Bounds of declarations written with defines: ``define N := 3`` then ``env r[1..N]``.

The bounds of array dimensions and integer types are constant integer terms: integer literals,
``+``, ``-``, parentheses and defines written above the declaration whose bodies are such terms.
The checker evaluates them; the checked ``GR1Spec`` holds plain integer domains, the same as
for the literals, so every later stage (solvers, exporters) sees no difference. A bound that is
not a constant integer is a located ``SpecError``.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples
from spec_gen import exprs, names

from mtdra.errors import MtdraError
from mtdra.spec import SpecError, ast, check_text, parse_spec, parse_text, print_spec
from mtdra.spec.check import BOUND_RULE

README_EXAMPLE = "define N := 3\nenv r[1..N]\n"


def domains(text: str) -> list[tuple[str, int, int, bool]]:
    return [(v.name, v.lo, v.hi, v.is_bool) for v in parse_spec(text).variables]


def test_the_readme_example_checks_to_an_array_of_three() -> None:
    assert domains(README_EXAMPLE) == [
        ("r[1]", 0, 1, True), ("r[2]", 0, 1, True), ("r[3]", 0, 1, True)]


def test_an_integer_type_bounded_by_a_define() -> None:
    assert domains("define N := 3\nsys x : 0..N\n") == [("x", 0, 3, False)]


@pytest.mark.parametrize(("text", "expected"), [
    ("define N := 3\nsys a[0..N-1] : 0..1\n", [(f"a[{i}]", 0, 1, False) for i in range(3)]),
    ("define N := 3\nsys x : 0..(N+1)\n", [("x", 0, 4, False)]),
    ("define N := 3\nsys x : -1..N + 1\n", [("x", -1, 4, False)]),
    ("define N := 3\nsys x : N - 5..-1\n", [("x", -2, -1, False)]),
    ("define N := 3\nsys x : 0 - N..(((N)))\n", [("x", -3, 3, False)]),
    ("define N := 2\ndefine M := N + 1\nsys a[0..N-1][1..M]\n",
     [(f"a[{i}][{j}]", 0, 1, True) for i in range(2) for j in range(1, 4)]),
    # A define's body may read a define written after it, as long as both stand above the
    # declaration.
    ("define M := N - 1\ndefine N := 3\nsys x : 0..M\n", [("x", 0, 2, False)]),
    ("define N := 2\nenv p, q[1..N] : 0..N\n",
     [("p", 0, 2, False), ("q[1]", 0, 2, False), ("q[2]", 0, 2, False)]),
])
def test_bounds_with_arithmetic(text: str, expected: list[tuple[str, int, int, bool]]) -> None:
    assert domains(text) == expected


def test_a_bound_with_a_define_checks_to_the_spec_with_the_literal() -> None:
    parts = "guarantee G (x' = x | x' = 0) & r[3]\n"
    written = parse_spec("define N := 3\nenv r[1..N]\nsys x : 0..N - 1\n" + parts)
    literal = parse_spec("define N := 3\nenv r[1..3]\nsys x : 0..2\n" + parts)
    assert written == literal


def test_a_quantifier_range_may_use_a_define() -> None:
    spec = parse_spec("define N := 3\nsys r[1..N]\nguarantee forall i in 1..N: r[i]\n")
    (init,) = spec.sys_init
    assert ast.names_in(init) == ("r[1]", "r[2]", "r[3]")
    spec = parse_spec("define N := 3\nsys r[1..N]\nguarantee exists i in N - 1..N: r[i]\n")
    (init,) = spec.sys_init
    assert ast.names_in(init) == ("r[2]", "r[3]")


def test_literal_bounds_parse_to_integers_and_others_to_terms() -> None:
    tree = parse_text("define N := 3\nsys a[(1)..N - 1][-2..0] : -1..(N)\n")
    decl = tree.statements[1]
    n = ast.Name("N")
    assert decl == ast.VarDecl(ast.Owner.SYS, (ast.Declarator("a", (
        ast.Dim(1, ast.Arith(ast.ArithOp.SUB, n, ast.IntConst(1))), ast.Dim(-2, 0))),),
        ast.IntType(-1, n))


def test_a_declaration_with_defines_prints_and_parses_back() -> None:
    text = ("define N := 3\ndefine M := N + 1\nsys a[0..N-1][1..(M)] : -1..(N + 1)\n"
            "sys b[M - N..M] : 0..M - (N - 1)\nguarantee G (a[0][1]' = b[1])\n")
    tree = parse_text(text)
    printed = print_spec(tree)
    assert "sys a[0..N - 1][1..M] : -1..N + 1\n" in printed
    assert "sys b[M - N..M] : 0..M - (N - 1)\n" in printed
    assert parse_text(printed) == tree
    assert check_text(printed).spec == parse_spec(text)


def _bound(expr: ast.Expr) -> ast.Bound:
    return expr.value if isinstance(expr, ast.IntConst) else expr


bounds = st.one_of(st.integers(-60, 60), exprs.map(_bound))


@settings(max_examples=examples(200), deadline=None)
@given(st.builds(ast.VarDecl, st.sampled_from(ast.Owner), st.lists(
    st.builds(ast.Declarator, names, st.lists(st.builds(ast.Dim, bounds, bounds), max_size=2)
              .map(tuple)), min_size=1, max_size=2).map(tuple),
    st.none() | st.builds(ast.IntType, bounds, bounds)))
def test_declarations_with_any_bounds_round_trip(decl: ast.VarDecl) -> None:
    spec = ast.Spec(None, (decl,))
    text = print_spec(spec)
    assert parse_text(text) == spec, text


A3 = "sys a[1..3]\n"

# (name, spec text, line, column, the whole message)
ERRORS: list[tuple[str, str, int, int, str]] = [
    ("variable", "sys x : 0..3\nenv r[1..x]\n", 2, 10, "'x' is a variable, not a constant"),
    ("variable declared below", "env r[1..x]\nsys x : 0..3\n", 1, 10,
     "'x' is a variable, not a constant"),
    ("variable in an integer type", "sys x : 0..3\nsys y : 0..x + 1\n", 2, 12,
     "'x' is a variable, not a constant"),
    ("the array itself", "sys r[1..r]\n", 1, 10, "'r' is a variable, not a constant"),
    ("boolean define", "define B := true\nenv r[1..B]\n", 2, 10,
     "define 'B' is not a constant integer: it is a boolean"),
    ("boolean define in a sum", "define B := 1 = 1\nsys x : 0..B + 1\n", 2, 12,
     "define 'B' is not a constant integer: it is a boolean"),
    ("define with a boolean inside", "define N := 1 + (1 = 1)\nenv r[1..N]\n", 2, 10,
     "define 'N' is not a constant integer: it contains a boolean"),
    ("define of a variable", "sys x : 0..3\ndefine N := x + 1\nenv r[1..N]\n", 3, 10,
     "define 'N' is not a constant integer: it reads variable 'x'"),
    ("define of a define of a variable",
     "sys x : 0..3\ndefine M := x\ndefine N := M + 1\nenv r[N..4]\n", 4, 7,
     "define 'N' is not a constant integer: it reads variable 'x' (in the definition of 'M')"),
    ("undefined name", "env r[1..N]\n", 1, 10, "undeclared name 'N'"),
    ("undefined name, close to a define", "define size := 3\nsys x : 0..sise\n", 2, 12,
     "undeclared name 'sise' (did you mean 'size'?)"),
    ("define of an undefined name", "define N := Q\nenv r[1..N]\n", 2, 10,
     "define 'N' is not a constant integer: it reads undeclared name 'Q'"),
    ("define used before its definition", "env r[1..N]\ndefine N := 3\n", 1, 10,
     "define 'N' is used before its definition on line 2"),
    ("define used before its definition in a type", "sys x : N..4\ndefine N := 3\n", 1, 9,
     "define 'N' is used before its definition on line 2"),
    ("define that reads a define below the declaration",
     "define N := M + 1\nenv r[1..N]\ndefine M := 2\n", 2, 10,
     "define 'N' is not a constant integer: it reads define 'M', defined below the "
     "declaration on line 3"),
    ("boolean literal", "env r[1..true]\n", 1, 10,
     "expected a constant integer, found a boolean"),
    ("comparison", "sys x : 0..(1 < 2)\n", 1, 13, "expected a constant integer, found a boolean"),
    ("next", "define N := 3\nenv r[1..N']\n", 2, 10,
     "expected a constant integer, found a next value"),
    ("array element", A3 + "env r[1..a[1]]\n", 2, 10,
     "expected a constant integer, found an array element"),
    ("tuple", "env r[1..(1, 2)]\n", 1, 10, "expected a constant integer, found a tuple"),
    ("define cycle", "define N := N + 1\nenv r[1..N]\n", 1, 1, "define cycle: N -> N"),
    ("empty range after evaluation", "define N := 3\nsys x : N..1\n", 2, 9, "empty range 3..1"),
    ("empty dimension after evaluation", "define N := 0\nsys a[1..N]\n", 2, 6,
     "empty array dimension 1..0"),
]


@pytest.mark.parametrize(("text", "line", "col", "message"),
                         [e[1:] for e in ERRORS], ids=[e[0] for e in ERRORS])
def test_a_bound_that_is_not_a_constant_integer_is_a_located_error(
        text: str, line: int, col: int, message: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_spec(text, "spec.gr1")
    error = info.value
    assert isinstance(error, MtdraError)
    assert error.message == message
    assert error.span is not None and (error.span.line, error.span.col) == (line, col), str(error)
    head, source_line, caret, *rest = str(error).split("\n")
    assert head == f"spec.gr1:{line}:{col}: error: {message}"
    assert source_line == "    " + text.split("\n")[line - 1]
    assert caret.startswith("    " + " " * (col - 1) + "^")
    assert set(caret.strip()) == {"^"}
    if message.startswith(("define cycle", "empty")):
        assert rest == []
    else:
        assert rest == [f"hint: {BOUND_RULE}"]


def test_the_caret_underlines_the_whole_bound_name() -> None:
    with pytest.raises(SpecError) as info:
        parse_spec("define size := 3\nsys x : 0..sise\n", "s.gr1")
    assert str(info.value).split("\n")[2] == "    " + " " * 11 + "^" * len("sise")
