"""Verdicts of our solver against omega's GR(1) solver (optional peer, ``pip install omega``).

omega is an independent implementation of the same fixpoint on dd. Its goals must be state
predicates, so the random specs here have liveness formulas without next. omega's defaults
(Moore, ``plus_one``, ``\\E \\A``) differ from ours; the test sets them to the game we solve:
Mealy or Moore, no ``plus_one``, initial condition ``\\A \\E``.
"""

from __future__ import annotations

from typing import assert_never

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings

from mtdra.gr1.solver import solve
from mtdra.spec import ast
from mtdra.spec.gr1spec import GR1Part, GR1Spec, Kind, Semantics

omega_gr1 = pytest.importorskip("omega.games.gr1", reason="omega is not installed")
omega_temporal = pytest.importorskip("omega.symbolic.temporal",
                                     reason="omega is not installed")

_BINOPS = {ast.BinOp.AND: r"/\\", ast.BinOp.OR: r"\\/", ast.BinOp.IMPLIES: "=>",
           ast.BinOp.IFF: "<=>"}


def _is_bool(spec: GR1Spec, e: ast.Expr) -> bool:
    match e:
        case ast.IntConst() | ast.Arith():
            return False
        case ast.Name(name=name):
            return spec.variable(name).is_bool
        case ast.Next(arg=arg):
            return _is_bool(spec, arg)
        case _:
            return True


def to_omega(spec: GR1Spec, e: ast.Expr, primed: bool = False) -> str:
    """Our core formula in omega's TLA+-like syntax, with next pushed onto the variables."""
    match e:
        case ast.BoolConst(value=value):
            return "TRUE" if value else "FALSE"
        case ast.IntConst(value=value):
            return str(value)
        case ast.Name(name=name):
            return name + ("'" if primed else "")
        case ast.Next(arg=arg):
            return to_omega(spec, arg, True)
        case ast.Not(arg=arg):
            return f"~ ({to_omega(spec, arg, primed)})"
        case ast.Binary(op=op, left=left, right=right):
            op_text = _BINOPS[op].replace("\\\\", "\\")
            return f"({to_omega(spec, left, primed)}) {op_text} ({to_omega(spec, right, primed)})"
        case ast.Compare(op=op, left=left, right=right):
            lhs, rhs = to_omega(spec, left, primed), to_omega(spec, right, primed)
            if _is_bool(spec, left):
                iff = f"(({lhs}) <=> ({rhs}))"
                return iff if op is ast.CmpOp.EQ else f"~ {iff}"
            op_text = "#" if op is ast.CmpOp.NE else op.value
            return f"(({lhs}) {op_text} ({rhs}))"
        case ast.Arith(op=op, left=left, right=right):
            lhs, rhs = to_omega(spec, left, primed), to_omega(spec, right, primed)
            return f"(({lhs}) {op.value} ({rhs}))"
        case _:
            raise AssertionError(f"not a core formula: {e!r}")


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
    aut = omega_temporal.Automaton()
    aut.declare_variables(**{
        v.name: "bool" if v.is_bool else (v.lo, v.hi) for v in spec.variables})
    aut.varlist["env"] = [v.name for v in spec.env_vars]
    aut.varlist["sys"] = [v.name for v in spec.sys_vars]

    def conj(formulas: list[str]) -> str:
        return r" /\ ".join(f"({f})" for f in formulas) if formulas else "TRUE"

    def domains(owner_vars: tuple[ast.Expr, ...] | tuple[object, ...], primed: bool) -> list[str]:
        out = []
        for v in owner_vars:
            assert hasattr(v, "is_bool")
            if not v.is_bool:
                name = v.name + ("'" if primed else "")
                out.append(rf"({name} >= {v.lo}) /\ ({name} <= {v.hi})")
        return out

    aut.init["env"] = conj([to_omega(spec, f) for f in spec.env_init]
                           + domains(spec.env_vars, False))
    aut.init["sys"] = conj([to_omega(spec, f) for f in spec.sys_init]
                           + domains(spec.sys_vars, False))
    aut.action["env"] = conj([to_omega(spec, f) for f in spec.env_safety]
                             + domains(spec.env_vars, True))
    aut.action["sys"] = conj([to_omega(spec, f) for f in spec.sys_safety]
                             + domains(spec.sys_vars, True))
    goals = [to_omega(spec, f) for f in spec.sys_liveness] or ["TRUE"]
    holds = [f"~ ({to_omega(spec, f)})" for f in spec.env_liveness] or ["FALSE"]
    aut.win["[]<>"] = [aut.add_expr(g) for g in goals]
    aut.win["<>[]"] = [aut.add_expr(h) for h in holds]
    aut.moore = semantics is Semantics.MOORE
    aut.plus_one = False
    aut.qinit = r"\A \E"
    aut.build()
    z, _, _ = omega_gr1.solve_streett_game(aut)
    return bool(omega_gr1.is_realizable(z, aut))


@pytest.mark.parametrize("semantics", [Semantics.MEALY, Semantics.MOORE])
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=gr1_specs(moore=True))
def test_same_verdict_as_omega(semantics: Semantics, data: GR1Spec) -> None:
    spec = state_liveness(data)
    ours = solve(spec, semantics=semantics).realizable
    assert ours == omega_realizable(spec, semantics)
