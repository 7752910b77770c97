"""The move search with shared residuals (``mtdra.verify.moves``) lists exactly the valuations
that every formula allows, in enumeration order, however many states share its tables."""

from __future__ import annotations

import pytest
from gen import gr1_specs
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.spec import parse_spec
from mtdra.spec.ast import Binary, BinOp, BoolConst, Name, Next
from mtdra.verify.evaluate import EvaluationError, holds
from mtdra.verify.moves import MoveSearch
from mtdra.verify.valuations import all_valuations


@settings(max_examples=examples(300), deadline=None)
@given(st.data())
def test_the_moves_equal_filtering_every_valuation(data: st.DataObject) -> None:
    spec = data.draw(gr1_specs(), label="spec")
    everything = all_valuations(spec.variables)
    currents = data.draw(st.lists(st.sampled_from(everything), min_size=1, max_size=4),
                         label="currents")
    for variables, formulas in ((spec.env_vars, spec.env_safety),
                                (spec.variables, spec.sys_safety + spec.sys_liveness)):
        search = MoveSearch(variables, formulas)  # one table for all the states
        for current in currents:
            expected = [m for m in all_valuations(variables)
                        if all(holds(f, current, m) for f in formulas)]
            assert search.moves(current) == expected


def test_one_hot_constraints_over_many_variables() -> None:
    names = [f"d{k}" for k in range(40)]
    one_hot = " | ".join(
        f"({n}' & " + " & ".join(f"!{m}'" for m in names if m != n) + ")" for n in names)
    spec = parse_spec(f"spec hot\nenv {', '.join(names)} : bool\n"
                      f"assume G ({one_hot})\nassume G (d0 -> !d0')\n")
    search = MoveSearch(spec.env_vars, spec.env_safety)
    for k in range(3):
        moves = search.moves({n: n == f"d{k}" for n in names})
        # False comes first, so the move with the last variable true is listed first.
        assert [next(n for n in names if m[n]) for m in moves] == [
            n for n in reversed(names) if not (k == 0 and n == "d0")]


def test_integers_and_arithmetic() -> None:
    spec = parse_spec("spec levels\nenv x : 0..9\nenv b : bool\nsys y : 0..9\n"
                      "assume G (x' + 1 = y | x' > y + 7)\nassume G (b' <-> x' != 3)\n")
    search = MoveSearch(spec.env_vars, spec.env_safety)
    for y in range(10):
        moves = search.moves({"x": 0, "b": False, "y": y})
        expected = [(x, x != 3) for x in range(10) if x + 1 == y or x > y + 7]
        assert [(m["x"], m["b"]) for m in moves] == expected


def test_a_mistyped_operand_is_refused_whatever_the_values() -> None:
    spec = parse_spec("spec typed\nenv n : 0..3\n")
    formula = Binary(BinOp.AND, BoolConst(False), Next(Name("n")))
    with pytest.raises(EvaluationError, match="expected a truth value"):
        MoveSearch(spec.env_vars, [formula]).moves({"n": 0})


def test_missing_names_are_refused() -> None:
    spec = parse_spec("spec typed\nenv p : bool\n")
    with pytest.raises(EvaluationError, match="current valuation has no value for 'q'"):
        MoveSearch(spec.env_vars, [Binary(BinOp.OR, Name("q"), Next(Name("p")))]).moves({})
    with pytest.raises(EvaluationError, match="next valuation has no value for 'q'"):
        MoveSearch(spec.env_vars, [Next(Name("q"))])
