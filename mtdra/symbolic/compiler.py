"""Compile core formulas (see ``mtdra.spec.ast``) to BDDs, from the syntax tree directly.

Semantics: ``Name`` is the current value of a variable, ``Next(e)`` the next-step value of
every variable in ``e`` (Next is never nested). Integer terms are evaluated over the unbounded
integers: ``x + 1 = 0`` is false when ``x : 0..63`` (nothing wraps around), and ``x - y`` may be
negative. A comparison of integer terms holds only where every integer variable it reads is in
its domain. ``=`` and ``!=`` between two boolean formulas mean ``<->`` and xor.

Integer terms have two compiled forms with the same meaning. :meth:`Compiler.term` gives a
mapping ``value -> BDD`` whose BDDs are pairwise disjoint and cover exactly the in-domain
valuations; its size grows with the number of values. :meth:`Compiler.vector` gives a
:class:`BitVector`, a circuit over the binary digits whose size grows with their number. A
comparison is compiled through the value maps when every integer it reads has at most
``VALUE_MAP_LIMIT`` values, where they are cheaper, and through the circuits otherwise; both
give the same function, so the same BDD node.

Results are memoized per (node, primed). Errors in the formula (an undeclared name, an integer
where a boolean is needed, nested Next) raise ``SpecError`` with the node's span; a checked
``GR1Spec`` never triggers them.
"""

from __future__ import annotations

import operator
from bisect import bisect_left, bisect_right
from dataclasses import dataclass
from typing import assert_never

from mtdra.bdd import Manager, Node
from mtdra.errors import SpecError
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
from mtdra.spec.gr1spec import Variable
from mtdra.symbolic.encoding import VarTable

IntTerm = dict[int, Node]
"""An integer term: each possible value mapped to the (disjoint) condition giving it."""

VALUE_MAP_LIMIT = 64
"""A comparison whose integer variables all have at most this many values is compiled through
value maps (:meth:`Compiler.term`), a larger one through circuits (:meth:`Compiler.vector`)."""


@dataclass(frozen=True, slots=True)
class BitVector:
    """An integer term as a circuit: its value is ``offset + s``, where ``s`` is the two's
    complement number whose binary digits, least significant first, are the BDDs ``bits`` (no
    bits: ``s = 0``). ``low..high`` bounds ``s`` on every code of the variables read, in their
    domains or not, and ``bits`` is wide enough to hold that whole range, so no operation
    overflows."""

    bits: tuple[Node, ...]
    offset: int
    low: int
    high: int


def _width(low: int, high: int) -> int:
    """The fewest two's complement digits that hold every number of ``low..high``."""
    if low == high == 0:
        return 0
    return max(v.bit_length() if v >= 0 else (~v).bit_length() for v in (low, high)) + 1


def _resize(m: Manager, bits: tuple[Node, ...], width: int) -> tuple[Node, ...]:
    """The same number in ``width`` digits: sign-extended, or cut (exact when it fits)."""
    if len(bits) >= width:
        return bits[:width]
    sign = bits[-1] if bits else m.false
    return bits + (sign,) * (width - len(bits))


def _constant_bits(m: Manager, value: int, width: int) -> tuple[Node, ...]:
    return tuple(m.true if (value >> k) & 1 else m.false for k in range(width))


def _add(m: Manager, x: tuple[Node, ...], y: tuple[Node, ...], width: int,
         carry: Node) -> tuple[Node, ...]:
    """``x + y + carry`` modulo ``2**width`` by a ripple-carry adder (``x``, ``y`` are resized
    first, so the sum is exact when it fits in ``width`` digits)."""
    result: list[Node] = []
    for a, b in zip(_resize(m, x, width), _resize(m, y, width), strict=True):
        half = m.apply("xor", a, b)
        result.append(m.apply("xor", half, carry))
        carry = (a & b) | (carry & half)
    return tuple(result)


def _combine(m: Manager, op: ArithOp, left: BitVector, right: BitVector) -> BitVector:
    """``left op right``: the offsets combine as numbers, the bits through one adder."""
    if op is ArithOp.ADD:
        low, high = left.low + right.low, left.high + right.high
        offset = left.offset + right.offset
    else:
        low, high = left.low - right.high, left.high - right.low
        offset = left.offset - right.offset
    width = _width(low, high)
    if not right.bits:
        bits = _resize(m, left.bits, width)
    elif op is ArithOp.ADD:
        bits = _add(m, left.bits, right.bits, width, m.false)
    else:
        # x - y = x + ~y + 1 in two's complement.
        negated = tuple(~b for b in _resize(m, right.bits, width))
        bits = _add(m, left.bits, negated, width, m.true)
    return BitVector(bits, offset, low, high)


