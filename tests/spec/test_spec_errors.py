"""Malformed specifications: each is rejected with the exact position and a clear message.

Every row is (spec text, line, column, fragment of the message). The rendered error must read
``spec.gr1:LINE:COL: error: ...`` followed by the offending source line and a caret under the
reported column, the way compilers print it.
"""

from __future__ import annotations

import pytest

from mtdra.errors import MtdraError
from mtdra.spec import SpecError, parse_spec

A3 = "sys a[1..3]\n"
A33 = "sys a[1..3][1..3]\n"

CASES: list[tuple[str, str, int, int, str]] = [
    # -- syntax ---------------------------------------------------------------------------------
    ("end of input", "sys x\nguarantee x &\n", 2, 14, "unexpected end of input"),
    ("end of input, no newline", "sys x\nguarantee", 2, 10, "unexpected end of input"),
    ("end of input before a comment", "sys x\nguarantee G (x\n\n# done\n", 2, 15,
     "unexpected end of input"),
    ("unexpected character", "sys x\nguarantee x $ x\n", 2, 13, "unexpected character '$'"),
    ("unexpected token", "sys x\nguarantee x & & x\n", 2, 15, "unexpected '&'"),
    ("unexpected name", "sys x\nguarantee x x\n", 2, 13, "unexpected name 'x'"),
    ("unclosed paren", "sys x\nguarantee (x & x\nsys y\n", 3, 1, "unexpected 'sys'"),
    ("chained comparison", "sys x : 0..3\nguarantee 0 < x < 3\n", 2, 17, "unexpected '<'"),
    ("keyword as a name", "env forall : bool\n", 1, 5, "unexpected 'forall'"),
    ("quantifier as an operand", "sys x\nguarantee x & exists i in 1..2: x\n", 2, 15,
     "unexpected 'exists'"),
    ("bad dimension", "sys x[1..2 : bool\n", 1, 12, "unexpected ':'"),
    ("two spec names", "spec a\nsys x\nspec b\n", 3, 1, "only one 'spec NAME'"),
    # -- names ----------------------------------------------------------------------------------
    ("did you mean", "sys request\nguarantee G reqest\n", 2, 13,
     "undeclared name 'reqest' (did you mean 'request'?)"),
    ("did you mean an array", "sys cells[1..2]\nguarantee G cell[1]\n", 2, 13,
     "undeclared name 'cell' (did you mean 'cells'?)"),
    ("undeclared in a define", "sys x\ndefine d := x & y\nguarantee d\n", 2, 17,
     "undeclared name 'y'"),
    ("duplicate variable", "env x\nsys x : 0..3\n", 2, 5,
     "'x' is declared twice (first declared on line 1)"),
    ("duplicate in one declaration", "sys p, q, p\n", 1, 11, "'p' is declared twice"),
    ("define named like a variable", "sys x\ndefine x := true\n", 2, 1, "'x' is declared twice"),
    ("index hides a variable", "sys i\nguarantee forall i in 1..2: i\n", 2, 18,
     "quantified index 'i' hides a declared name"),
    # -- domains and ownership ------------------------------------------------------------------
    ("literal outside the domain", "sys x : 0..3\nguarantee x = 4\n", 2, 15,
     "4 is outside the domain 0..3 of 'x'"),
    ("negative literal outside the domain", "sys x : 0..3\nguarantee G x' != -1\n", 2, 19,
     "-1 is outside the domain 0..3 of 'x'"),
    ("literal outside an element's domain", "sys p[1..2] : 1..5\nguarantee 0 = p[2]\n", 2, 11,
     "0 is outside the domain 1..5 of 'p[2]'"),
    ("assumption constrains a sys next value", "env e\nsys s\nassume G (e' -> s')\n", 3, 17,
     "an assumption may not constrain the next value of system variable 's'"),
    ("init assumption reads sys", "env e\nsys s\nassume e | s\n", 3, 12,
     "an init assumption may read environment variables only, not system variable 's'"),
    # -- next -----------------------------------------------------------------------------------
    ("next in init", "sys x\nguarantee x'\n", 2, 11, "next is not allowed in an init formula"),
    ("X in init", "sys x\nguarantee !X x\n", 2, 12, "next is not allowed in an init formula"),
    ("nested next", "sys x\nguarantee G x''\n", 2, 13, "next may not be nested"),
    ("nested next spellings", "sys x\nguarantee G X next(x)\n", 2, 15, "next may not be nested"),
    # -- types ----------------------------------------------------------------------------------
    ("boolean against integer", "sys x : 0..3\nsys b\nguarantee x = b\n", 3, 11,
     "cannot compare an integer with a boolean"),
    ("'<' on booleans", "sys b\nguarantee G b < b'\n", 2, 13,
     "'<' compares integers, not booleans"),
    ("arithmetic on a boolean", "sys b\nsys x : 0..3\nguarantee x + b = 1\n", 3, 15,
     "expected an integer, found a boolean"),
    ("integer as a formula", "sys x : 0..3\nguarantee G F x\n", 2, 15,
     "expected a boolean, found an integer"),
    ("negated integer", "sys x : 0..3\nguarantee !x\n", 2, 12,
     "expected a boolean, found an integer"),
    ("integer under &", "sys b\nguarantee b & 1\n", 2, 15, "expected a boolean, found an integer"),
    # -- defines --------------------------------------------------------------------------------
    ("define cycle", "sys x\ndefine p := q & x\ndefine q := !p\nguarantee p\n", 2, 1,
     "define cycle: p -> q -> p"),
    ("define refers to itself", "define p := p\n", 1, 1, "define cycle: p -> p"),
    # -- arrays, tuples, constants --------------------------------------------------------------
    ("index out of range", A3 + "guarantee forall i in 1..4: a[i]\n", 2, 31,
     "index 4 out of range 1..3 of 'a' (with i = 4)"),
    ("literal index out of range", A3 + "guarantee G a[0]'\n", 2, 15,
     "index 0 out of range 1..3 of 'a'"),
    ("wrong number of indices", A33 + "guarantee a[1]\n", 2, 11,
     "array 'a' has 2 dimensions, not 1"),
    ("array without index", A3 + "guarantee a\n", 2, 11, "array 'a' needs 1 index"),
    ("indexing a scalar", "sys x\nguarantee x[1]\n", 2, 11, "'x' is not an array"),
    ("indexing with an index", "guarantee forall i in 1..2: i[1]\n", 1, 29, "'i' is not an array"),
    ("tuple length mismatch", "sys x : 0..3\nsys y : 0..3\nguarantee (x, y) = (1, 2, 3)\n",
     3, 11, "cannot compare a 2-tuple with a 3-tuple"),
    ("tuple length mismatch in a guard",
     A33 + "guarantee forall i in 1..3, j in 1..3 if (i, j) != (1, 2, 3): a[i][j]\n", 2, 42,
     "tuples are compared with = or != and must have the same length"),
    ("tuple ordered", "sys x\nguarantee (x, x) < (x, x)\n", 2, 11,
     "tuples are compared with = or !=, not <"),
    ("tuple against a scalar", "sys x : 0..3\nguarantee (x, x) = 1\n", 2, 11,
     "a tuple can only be compared with another tuple"),
    ("lone tuple", "sys x\nguarantee (x, x)\n", 2, 11,
     "a tuple may only appear on either side of = or !="),
    ("non-constant index", A3 + "sys k : 1..3\nguarantee a[k]\n", 3, 13,
     "expected a constant integer here"),
    ("non-constant range", "sys k : 1..3\nguarantee forall i in 1..k: true\n", 2, 26,
     "expected a constant integer here"),
    ("guard reads a variable", A3 + "sys b\nguarantee forall i in 1..3 if b: a[i]\n", 3, 31,
     "guard must be decidable at compile time"),
    ("bound reads a variable", "sys k : 1..3\nsys a[1..k]\n", 2, 10,
     "'k' is a variable, not a constant"),
    ("bound uses a define before its definition", "sys x : 0..n\ndefine n := 3\n", 1, 12,
     "define 'n' is used before its definition on line 2"),
    # -- GR(1) shape ----------------------------------------------------------------------------
    ("F G p", "sys p\nguarantee F G p\n", 2, 11, "this formula is not GR(1)"),
    ("G (a U b)", "sys a, b\nguarantee G (a U b)\n", 2, 14, "temporal operator 'U' not allowed"),
    ("p U q", "sys p, q\nguarantee p U q\n", 2, 11, "temporal operator 'U' not allowed"),
    ("G (a -> F b)", "sys a, b\nguarantee G (a -> F b)\n", 2, 19,
     "temporal operator 'F' not allowed"),
    ("G F G p", "sys p\nguarantee G F G p\n", 2, 15, "temporal operator 'G' not allowed"),
    ("F in an assumption", "env p\nassume F p\n", 2, 8,
     "nested reachability is allowed in guarantees only"),
    ("temporal inside init", "sys a, b\nguarantee a & (b | G a)\n", 2, 20,
     "temporal operator 'G' not allowed"),
    ("temporal under negation", "sys a\nguarantee !G a\n", 2, 12,
     "temporal operator 'G' not allowed"),
    ("next in a reachability target", "sys p\nguarantee F (p & p')\n", 2, 18,
     "next is not allowed in a reachability target"),
    ("two chains in one F", "sys p, q\nguarantee F (p & F p & F q)\n", 2, 11,
     "this formula is not GR(1)"),
    # -- empty ranges ---------------------------------------------------------------------------
    ("empty domain", "sys x : 3..1\n", 1, 9, "empty range 3..1"),
    ("empty array dimension", "sys a[2..1]\n", 1, 6, "empty array dimension 2..1"),
]


