"""Quantifiers whose guards are solved (``mtdra.spec.guards``) against two references.

On random nested quantifiers over a 3 x 3 array, with guards of the solved forms (equalities,
exclusions), of other forms, and mixtures, and bodies that may index out of range:

* the expanded formula means what the surface formula means, by a direct evaluation of the
  surface syntax on every valuation of a sample;
* the outcome (the same values, or the same error at the same place) is the one of the
  binding-by-binding expansion, forced by switching the grid off.
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.errors import SpecError
from mtdra.spec import ast, parse_spec, parse_text
from mtdra.spec.expand import Expander
from mtdra.verify.evaluate import evaluate  # an evaluator of core formulas that mtdra does not use

CELLS = [f"a[{i}][{j}]" for i in range(1, 4) for j in range(1, 4)]
VALUATIONS = [dict.fromkeys(CELLS, False), dict.fromkeys(CELLS, True)] + [
    {c: rng.random() < 0.5 for c in CELLS} for rng in [random.Random(seed) for seed in range(30)]]

terms = st.sampled_from(["1", "2", "3", "4", "i", "j", "i - 1", "i + 1", "j + 1", "k"])


def _equality(draw: Any) -> str:
    kind = draw(st.sampled_from(["pair", "swapped", "single", "reversed"]))
    t1, t2 = draw(terms), draw(terms)
    op = draw(st.sampled_from(["=", "!="]))
    if kind == "pair":
        return f"(k, l) {op} ({t1}, {t2})"
    if kind == "swapped":
        return f"(l, k) {op} ({t1}, {t2})"
    if kind == "reversed":
        return f"({t1}, {t2}) {op} (k, l)"
    return f"k {op} {t1}"


@st.composite
def guards(draw: Any, depth: int = 0) -> str:
    choice = draw(st.integers(0, 5 if depth < 2 else 1))
    if choice == 0:
        return _equality(draw)
    if choice == 1:
        return draw(st.sampled_from(["k < l", "k = 1", "l != j", "true"]))
    if choice == 2:
        return f"!({draw(guards(depth + 1))})"
    op = draw(st.sampled_from(["|", "&", "|", "&", "->"]))
    return f"({draw(guards(depth + 1))}) {op} ({draw(guards(depth + 1))})"


@st.composite
def formulas(draw: Any) -> str:
    outer = draw(st.sampled_from(["forall", "exists"]))
    inner = draw(st.sampled_from(["forall", "exists"]))
    lo_k, hi_k = draw(st.sampled_from(["1", "2", "i"])), draw(st.sampled_from(["3", "2", "i", "0"]))
    lo_l = draw(st.sampled_from(["1", "k", "j"]))
    guard = draw(st.one_of(st.none(), guards()))
    body = draw(st.sampled_from(["a[k][l]", "a[k][l] & a[i][j]", "!a[k][l] | a[i][j]",
                                 "a[k + 1][l]", "a[i][j]"]))
    where = "" if guard is None else f" if {guard}"
    return (f"{outer} i in 1..3, j in 1..3: a[i][j] -> ({inner} k in {lo_k}..{hi_k}, "
            f"l in {lo_l}..3{where}: {body})")


def _spec_text(formula: str) -> str:
    return f"spec s\nsys a[1..3][1..3]\nguarantee {formula}\n"


def _surface(e: ast.Expr, env: Mapping[str, int], val: Mapping[str, bool]) -> Any:
    """The value of a surface expression, evaluated directly (the reference)."""
    match e:
        case ast.BoolConst(value=v) | ast.IntConst(value=v):
            return v
        case ast.Name(name=name):
            return env[name] if name in env else val[name]
        case ast.Index(base=base, indices=indices):
            return val[base.name + "".join(f"[{_surface(i, env, val)}]" for i in indices)]
        case ast.Not(arg=arg):
            return not _surface(arg, env, val)
        case ast.Arith(op=op, left=left, right=right):
            a, b = _surface(left, env, val), _surface(right, env, val)
            return a + b if op is ast.ArithOp.ADD else a - b
        case ast.Tuple(items=items):
            return tuple(_surface(x, env, val) for x in items)
        case ast.Compare(op=op, left=left, right=right):
            a, b = _surface(left, env, val), _surface(right, env, val)
            return {"=": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b,
                    ">=": a >= b}[op.value]
        case ast.Binary(op=op, left=left, right=right):
            a, b = _surface(left, env, val), _surface(right, env, val)
            return {"&": a and b, "|": a or b, "->": (not a) or b, "<->": a == b}[op.value]
        case ast.Quantifier(kind=kind, binders=binders, guard=guard, body=body):
            values = [_surface(body, b, val) for b in _bindings(binders, env, val)
                      if guard is None or _surface(guard, b, val)]
            return all(values) if kind is ast.QuantKind.FORALL else any(values)
    raise AssertionError(f"unexpected node {e!r}")


def _bindings(binders: tuple[ast.Binder, ...], env: Mapping[str, int],
              val: Mapping[str, bool]) -> list[dict[str, int]]:
    results = [dict(env)]
    for b in binders:
        results = [{**r, b.name: v} for r in results
                   for v in range(_surface(b.lo, r, val), _surface(b.hi, r, val) + 1)]
    return results


def _outcome(text: str) -> tuple[Any, ...]:
    try:
        spec = parse_spec(text)
    except SpecError as error:
        return ("error", str(error))
    (part,) = spec.parts
    return ("values", tuple(evaluate(part.formula, val, {}) for val in VALUATIONS))


@settings(max_examples=examples(300), deadline=None)
@given(formula=formulas())
def test_solved_guards_mean_what_the_surface_formula_means(formula: str) -> None:
    text = _spec_text(formula)
    outcome = _outcome(text)
    if outcome[0] == "error":
        return  # compared with the binding-by-binding expansion below
    surface = parse_text(text).statements[-1].formula  # type: ignore[union-attr]
    assert outcome[1] == tuple(_surface(surface, {}, val) for val in VALUATIONS)


@settings(max_examples=examples(300), deadline=None)
@given(formula=formulas())
def test_solved_guards_give_the_outcome_of_the_binding_by_binding_expansion(
        formula: str) -> None:
    text = _spec_text(formula)
    solved = _outcome(text)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Expander, "grid", lambda self, binders, env: None)
        tried = _outcome(text)
    assert solved == tried