def compare_vectors(m: Manager, op: CmpOp, left: BitVector, right: BitVector) -> Node:
    """``left op right`` on every valuation (in the domains or not) as a circuit over the bits:
    the offsets move to the right side, ``left.bits op right.bits + (right.offset -
    left.offset)``, which is then compared digit by digit."""
    shift = right.offset - left.offset
    low, high = right.low + shift, right.high + shift
    y = _add(m, right.bits, _constant_bits(m, shift, _width(shift, shift)), _width(low, high),
             m.false) if shift else right.bits
    x = left.bits
    if op in (CmpOp.GT, CmpOp.GE):
        x, y = y, x
        op = CmpOp.LT if op is CmpOp.GT else CmpOp.LE
    width = max(len(x), len(y))
    x, y = _resize(m, x, width), _resize(m, y, width)
    if op in (CmpOp.EQ, CmpOp.NE):
        equal = m.true
        for a, b in zip(x, y, strict=True):
            equal &= m.apply("equiv", a, b)
        return equal if op is CmpOp.EQ else ~equal
    # "x <= y" (or "x < y") on the digits seen so far, least significant first; the sign digit
    # counts the other way round, so it enters complemented on both sides.
    result = m.true if op is CmpOp.LE else m.false
    for k, (a, b) in enumerate(zip(x, y, strict=True)):
        if k == width - 1:
            a, b = ~a, ~b
        result = m.ite(a, b & result, b | result)
    return result


def compare_terms(m: Manager, op: CmpOp, left: IntTerm, right: IntTerm) -> Node:
    """``left op right``: the disjunction, over the pairs of values (a, b) with ``a op b``, of
    ``left[a] & right[b]``. Computed without a test per pair: for each value a of the left side,
    the right side's condition of being equal to, below or above a comes from a lookup or from
    running disjunctions over its sorted values, so the work grows with the number of values,
    not with the number of pairs."""
    if op is CmpOp.EQ:
        result = m.false
        for a, a_cond in left.items():
            if a in right:
                result |= a_cond & right[a]
        return result
    values = sorted(right)
    # below[k]: the right side's value is one of values[:k]; above[k]: one of values[k:].
    below, above = [m.false], [m.false]
    for value in values:
        below.append(below[-1] | right[value])
    for value in reversed(values):
        above.append(above[-1] | right[value])
    above.reverse()
    result = m.false
    for a, a_cond in left.items():
        # values[lo:hi] is [a] when the right side can be a, else empty.
        lo, hi = bisect_left(values, a), bisect_right(values, a)
        match op:
            case CmpOp.NE:
                cond = below[lo] | above[hi]
            case CmpOp.LT:
                cond = above[hi]
            case CmpOp.LE:
                cond = above[lo]
            case CmpOp.GT:
                cond = below[lo]
            case CmpOp.GE:
                cond = below[hi]
            case _:
                assert_never(op)
        result |= a_cond & cond
    return result


