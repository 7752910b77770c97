"""Evaluation of core formulas on explicit valuations, written for the verifier alone.

A valuation maps variable names to values: Python ``bool`` for boolean variables, ``int`` for
integer ones. A formula is evaluated on a pair (current valuation, next valuation); ``Next(f)``
evaluates ``f`` on the next valuation. The rules, those of ``mtdra.spec.ast``'s core formulas:

* ``Not`` and the connectives ``<-> -> | &`` take truth values;
* ``= !=`` compare two truth values (``=`` is then ``<->``) or two integers;
  ``< <= > >=`` compare integers;
* ``+ -`` are over unbounded integers: ``x + 1 = 48`` is false when ``x`` is 47 or less, nothing
  wraps around;
* ``Next`` is never nested.

This module shares no code with the symbolic compiler on purpose: the verifier must not trust
the solver it checks. Anything else (temporal operators, arrays, quantifiers, tuples, a mistyped
operand, a name the valuation lacks) raises ``EvaluationError``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import lru_cache
from typing import assert_never

from mtdra.errors import SpecError
from mtdra.formats.values import Value
from mtdra.spec.ast import (
    Arith,
    ArithOp,
    Binary,
    BinOp,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    Index,
    IntConst,
    Name,
    Next,
    Not,
    Quantifier,
    Temporal,
    Tuple,
    Until,
)

Valuation = Mapping[str, Value]
Evaluator = Callable[[Valuation, Valuation], Value]
"""A compiled formula: ``evaluator(current, following)``."""


class EvaluationError(SpecError):
    """A formula that is not core, is mistyped, or reads a name its valuation does not hold."""


_NO_VALUES: Mapping[str, Value] = {}


def evaluate(expr: Expr, current: Valuation, following: Valuation | None = None) -> Value:
    """The value of ``expr`` on (current, following); ``following`` may be left out if unused."""
    return compile_formula(expr)(current, _NO_VALUES if following is None else following)


def holds(expr: Expr, current: Valuation, following: Valuation | None = None) -> bool:
    """Whether the formula ``expr`` is true on (current, following); an integer term raises."""
    value = evaluate(expr, current, following)
    return _truth(value, expr)


@lru_cache(maxsize=4096)
def compile_formula(expr: Expr) -> Evaluator:
    """Turn ``expr`` into a function of (current, following), checking that it is core.

    The structure is checked now (non-core nodes, nested ``Next``); operand types and missing
    names are checked when the function runs, because only the valuations know the types.
    """
    return _compile(expr, primed=False)


def names_read(expr: Expr) -> tuple[frozenset[str], frozenset[str]]:
    """The variable names ``expr`` reads in the current and in the next valuation."""
    current: set[str] = set()
    following: set[str] = set()
    _collect(expr, False, current, following)
    return frozenset(current), frozenset(following)


def show(expr: Expr) -> str:
    """A compact, fully parenthesized rendering of a core formula, for messages."""
    match expr:
        case BoolConst(value=value):
            return "TRUE" if value else "FALSE"
        case IntConst(value=value):
            return str(value)
        case Name(name=name):
            return name
        case Next(arg=Name(name=name)):
            return f"{name}'"
        case Next(arg=arg):
            return f"X({show(arg)})"
        case Not(arg=arg):
            return f"!{show(arg)}"
        case Binary(op=op, left=left, right=right):
            return f"({show(left)} {op.value} {show(right)})"
        case Compare(op=op, left=left, right=right):
            return f"({show(left)} {op.value} {show(right)})"
        case Arith(op=op, left=left, right=right):
            return f"({show(left)} {op.value} {show(right)})"
        case _:
            return type(expr).__name__


def _truth(value: Value, expr: Expr) -> bool:
    if type(value) is bool:
        return value
    raise EvaluationError(f"expected a truth value, got the integer {value} from {show(expr)}")


def _number(value: Value, expr: Expr) -> int:
    if type(value) is int:
        return value
    raise EvaluationError(f"expected an integer, got the truth value {value} from {show(expr)}")


def _compile(expr: Expr, primed: bool) -> Evaluator:
    match expr:
        case BoolConst(value=value):
            truth = bool(value)
            return lambda current, following: truth
        case IntConst(value=value):
            if type(value) is not int:
                raise EvaluationError(f"integer constant {value!r} is not an int")
            number = value
            return lambda current, following: number
        case Name(name=name):
            return _compile_name(name, primed)
        case Next(arg=arg):
            if primed:
                raise EvaluationError(f"nested next-step operator in {show(expr)}")
            return _compile(arg, primed=True)
        case Not(arg=arg):
            inner = _compile(arg, primed)
            return lambda current, following: not _truth(inner(current, following), arg)
        case Binary(op=op, left=left, right=right):
            return _compile_binary(op, left, right, primed)
        case Compare(op=op, left=left, right=right):
            return _compile_compare(op, left, right, primed)
        case Arith(op=op, left=left, right=right):
            return _compile_arith(op, left, right, primed)
        case Index() | Temporal() | Until() | Tuple() | Quantifier():
            raise EvaluationError(
                f"not a core formula: {type(expr).__name__} nodes must be expanded before "
                "evaluation"
            )
        case _:
            assert_never(expr)


def _compile_name(name: str, primed: bool) -> Evaluator:
    if primed:

        def read_next(current: Valuation, following: Valuation) -> Value:
            try:
                return following[name]
            except KeyError:
                raise EvaluationError(f"the next valuation has no value for '{name}'") from None

        return read_next

    def read_current(current: Valuation, following: Valuation) -> Value:
        try:
            return current[name]
        except KeyError:
            raise EvaluationError(f"the current valuation has no value for '{name}'") from None

    return read_current


def _compile_binary(op: BinOp, left: Expr, right: Expr, primed: bool) -> Evaluator:
    # Both operands are always evaluated, so that a mistyped operand is never hidden.
    first = _compile(left, primed)
    second = _compile(right, primed)

    def both(current: Valuation, following: Valuation) -> tuple[bool, bool]:
        return (
            _truth(first(current, following), left),
            _truth(second(current, following), right),
        )

    match op:
        case BinOp.IFF:

            def iff(current: Valuation, following: Valuation) -> Value:
                a, b = both(current, following)
                return a == b

            return iff
        case BinOp.IMPLIES:

            def implies(current: Valuation, following: Valuation) -> Value:
                a, b = both(current, following)
                return (not a) or b

            return implies
        case BinOp.OR:

            def or_(current: Valuation, following: Valuation) -> Value:
                a, b = both(current, following)
                return a or b

            return or_
        case BinOp.AND:

            def and_(current: Valuation, following: Valuation) -> Value:
                a, b = both(current, following)
                return a and b

            return and_
        case _:
            assert_never(op)


def _compile_compare(op: CmpOp, left: Expr, right: Expr, primed: bool) -> Evaluator:
    first = _compile(left, primed)
    second = _compile(right, primed)
    where = f"({show(left)} {op.value} {show(right)})"

    if op in (CmpOp.EQ, CmpOp.NE):
        equal_wanted = op is CmpOp.EQ

        def equality(current: Valuation, following: Valuation) -> Value:
            a = first(current, following)
            b = second(current, following)
            if (type(a) is bool) != (type(b) is bool):
                raise EvaluationError(f"comparing a truth value with an integer in {where}")
            return (a == b) == equal_wanted

        return equality

    def order(current: Valuation, following: Valuation) -> Value:
        a = _number(first(current, following), left)
        b = _number(second(current, following), right)
        match op:
            case CmpOp.LT:
                return a < b
            case CmpOp.LE:
                return a <= b
            case CmpOp.GT:
                return a > b
            case CmpOp.GE:
                return a >= b
            case CmpOp.EQ | CmpOp.NE:
                raise AssertionError("handled above")
            case _:
                assert_never(op)

    return order


def _compile_arith(op: ArithOp, left: Expr, right: Expr, primed: bool) -> Evaluator:
    first = _compile(left, primed)
    second = _compile(right, primed)
    match op:
        case ArithOp.ADD:
            sign = 1
        case ArithOp.SUB:
            sign = -1
        case _:
            assert_never(op)

    def arith(current: Valuation, following: Valuation) -> Value:
        a = _number(first(current, following), left)
        b = _number(second(current, following), right)
        return a + sign * b

    return arith


def _collect(expr: Expr, primed: bool, current: set[str], following: set[str]) -> None:
    match expr:
        case BoolConst() | IntConst():
            return
        case Name(name=name):
            (following if primed else current).add(name)
        case Next(arg=arg):
            if primed:
                raise EvaluationError(f"nested next-step operator in {show(expr)}")
            _collect(arg, True, current, following)
        case Not(arg=arg):
            _collect(arg, primed, current, following)
        case Binary(left=left, right=right) | Compare(left=left, right=right) | Arith(
            left=left, right=right
        ):
            _collect(left, primed, current, following)
            _collect(right, primed, current, following)
        case Index() | Temporal() | Until() | Tuple() | Quantifier():
            raise EvaluationError(f"not a core formula: {type(expr).__name__} node")
        case _:
            assert_never(expr)


Partial = Callable[[Valuation, Valuation], Value | None]
"""A formula compiled for partial next valuations: None where the value is not determined."""


@lru_cache(maxsize=4096)
def compile_partial(expr: Expr) -> Partial:
    """Like ``compile_formula``, but next values missing from ``following`` are *unknown*, and
    the result is None unless the known values determine it (Kleene's three-valued logic:
    ``false & unknown`` is false, ``true | unknown`` is true). Once determined, a result stays
    the same however the unknown values are filled in, which is what makes it safe for pruning
    a search. Missing current values still raise EvaluationError."""
    return _partial(expr, primed=False)


def _partial(expr: Expr, primed: bool) -> Partial:
    match expr:
        case BoolConst() | IntConst():
            exact = _compile(expr, primed)
            return lambda current, following: exact(current, following)
        case Name(name=name):
            if primed:
                return lambda current, following: following.get(name)
            exact = _compile_name(name, primed)
            return exact
        case Next(arg=arg):
            if primed:
                raise EvaluationError(f"nested next-step operator in {show(expr)}")
            return _partial(arg, primed=True)
        case Not(arg=arg):
            inner = _partial(arg, primed)

            def negate(current: Valuation, following: Valuation) -> Value | None:
                value = inner(current, following)
                return None if value is None else not _truth(value, arg)

            return negate
        case Binary(op=op, left=left, right=right):
            return _partial_binary(op, left, right, primed)
        case Compare() | Arith():
            # Exact once every operand is known; any unknown makes the result unknown.
            exact = _compile(expr, primed)
            next_names = names_read(Next(expr) if primed else expr)[1]

            def known(current: Valuation, following: Valuation) -> Value | None:
                if all(n in following for n in next_names):
                    return exact(current, following)
                return None

            return known
        case Index() | Temporal() | Until() | Tuple() | Quantifier():
            raise EvaluationError(f"not a core formula: {type(expr).__name__} node")
        case _:
            assert_never(expr)


def _partial_binary(op: BinOp, left: Expr, right: Expr, primed: bool) -> Partial:
    first = _partial(left, primed)
    second = _partial(right, primed)

    def value(part: Partial, expr: Expr, current: Valuation, following: Valuation) -> bool | None:
        result = part(current, following)
        return None if result is None else _truth(result, expr)

    # Short-circuits where Kleene logic allows: a false conjunct, a true disjunct or a false
    # premise decides the result whatever the other side is. (Type errors in the skipped side
    # are still caught by the exact evaluator, which always runs on complete valuations.)
    def combine(current: Valuation, following: Valuation) -> Value | None:
        a = value(first, left, current, following)
        match op:
            case BinOp.AND:
                if a is False:
                    return False
                b = value(second, right, current, following)
                if b is False:
                    return False
                return None if a is None or b is None else True
            case BinOp.OR:
                if a is True:
                    return True
                b = value(second, right, current, following)
                if b is True:
                    return True
                return None if a is None or b is None else False
            case BinOp.IMPLIES:
                if a is False:
                    return True
                b = value(second, right, current, following)
                if b is True:
                    return True
                return None if a is None or b is None else False
            case BinOp.IFF:
                if a is None:
                    return None
                b = value(second, right, current, following)
                return None if b is None else a == b
            case _:
                assert_never(op)

    return combine
