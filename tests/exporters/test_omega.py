"""Verdicts of our solver against omega's GR(1) solver (optional peer, ``pip install omega``).

omega is an independent implementation of the same fixpoint on dd. Its goals must be state
predicates, so the random specs here have liveness formulas without next. omega's defaults
(Moore, ``plus_one``, ``\\E \\A``) differ from ours; the test sets them to the game we solve:
Mealy or Moore, no ``plus_one``, initial condition ``\\A \\E``. The translation is the one the
benchmark runner gives omega (``bench.omega_peer``), so this test also checks that one.
"""

from __future__ import annotations

from typing import assert_never

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from profiles import examples

from bench import omega_peer
from mtdra.gr1 import SolverOptions
from mtdra.gr1.solver import solve
from mtdra.spec import ast
from mtdra.spec.gr1spec import GR1Part, GR1Spec, Kind, Semantics

pytest.importorskip("omega.games.gr1", reason="omega is not installed")

def _drop_next(e: ast.Expr) -> ast.Expr:
    match e:
        case ast.Next(arg=arg):
            return _drop_next(arg)
        case ast.Not(arg=arg):
            return ast.Not(_drop_next(arg))
        case ast.Binary(op=op, left=left, right=right):
            return ast.Binary(op, _drop_next(left), _drop_next(right))
        case ast.Compare(op=op, left=left, right=right):
            return ast.Compare(op, _drop_next(left), _drop_next(right))
        case ast.Arith(op=op, left=left, right=right):
            return ast.Arith(op, _drop_next(left), _drop_next(right))
        case ast.BoolConst() | ast.IntConst() | ast.Name():
            return e
        case ast.Index() | ast.Temporal() | ast.Until() | ast.Tuple() | ast.Quantifier():
            raise AssertionError("not a core formula")
        case _:
            assert_never(e)


def state_liveness(spec: GR1Spec) -> GR1Spec:
    parts = tuple(
        GR1Part(p.side, p.kind, p.name, _drop_next(p.formula)) if p.kind is Kind.LIVENESS else p
        for p in spec.parts)
    return GR1Spec(spec.name, spec.variables, parts)


def omega_realizable(spec: GR1Spec, semantics: Semantics) -> bool:
    """omega's verdict, through the translation the benchmark peer uses."""
    realizable, _ = omega_peer.solve(omega_peer.translate(spec, semantics.value),
                                     synthesis=False)
    return realizable


@pytest.mark.parametrize("semantics", [Semantics.MEALY, Semantics.MOORE])
@settings(max_examples=examples(150), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=gr1_specs(moore=True))
def test_same_verdict_as_omega(semantics: Semantics, data: GR1Spec) -> None:
    spec = state_liveness(data)
    ours = solve(spec, SolverOptions(semantics=semantics)).realizable
    assert ours == omega_realizable(spec, semantics)
