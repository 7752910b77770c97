"""What every exporter shares: normal forms of core formulas, typing and linear terms.

* :func:`push_next` moves ``Next`` down to the variables, so that every exporter only has to
  render ``Next(Name)`` (a primed variable): ``Next(a & x = 1)`` becomes ``a' & x' = 1``.
* :func:`is_int_term` tells integer terms from formulas (``Compare`` EQ/NE may compare two
  formulas, and then means iff / xor).
* :func:`linear_form` reads an integer term as a sum ``Σ c·v + k`` over (variable, primed)
  atoms, for targets without subtraction (Slugs).

Arithmetic is over unbounded integers everywhere (docs/semantics.md), so moving terms between
the two sides of a comparison never changes its meaning.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import assert_never

from mtdra.errors import InputError
from mtdra.spec.ast import (
    Arith,
    ArithOp,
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
from mtdra.spec.gr1spec import GR1Spec

BINOP_SYMBOLS = {BinOp.IFF: "<->", BinOp.IMPLIES: "->", BinOp.OR: "|", BinOp.AND: "&"}
"""The connectives as SMV and Slugs' structured format both write them."""
CMPOP_SYMBOLS = {CmpOp.EQ: "=", CmpOp.NE: "!=", CmpOp.LT: "<", CmpOp.LE: "<=", CmpOp.GT: ">",
                 CmpOp.GE: ">="}
"""The comparisons as SMV and Slugs' structured format both write them."""


class ExportError(InputError):
    """A spec or strategy that a target format cannot express (e.g. a negative domain bound)."""


def push_next(expr: Expr, primed: bool = False) -> Expr:
    """The same formula with ``Next`` applied to variables only; raises ``ExportError`` on
    nested ``Next`` or on nodes that are not core nodes."""
    match expr:
        case BoolConst() | IntConst():
            return expr
        case Name():
            return Next(expr) if primed else expr
        case Next(arg=arg):
            if primed:
                raise ExportError("nested next operator in a core formula")
            return push_next(arg, True)
        case Not(arg=arg):
            return Not(push_next(arg, primed))
        case Binary(op=op, left=left, right=right):
            return Binary(op, push_next(left, primed), push_next(right, primed))
        case Compare(op=op, left=left, right=right):
            return Compare(op, push_next(left, primed), push_next(right, primed))
        case Arith(op=op, left=left, right=right):
            return Arith(op, push_next(left, primed), push_next(right, primed))
        case _:
            raise ExportError(f"not a core formula node: {type(expr).__name__}")


def is_int_term(expr: Expr, spec: GR1Spec) -> bool:
    """Whether ``expr`` is an integer term (else it is a formula)."""
    match expr:
        case IntConst() | Arith():
            return True
        case Name(name=name):
            return not spec.variable(name).is_bool
        case Next(arg=arg):
            return is_int_term(arg, spec)
        case _:
            return False


Atom = tuple[str, bool]
"""A variable and whether it is primed."""


@dataclass(frozen=True)
class Linear:
    """``Σ coefficients[atom]·atom + constant``; atoms in first-seen order."""

    coefficients: tuple[tuple[Atom, int], ...]
    constant: int

    def split(self) -> tuple[list[Atom], list[Atom], int, int]:
        """(atoms added, atoms subtracted, each repeated by its |coefficient|; positive
        constant, negative constant as a positive number)."""
        plus: list[Atom] = []
        minus: list[Atom] = []
        for atom, c in self.coefficients:
            (plus if c > 0 else minus).extend([atom] * abs(c))
        return plus, minus, max(self.constant, 0), max(-self.constant, 0)


def linear_form(expr: Expr) -> Linear:
    """The linear form of an integer term (after :func:`push_next`)."""
    coefficients: dict[Atom, int] = {}
    constant = 0
    for sign, atom in _terms(expr, 1):
        if isinstance(atom, int):
            constant += sign * atom
        else:
            coefficients[atom] = coefficients.get(atom, 0) + sign
    return Linear(tuple((a, c) for a, c in coefficients.items() if c != 0), constant)


def subtract(left: Linear, right: Linear) -> Linear:
    """``left - right``."""
    coefficients = dict(left.coefficients)
    for atom, c in right.coefficients:
        coefficients[atom] = coefficients.get(atom, 0) - c
    return Linear(tuple((a, c) for a, c in coefficients.items() if c != 0),
                  left.constant - right.constant)


def _terms(expr: Expr, sign: int) -> Iterator[tuple[int, Atom | int]]:
    match expr:
        case IntConst(value=value):
            yield sign, value
        case Name(name=name):
            yield sign, (name, False)
        case Next(arg=Name(name=name)):
            yield sign, (name, True)
        case Arith(op=op, left=left, right=right):
            yield from _terms(left, sign)
            if op is ArithOp.ADD:
                yield from _terms(right, sign)
            elif op is ArithOp.SUB:
                yield from _terms(right, -sign)
            else:
                assert_never(op)
        case _:
            raise ExportError(f"not an integer term: {type(expr).__name__}")


def term_range(expr: Expr, spec: GR1Spec) -> tuple[int, int]:
    """The least and greatest value of an integer term over the variables' domains."""
    match expr:
        case IntConst(value=value):
            return value, value
        case Name(name=name) | Next(arg=Name(name=name)):
            v = spec.variable(name)
            return v.lo, v.hi
        case Arith(op=op, left=left, right=right):
            (a, b), (c, d) = term_range(left, spec), term_range(right, spec)
            return (a + c, b + d) if op is ArithOp.ADD else (a - d, b - c)
        case _:
            raise ExportError(f"not an integer term: {type(expr).__name__}")
