"""Export a ``GR1Spec`` to TLSF (SYNTCOMP's Temporal Logic Synthesis Format, basic fragment).

TLSF signals are Boolean, so an integer ``x : lo..hi`` becomes the bits ``x_0, x_1, …`` of
``x - lo`` (least significant first), and a comparison is written as the disjunction, over
the joint values of the variables it reads, of the value patterns that satisfy it (at most
``MAX_CASES`` cases per comparison, else ``ExportError``). Domains are stated like the other
parts: inputs in INITIALLY and REQUIRE, outputs in PRESET and ASSERT.

Sections: INITIALLY (θe), PRESET (θs), REQUIRE (ρe), ASSERT (ρs), ASSUMPTIONS (``G F Je``),
GUARANTEES (``G F Js``); next values are ``X``. Note that TLSF reads these sections in the
*strict* way (the system must keep its safety until the environment breaks its own), which
differs from the Slugs reading used by our solver on some specs.
"""

from __future__ import annotations

import itertools

from mtdra.exporters.common import ExportError, is_int_term, linear_form, push_next, subtract
from mtdra.spec.ast import (
    Arith,
    Binary,
    BinOp,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    IntConst,
    Name,
    Next,
    Not,
)
from mtdra.spec.gr1spec import GR1Spec, Variable

MAX_CASES = 4096
BINOP_SYMBOLS = {BinOp.IFF: "<->", BinOp.IMPLIES: "->", BinOp.OR: "||", BinOp.AND: "&&"}
_HOLDS = {CmpOp.EQ: lambda d: d == 0, CmpOp.NE: lambda d: d != 0, CmpOp.LT: lambda d: d < 0,
          CmpOp.LE: lambda d: d <= 0, CmpOp.GT: lambda d: d > 0, CmpOp.GE: lambda d: d >= 0}


def tlsf_name(name: str) -> str:
    return name.replace("][", "_").replace("[", "_").replace("]", "").replace("-", "m")


def signals(variable: Variable) -> list[str]:
    base = tlsf_name(variable.name)
    return [base] if variable.is_bool else [f"{base}_{k}" for k in range(variable.bits)]


def _pattern(variable: Variable, value: int, primed: bool) -> str:
    words = []
    for k, bit in enumerate(signals(variable)):
        atom = f"X {bit}" if primed else bit
        words.append(atom if ((value - variable.lo) >> k) & 1 else f"!{atom}")
    return "(" + " && ".join(words) + ")"


def _domain(variable: Variable, primed: bool) -> str | None:
    if variable.is_bool or variable.size == 2 ** variable.bits:
        return None
    return "(" + " || ".join(_pattern(variable, v, primed) for v in variable.values()) + ")"


def render(expr: Expr, spec: GR1Spec) -> str:
    return _render(push_next(expr), spec)


def _render(expr: Expr, spec: GR1Spec) -> str:
    match expr:
        case BoolConst(value=value):
            return "true" if value else "false"
        case Name(name=name):
            return tlsf_name(name)
        case Next(arg=Name(name=name)):
            return f"X {tlsf_name(name)}"
        case Not(arg=arg):
            return f"!({_render(arg, spec)})"
        case Binary(op=op, left=left, right=right):
            return f"({_render(left, spec)} {BINOP_SYMBOLS[op]} {_render(right, spec)})"
        case Compare(op=op, left=left, right=right):
            if is_int_term(left, spec):
                return _comparison(op, left, right, spec)
            a, b = _render(left, spec), _render(right, spec)
            if op is CmpOp.EQ:
                return f"({a} <-> {b})"
            if op is CmpOp.NE:
                return f"!({a} <-> {b})"
            raise ExportError(f"ordering comparison {op.value!r} between two formulas")
        case IntConst() | Arith():
            raise ExportError("an integer term where a formula is expected")
        case _:
            raise ExportError(f"not a core formula node: {type(expr).__name__}")


def _comparison(op: CmpOp, left: Expr, right: Expr, spec: GR1Spec) -> str:
    difference = subtract(linear_form(left), linear_form(right))
    atoms = [atom for atom, _ in difference.coefficients]
    variables = [spec.variable(name) for name, _ in atoms]
    cases = 1
    for v in variables:
        cases *= v.size
    if cases > MAX_CASES:
        raise ExportError(f"a comparison over {cases} value combinations is too large for TLSF")
    holding = []
    for values in itertools.product(*(v.values() for v in variables)):
        total = difference.constant + sum(
            c * x for (_, c), x in zip(difference.coefficients, values, strict=True))
        if _HOLDS[op](total):
            holding.append(" && ".join(_pattern(v, x, primed) for v, x, (_, primed)
                                       in zip(variables, values, atoms, strict=True)) or "true")
    return "(" + " || ".join(f"({h})" for h in holding) + ")" if holding else "false"


def _section(title: str, formulas: list[str]) -> list[str]:
    if not formulas:
        return []
    return [f"    {title} {{"] + [f"      {f};" for f in formulas] + ["    }"]


def export_spec(spec: GR1Spec) -> str:
    """The spec as a TLSF file (Mealy target, as our default semantics)."""
    env, sys = spec.env_vars, spec.sys_vars
    dom = {(owner, primed): [d for v in vs if (d := _domain(v, primed)) is not None]
           for owner, vs in (("env", env), ("sys", sys)) for primed in (False, True)}
    lines = ["INFO {", f'  TITLE:       "{spec.name or "spec"}"',
             '  DESCRIPTION: "exported by mtdra"', "  SEMANTICS:   Mealy", "  TARGET:      Mealy",
             "}", "MAIN {"]
    lines += ["  INPUTS {"] + [f"    {s};" for v in env for s in signals(v)] + ["  }"]
    lines += ["  OUTPUTS {"] + [f"    {s};" for v in sys for s in signals(v)] + ["  }"]
    body = (
        _section("INITIALLY", [render(f, spec) for f in spec.env_init] + dom["env", False])
        + _section("PRESET", [render(f, spec) for f in spec.sys_init] + dom["sys", False])
        + _section("REQUIRE", [render(f, spec) for f in spec.env_safety] + dom["env", True])
        + _section("ASSERT", [render(f, spec) for f in spec.sys_safety] + dom["sys", True])
        + _section("ASSUMPTIONS", [f"G F {render(f, spec)}" for f in spec.env_liveness])
        + _section("GUARANTEES", [f"G F {render(f, spec)}" for f in spec.sys_liveness]))
    lines += [line[2:] for line in body]
    lines.append("}")
    return "\n".join(lines) + "\n"