class Compiler:
    """Compiles formulas over the variables of one :class:`VarTable`; ``value_map_limit``
    chooses between the two forms of integer terms (see ``VALUE_MAP_LIMIT``)."""

    def __init__(self, table: VarTable, value_map_limit: int = VALUE_MAP_LIMIT) -> None:
        self.table = table
        self.value_map_limit = value_map_limit
        self.manager = table.manager
        # Keyed by object identity; the node is kept in the value so the id stays valid.
        self._formulas: dict[tuple[int, bool], tuple[Expr, Node]] = {}
        self._terms: dict[tuple[int, bool], tuple[Expr, IntTerm]] = {}
        self._vectors: dict[tuple[int, bool], tuple[Expr, BitVector]] = {}

    def formula(self, expr: Expr, primed: bool = False) -> Node:
        """The BDD of a boolean core formula; ``primed`` reads every variable's next value."""
        key = (id(expr), primed)
        hit = self._formulas.get(key)
        if hit is not None:
            return hit[1]
        result = self._formula(expr, primed)
        self._formulas[key] = (expr, result)
        return result

    def term(self, expr: Expr, primed: bool = False) -> IntTerm:
        """The mapping value -> BDD of an integer core term."""
        key = (id(expr), primed)
        hit = self._terms.get(key)
        if hit is not None:
            return hit[1]
        result = self._term(expr, primed)
        self._terms[key] = (expr, result)
        return result

    def vector(self, expr: Expr, primed: bool = False) -> BitVector:
        """The circuit of an integer core term (see :class:`BitVector`)."""
        key = (id(expr), primed)
        hit = self._vectors.get(key)
        if hit is not None:
            return hit[1]
        result = self._vector(expr, primed)
        self._vectors[key] = (expr, result)
        return result

    def is_boolean(self, expr: Expr) -> bool:
        """Whether a core expression is a formula (True) or an integer term (False)."""
        match expr:
            case BoolConst() | Not() | Binary() | Compare():
                return True
            case IntConst() | Arith():
                return False
            case Name():
                return self._variable(expr).is_bool
            case Next():
                return self.is_boolean(expr.arg)
            case _:
                raise SpecError(f"not a core expression: {type(expr).__name__}", expr.span)

    def _variable(self, expr: Name) -> Variable:
        if not self.table.has(expr.name):
            raise SpecError(f"undeclared variable {expr.name!r}", expr.span)
        return self.table.variable(expr.name)

    def _formula(self, expr: Expr, primed: bool) -> Node:
        m = self.manager
        match expr:
            case BoolConst(value=value):
                return m.true if value else m.false
            case Name(name=name):
                if not self.is_boolean(expr):
                    raise SpecError(f"integer variable {name!r} used as a formula", expr.span)
                return self.table.var(name, primed)
            case Next(arg=arg):
                if primed:
                    raise SpecError("nested next-step operator", expr.span)
                return self.formula(arg, True)
            case Not(arg=arg):
                return ~self.formula(arg, primed)
            case Binary(op=op, left=left, right=right):
                a, b = self.formula(left, primed), self.formula(right, primed)
                match op:
                    case BinOp.AND:
                        return a & b
                    case BinOp.OR:
                        return a | b
                    case BinOp.IMPLIES:
                        return ~a | b
                    case BinOp.IFF:
                        return m.apply("equiv", a, b)
                    case _:
                        assert_never(op)
            case Compare(op=op, left=left, right=right):
                return self._compare(expr, op, left, right, primed)
            case IntConst() | Arith():
                raise SpecError("integer term used as a formula", expr.span)
            case _:
                raise SpecError(f"not a core formula: {type(expr).__name__}", expr.span)

    def _compare(self, expr: Expr, op: CmpOp, left: Expr, right: Expr, primed: bool) -> Node:
        m = self.manager
        left_bool, right_bool = self.is_boolean(left), self.is_boolean(right)
        if left_bool or right_bool:
            if not (left_bool and right_bool):
                raise SpecError("comparison of a formula with an integer term", expr.span)
            a, b = self.formula(left, primed), self.formula(right, primed)
            if op is CmpOp.EQ:
                return m.apply("equiv", a, b)
            if op is CmpOp.NE:
                return m.apply("xor", a, b)
            raise SpecError(f"ordering {op.value!r} of boolean formulas", expr.span)
        read: dict[tuple[str, bool], Variable] = {}
        self._integers(left, primed, read)
        self._integers(right, primed, read)
        if all(v.size <= self.value_map_limit for v in read.values()):
            return compare_terms(m, op, self.term(left, primed), self.term(right, primed))
        # The circuit holds on every code; the value maps' meaning keeps the in-domain ones.
        result = compare_vectors(m, op, self.vector(left, primed), self.vector(right, primed))
        for copy in (False, True):
            variables = [v for (_, p), v in read.items() if p is copy]
            if variables:
                result &= self.table.domain(variables, copy)
        return result

    def _integers(self, expr: Expr, primed: bool,
                  read: dict[tuple[str, bool], Variable]) -> None:
        """Add the integer variables an integer term reads, each with its copy, to ``read``."""
        match expr:
            case Name():
                if not self.is_boolean(expr):
                    read[(expr.name, primed)] = self._variable(expr)
            case Next(arg=arg):
                self._integers(arg, True, read)
            case Arith(left=left, right=right):
                self._integers(left, primed, read)
                self._integers(right, primed, read)
            case _:
                pass

    def _vector(self, expr: Expr, primed: bool) -> BitVector:
        m = self.manager
        match expr:
            case IntConst(value=value):
                return BitVector((), value, 0, 0)
            case Name(name=name):
                if self.is_boolean(expr):
                    raise SpecError(f"boolean variable {name!r} used as a number", expr.span)
                variable = self.table.variable(name)
                digits = self.table.digits(name, primed)
                # The code's digits, least significant first, and a 0 sign digit.
                bits = (*(m.var(d) for d in reversed(digits)), m.false)
                return BitVector(bits, variable.lo, 0, 2 ** len(digits) - 1)
            case Next(arg=arg):
                if primed:
                    raise SpecError("nested next-step operator", expr.span)
                return self.vector(arg, True)
            case Arith(op=op, left=left, right=right):
                return _combine(m, op, self.vector(left, primed), self.vector(right, primed))
            case _:
                raise SpecError("expected an integer term", expr.span)

    def _term(self, expr: Expr, primed: bool) -> IntTerm:
        m = self.manager
        match expr:
            case IntConst(value=value):
                return {value: m.true}
            case Name(name=name):
                if self.is_boolean(expr):
                    raise SpecError(f"boolean variable {name!r} used as a number", expr.span)
                return self.table.values(name, primed)
            case Next(arg=arg):
                if primed:
                    raise SpecError("nested next-step operator", expr.span)
                return self.term(arg, True)
            case Arith(op=op, left=left, right=right):
                combine = operator.add if op is ArithOp.ADD else operator.sub
                a_term, b_term = self.term(left, primed), self.term(right, primed)
                result: IntTerm = {}
                for a, a_cond in a_term.items():
                    for b, b_cond in b_term.items():
                        both = a_cond & b_cond
                        if both == m.false:
                            continue
                        value = combine(a, b)
                        result[value] = result[value] | both if value in result else both
                return dict(sorted(result.items()))
            case _:
                raise SpecError("expected an integer term", expr.span)
