"""The moves that a list of formulas allows from a valuation, enumerated with shared residuals.

``MoveSearch(variables, formulas).moves(current)`` is every valuation ``m`` of ``variables``
(within their domains) such that each formula holds on (current, m), in the order of
``valuations.all_valuations``: the same list as filtering every valuation with
``evaluate.holds``, which the tests compare against.

How: each formula is first *specialized* to the current values it reads (they are replaced by
constants and folded away), then the search assigns the variables in order, replacing each by
its value and folding again. What is left of a formula after some assignments (its *residual*)
is a node of a table where equal nodes are stored once, so that

* a branch is dropped as soon as some residual is the constant false, and a residual that
  becomes true is dropped from the search;
* a step only rebuilds the nodes that read the variable just assigned;
* specializations, steps and the completions below a set of residuals are remembered, so
  states that read the same current values, or reach the same residuals, share the work.

Folding follows the rules of ``mtdra.verify.evaluate`` (truth values for the connectives,
integers for ``< <= > >= + -``, ``= !=`` on two of a kind, unbounded integer arithmetic); each
node's kind (truth value or integer) is known when it is built, and a mistyped operand raises
``EvaluationError`` then, whatever the values. Like ``evaluate``, this shares no code with the
solver.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from typing import assert_never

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
from mtdra.spec.gr1spec import Variable
from mtdra.verify.evaluate import EvaluationError, names_read, show
from mtdra.verify.valuations import domain

Valuation = Mapping[str, Value]
Suffix = tuple[Value, ...]
Builder = Callable[[Valuation], int]
"""A formula specialized to a current valuation: the node of what is left of it."""

# Node keys. A constant is ("const", is_bool, value): the flag keeps True apart from 1.
_CONST = "const"
_VAR = "var"
_NOT = "not"
_BIN = "bin"
_CMP = "cmp"
_ARITH = "arith"


class MoveSearch:
    """Enumerates the valuations of ``variables`` that satisfy every formula from a state.

    Formulas may read any current value and the next values of ``variables`` only (a next
    value of another name raises ``EvaluationError``, as would a non-core node or a mistyped
    operand). The object keeps its tables between calls: use one per list of formulas.
    """

    def __init__(self, variables: Sequence[Variable], formulas: Sequence[Expr]) -> None:
        self._names = tuple(v.name for v in variables)
        self._position = {name: k for k, name in enumerate(self._names)}
        self._is_bool = tuple(v.is_bool for v in variables)
        self._domains = tuple(domain(v) for v in variables)
        self._formulas = tuple(formulas)
        self._reads: list[tuple[str, ...]] = []
        for formula in self._formulas:
            now, then = names_read(formula)
            for name in sorted(then - set(self._names)):
                raise EvaluationError(
                    f"the next valuation has no value for '{name}' in {show(formula)}")
            self._reads.append(tuple(sorted(now)))
        # The node table: keys, and per node its kind and the variables it reads (a bit mask).
        self._ids: dict[tuple[object, ...], int] = {}
        self._keys: list[tuple[object, ...]] = []
        self._bool_kind: list[bool] = []
        self._support: list[int] = []
        self._true = self._const(True)
        self._false = self._const(False)
        self._builders = [_builder(self._compile(f, False)) for f in self._formulas]
        self._specialized: dict[tuple[int, tuple[Value, ...]], int] = {}
        self._steps: dict[tuple[int, int, Value], int] = {}
        self._completions: dict[tuple[int, tuple[int, ...]], list[Suffix]] = {}

    def moves(self, current: Valuation) -> list[dict[str, Value]]:
        """Every valuation of the variables allowed from ``current``, in enumeration order."""
        roots: set[int] = set()
        for index, reads in enumerate(self._reads):
            try:
                key = (index, tuple(current[name] for name in reads))
            except KeyError as missing:
                raise EvaluationError(
                    f"the current valuation has no value for '{missing.args[0]}'") from None
            root = self._specialized.get(key)
            if root is None:
                root = self._builders[index](current)
                if not self._bool_kind[root]:
                    formula = show(self._formulas[index])
                    raise EvaluationError(
                        f"expected a truth value, got an integer from {formula}")
                self._specialized[key] = root
            if root == self._false:
                return []
            if root != self._true:
                roots.add(root)
        names = self._names
        return [dict(zip(names, suffix, strict=True))
                for suffix in self._complete(0, tuple(sorted(roots)))]

    def _complete(self, k: int, roots: tuple[int, ...]) -> list[Suffix]:
        """The values of variables k.. (in enumeration order) that make every root true."""
        key = (k, roots)
        known = self._completions.get(key)
        if known is not None:
            return known
        if not roots:
            result = list(itertools.product(*self._domains[k:]))
        else:
            assert k < len(self._names), "a residual reading no variable is a constant"
            bit = 1 << k
            result = []
            for value in self._domains[k]:
                rest: set[int] = set()
                for root in roots:
                    if self._support[root] & bit:
                        root = self._step(root, k, value)
                        if root == self._false:
                            break
                        if root == self._true:
                            continue
                    rest.add(root)
                else:
                    for suffix in self._complete(k + 1, tuple(sorted(rest))):
                        result.append((value, *suffix))
        self._completions[key] = result
        return result

    # Building nodes.

    def _node(self, key: tuple[object, ...], is_bool: bool, support: int) -> int:
        found = self._ids.get(key)
        if found is not None:
            return found
        node = len(self._keys)
        self._ids[key] = node
        self._keys.append(key)
        self._bool_kind.append(is_bool)
        self._support.append(support)
        return node

    def _const(self, value: Value) -> int:
        is_bool = type(value) is bool
        if not is_bool and type(value) is not int:
            raise EvaluationError(f"the value {value!r} is neither a truth value nor an int")
        return self._node((_CONST, is_bool, value), is_bool, 0)

    def _value(self, node: int) -> Value | None:
        """The constant at ``node``, None if it is not a constant."""
        key = self._keys[node]
        if key[0] == _CONST:
            value = key[2]
            assert type(value) is bool or type(value) is int
            return value
        return None

    def _truth_operand(self, node: int, expr: Expr) -> None:
        if not self._bool_kind[node]:
            raise EvaluationError(f"expected a truth value, got an integer from {show(expr)}")

    def _number_operand(self, node: int, expr: Expr) -> None:
        if self._bool_kind[node]:
            raise EvaluationError(f"expected an integer, got a truth value from {show(expr)}")

    def _compile(self, expr: Expr, primed: bool) -> int | Builder:
        """``expr`` as the node it always specializes to, if it reads no current value, else as
        a function from the current valuation to its specialized node. So the parts of a
        formula over next values only are built once, not once per state."""
        match expr:
            case BoolConst(value=value):
                return self._const(bool(value))
            case IntConst(value=value):
                if type(value) is not int:
                    raise EvaluationError(f"integer constant {value!r} is not an int")
                return self._const(value)
            case Name(name=name):
                if primed:
                    k = self._position[name]
                    return self._node((_VAR, k), self._is_bool[k], 1 << k)

                def read(current: Valuation) -> int:
                    try:
                        return self._const(current[name])
                    except KeyError:
                        raise EvaluationError(
                            f"the current valuation has no value for '{name}'") from None

                return read
            case Next(arg=arg):
                if primed:
                    raise EvaluationError(f"nested next-step operator in {show(expr)}")
                return self._compile(arg, True)
            case Not(arg=arg):
                def negate(inner: int) -> int:
                    self._truth_operand(inner, arg)
                    return self._not(inner)

                return self._lift1(negate, self._compile(arg, primed))
            case Binary(op=connective, left=left, right=right):
                def connect(first: int, second: int) -> int:
                    self._truth_operand(first, left)
                    self._truth_operand(second, right)
                    return self._binary(connective, first, second)

                return self._lift2(connect, self._compile(left, primed),
                                   self._compile(right, primed))
            case Compare(op=relation, left=left, right=right):
                def compare(first: int, second: int) -> int:
                    if relation in (CmpOp.EQ, CmpOp.NE):
                        if self._bool_kind[first] != self._bool_kind[second]:
                            raise EvaluationError(
                                f"comparing a truth value with an integer in {show(expr)}")
                    else:
                        self._number_operand(first, left)
                        self._number_operand(second, right)
                    return self._compare(relation, first, second)

                return self._lift2(compare, self._compile(left, primed),
                                   self._compile(right, primed))
            case Arith(op=operation, left=left, right=right):
                def arith(first: int, second: int) -> int:
                    self._number_operand(first, left)
                    self._number_operand(second, right)
                    return self._arith(operation, first, second)

                return self._lift2(arith, self._compile(left, primed),
                                   self._compile(right, primed))
            case Index() | Temporal() | Until() | Tuple() | Quantifier():
                raise EvaluationError(
                    f"not a core formula: {type(expr).__name__} nodes must be expanded before "
                    "evaluation")
            case _:
                assert_never(expr)

    @staticmethod
    def _lift1(make: Callable[[int], int], arg: int | Builder) -> int | Builder:
        if isinstance(arg, int):
            return make(arg)
        inner = arg
        return lambda current: make(inner(current))

    @staticmethod
    def _lift2(make: Callable[[int, int], int], left: int | Builder,
               right: int | Builder) -> int | Builder:
        if isinstance(left, int) and isinstance(right, int):
            return make(left, right)
        first = _builder(left)
        second = _builder(right)
        return lambda current: make(first(current), second(current))

    def _step(self, node: int, k: int, value: Value) -> int:
        """``node`` with variable ``k`` replaced by ``value``, folded."""
        if not self._support[node] >> k & 1:
            return node
        memo = (node, k, value)
        done = self._steps.get(memo)
        if done is not None:
            return done
        key = self._keys[node]
        match key[0]:
            case "var":
                result = self._const(value)
            case "not":
                result = self._not(self._step(_int(key[1]), k, value))
            case "bin":
                op = key[1]
                assert isinstance(op, BinOp)
                result = self._binary(op, self._step(_int(key[2]), k, value),
                                      self._step(_int(key[3]), k, value))
            case "cmp":
                cmp = key[1]
                assert isinstance(cmp, CmpOp)
                result = self._compare(cmp, self._step(_int(key[2]), k, value),
                                       self._step(_int(key[3]), k, value))
            case "arith":
                arith = key[1]
                assert isinstance(arith, ArithOp)
                result = self._arith(arith, self._step(_int(key[2]), k, value),
                                     self._step(_int(key[3]), k, value))
            case _:
                raise AssertionError(f"a constant reads no variable: {key}")
        self._steps[memo] = result
        return result

    # Folding constructors; operands have been checked for their kind.

    def _not(self, arg: int) -> int:
        value = self._value(arg)
        if value is not None:
            return self._const(not value)
        key = self._keys[arg]
        if key[0] == _NOT:
            return _int(key[1])
        return self._node((_NOT, arg), True, self._support[arg])

    def _binary(self, op: BinOp, left: int, right: int) -> int:
        a = self._value(left)
        b = self._value(right)
        match op:
            case BinOp.AND:
                if a is False or b is False:
                    return self._false
                if a is True:
                    return right
                if b is True:
                    return left
            case BinOp.OR:
                if a is True or b is True:
                    return self._true
                if a is False:
                    return right
                if b is False:
                    return left
            case BinOp.IMPLIES:
                if a is False or b is True:
                    return self._true
                if a is True:
                    return right
                if b is False:
                    return self._not(left)
            case BinOp.IFF:
                if a is not None and b is not None:
                    return self._const(a == b)
                if a is not None:
                    return right if a else self._not(right)
                if b is not None:
                    return left if b else self._not(left)
            case _:
                assert_never(op)
        return self._node((_BIN, op, left, right), True,
                          self._support[left] | self._support[right])

    def _compare(self, op: CmpOp, left: int, right: int) -> int:
        a = self._value(left)
        b = self._value(right)
        if a is not None and b is not None:
            match op:
                case CmpOp.EQ:
                    return self._const(a == b)
                case CmpOp.NE:
                    return self._const(a != b)
                case CmpOp.LT:
                    return self._const(a < b)
                case CmpOp.LE:
                    return self._const(a <= b)
                case CmpOp.GT:
                    return self._const(a > b)
                case CmpOp.GE:
                    return self._const(a >= b)
                case _:
                    assert_never(op)
        return self._node((_CMP, op, left, right), True,
                          self._support[left] | self._support[right])

    def _arith(self, op: ArithOp, left: int, right: int) -> int:
        a = self._value(left)
        b = self._value(right)
        if a is not None and b is not None:
            match op:
                case ArithOp.ADD:
                    return self._const(int(a) + int(b))
                case ArithOp.SUB:
                    return self._const(int(a) - int(b))
                case _:
                    assert_never(op)
        return self._node((_ARITH, op, left, right), False,
                          self._support[left] | self._support[right])


def _builder(compiled: int | Builder) -> Builder:
    if isinstance(compiled, int):
        node = compiled
        return lambda current: node
    return compiled


def _int(item: object) -> int:
    assert type(item) is int
    return item
