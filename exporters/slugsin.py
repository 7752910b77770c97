"""Export a ``GR1Spec`` to Slugs' own input format (``.slugsin``).

Format: Slugs' ``doc/input_formats.md`` (section "slugsin") and the output of its
``compiler.py``: only Boolean variables; formulas in prefix notation with ``! & | ^``, ``0 1``,
primed bits ``b'`` and memory buffers ``$ n ... ? i``. Integers are encoded by bits of
``x - lo`` named as in :mod:`mtdra.formats.slugs_names`. As ``compiler.py`` does, the domain of
an input is written into ENV_INIT (current) and ENV_TRANS (next), that of an output into
SYS_INIT and SYS_TRANS, each after a ``## Variable limits`` comment; a domain of 2**k values
needs none.
"""

from __future__ import annotations

from typing import assert_never

from mtdra.exporters.circuit import Circuit
from mtdra.exporters.common import ExportError, is_int_term, linear_form, push_next, subtract
from mtdra.exporters.structuredslugs import section_parts
from mtdra.formats.slugs_names import bit_names, to_slugs
from mtdra.spec.ast import (
    Binary,
    BinOp,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    Name,
    Next,
    Not,
    Owner,
)
from mtdra.spec.gr1spec import GR1Spec, Variable


def export_spec(spec: GR1Spec) -> str:
    """The whole spec as a ``.slugsin`` file."""
    lines = [f"# {spec.name or 'spec'}: exported by mtdra (slugsin format)"]
    for title, owner in (("INPUT", Owner.ENV), ("OUTPUT", Owner.SYS)):
        lines += ["", f"[{title}]"]
        for v in spec.owned(owner):
            lines += [to_slugs(v.name)] if v.is_bool else bit_names(v)
    limits: dict[str, list[str]] = {s: [] for s in section_parts(spec)}
    for v in spec.variables:
        if v.is_bool or v.size == 2 ** len(bit_names(v)):
            continue
        side = "ENV" if v.owner is Owner.ENV else "SYS"
        limits[f"{side}_INIT"] += [f"## Variable limits: {v.lo}<={to_slugs(v.name)}<={v.hi}",
                                   _limit(v, primed=False)]
        limits[f"{side}_TRANS"] += [f"## Variable limits: {v.lo}<={to_slugs(v.name)}'<={v.hi}",
                                    _limit(v, primed=True)]
    for title, formulas in section_parts(spec).items():
        body = [render(f, spec) for f in formulas] + limits[title]
        if body:
            lines += ["", f"[{title}]", *body]
    return "\n".join(lines) + "\n"


def render(expr: Expr, spec: GR1Spec) -> str:
    """One core formula as a slugsin line."""
    circuit = Circuit()
    return circuit.prefix(_Compiler(spec, circuit).formula(push_next(expr)))


def _limit(variable: Variable, primed: bool) -> str:
    # value - lo < size, most significant bit outermost, written as compiler.py writes it.
    mark = "'" if primed else ""
    tokens = ["0"]
    for k, bit in enumerate(bit_names(variable)):
        tokens = (["|", "!", bit + mark] if (variable.size >> k) & 1
                  else ["&", "!", bit + mark]) + tokens
    return " ".join(tokens)


class _Compiler:
    def __init__(self, spec: GR1Spec, circuit: Circuit) -> None:
        self.spec = spec
        self.c = circuit

    def formula(self, expr: Expr) -> int:
        c = self.c
        match expr:
            case BoolConst(value=value):
                return c.const(value)
            case Name(name=name):
                return c.var(to_slugs(name))
            case Next(arg=Name(name=name)):
                return c.var(to_slugs(name) + "'")
            case Not(arg=arg):
                return c.not_(self.formula(arg))
            case Binary(op=op, left=left, right=right):
                a, b = self.formula(left), self.formula(right)
                if op is BinOp.AND:
                    return c.and_(a, b)
                if op is BinOp.OR:
                    return c.or_(a, b)
                if op is BinOp.IMPLIES:
                    return c.implies(a, b)
                return c.iff(a, b)
            case Compare(op=op, left=left, right=right):
                if is_int_term(left, self.spec):
                    return self._comparison(op, left, right)
                if op is CmpOp.EQ:
                    return c.iff(self.formula(left), self.formula(right))
                if op is CmpOp.NE:
                    return c.xor(self.formula(left), self.formula(right))
                raise ExportError(f"ordering comparison {op.value!r} between two formulas")
            case _:
                raise ExportError(f"not a core formula node: {type(expr).__name__}")

    def _comparison(self, op: CmpOp, left: Expr, right: Expr) -> int:
        # left - right = Σ ±(x - lo) + k, one two's-complement adder chain whose width bounds
        # every partial sum, counting all bit patterns (also those outside the domain).
        difference = subtract(linear_form(left), linear_form(right))
        constant = difference.constant
        largest = 0
        for (name, _), coefficient in difference.coefficients:
            variable = self.spec.variable(name)
            constant += coefficient * variable.lo
            largest += abs(coefficient) * (2 ** len(bit_names(variable)) - 1)
        width = (largest + abs(constant)).bit_length() + 1
        c = self.c
        total = c.constant_vector(constant, width)
        for (name, primed), coefficient in difference.coefficients:
            mark = "'" if primed else ""
            bits = [c.var(b + mark) for b in bit_names(self.spec.variable(name))]
            bits += [c.false] * (width - len(bits))
            for _ in range(abs(coefficient)):
                total = c.add(total, bits) if coefficient > 0 else c.sub(total, bits)
        zero, negative = c.is_zero(total), total[-1]
        match op:
            case CmpOp.EQ:
                return zero
            case CmpOp.NE:
                return c.not_(zero)
            case CmpOp.LT:
                return negative
            case CmpOp.LE:
                return c.or_(negative, zero)
            case CmpOp.GT:
                return c.not_(c.or_(negative, zero))
            case CmpOp.GE:
                return c.not_(negative)
            case _:
                assert_never(op)