@pytest.mark.parametrize(("text", "line", "col", "fragment"),
                         [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_spec(text: str, line: int, col: int, fragment: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_spec(text, "spec.gr1")
    error = info.value
    assert isinstance(error, MtdraError) and isinstance(error, ValueError)
    assert error.span is not None
    assert (error.span.line, error.span.col) == (line, col), str(error)
    assert fragment in error.message
    rendered = str(error)
    head, source_line, caret, *_ = rendered.split("\n")
    assert head.startswith(f"spec.gr1:{line}:{col}: error: ")
    assert source_line == "    " + text.split("\n")[line - 1]
    assert caret.startswith("    " + " " * (col - 1) + "^")
    assert set(caret.strip()) == {"^"}


def test_there_are_enough_cases() -> None:
    assert len(CASES) >= 30


def test_caret_underlines_the_whole_token() -> None:
    with pytest.raises(SpecError) as info:
        parse_spec("sys request\nguarantee G reqest\n", "s.gr1")
    assert str(info.value).split("\n")[2] == "    " + " " * 12 + "^" * len("reqest")


def test_undeclared_without_a_close_name_has_no_suggestion() -> None:
    with pytest.raises(SpecError) as info:
        parse_spec("sys x\nguarantee G zzzqqq\n")
    assert info.value.message == "undeclared name 'zzzqqq'"


def test_errors_without_a_file_name_say_input() -> None:
    with pytest.raises(SpecError) as info:
        parse_spec("sys x\nguarantee y\n")
    assert str(info.value).startswith("<input>:2:11: error: undeclared name 'y'")


def test_hints_are_rendered() -> None:
    with pytest.raises(SpecError) as info:
        parse_spec("sys a[1..3]\nguarantee forall i in 1..4: a[i]\n", "s.gr1")
    assert str(info.value).endswith("hint: exclude it with a guard: forall i in ... if ...: ...")
    with pytest.raises(SpecError) as info:
        parse_spec("sys x\nguarantee x &\n", "s.gr1")
    assert "hint: expected " in str(info.value)


# The guarded twins of error cases above are fine.
@pytest.mark.parametrize("text", [
    A3 + "guarantee forall i in 1..4 if i <= 3: a[i]\n",
    A3 + "guarantee forall i in 0..4 if i != 0 & i != 4: a[i]\n",
    A3 + "guarantee G (exists i in 1..4 if !(i = 4): a[i]')\n",
    A33 + "guarantee forall i in 1..3, j in 1..3 if (i, j) != (1, 2): a[i][j]\n",
    A3 + "guarantee forall i in 1..3: (exists k in i - 1..i + 1 if k >= 1 & k <= 3: a[k])\n",
    "env e\nsys s\nassume G (s -> e')\n",             # an assumption may read sys now
    "env e\nsys s\nassume G F (s' -> e)\n",           # liveness assumptions read anything
    "env e\nsys s\nguarantee s & e & G (e' -> s')\n",  # guarantees read anything
    "sys x : 0..3\nguarantee x + 1 = 4\n",           # only literals are range-checked
    "sys b\nguarantee G (b = b')\n",                 # = on booleans is <->
])
def test_guarded_and_allowed_forms_pass(text: str) -> None:
    parse_spec(text)
