"""Compile core formulas (see ``mtdra.spec.ast``) to BDDs, from the syntax tree directly.

Semantics: ``Name`` is the current value of a variable, ``Next(e)`` the next-step value of
every variable in ``e`` (Next is never nested). Integer terms are evaluated over the unbounded
integers: a term compiles to a mapping ``value -> BDD`` whose BDDs are pairwise disjoint and
cover exactly the in-domain valuations, so ``x + 1 = 48`` is false when ``x : 0..47``, and
``x - y`` may be negative. ``=`` and ``!=`` between two boolean formulas mean ``<->`` and xor.

Results are memoized per (node, primed). Errors in the formula (an undeclared name, an integer
where a boolean is needed, nested Next) raise ``SpecError`` with the node's span; a checked
``GR1Spec`` never triggers them.
"""

from __future__ import annotations

import operator
from bisect import bisect_left, bisect_right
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
    """Compiles formulas over the variables of one :class:`VarTable`."""

    def __init__(self, table: VarTable) -> None:
        self.table = table
        self.manager = table.manager
        # Keyed by object identity; the node is kept in the value so the id stays valid.
        self._formulas: dict[tuple[int, bool], tuple[Expr, Node]] = {}
        self._terms: dict[tuple[int, bool], tuple[Expr, IntTerm]] = {}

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
        return compare_terms(m, op, self.term(left, primed), self.term(right, primed))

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
