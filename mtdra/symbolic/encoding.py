"""Binary encoding of a specification's variables as BDD variables.

Encoding (the documented default, see docs/semantics.md):

* a boolean variable ``b`` is one BDD variable named ``b``; its next-step copy is ``b'``;
* an integer variable ``p : lo..hi`` is encoded by the binary digits of ``p - lo``, most
  significant first, named ``p.k`` for the digit of weight ``2**k`` (``p.2, p.1, p.0``), with
  next-step copies ``p.k'``. Codes above ``hi - lo`` are *out of domain*: :meth:`VarTable.domain`
  excludes them, and the game builder conjoins it to the initial condition and to both the current
  and the next side of each transition relation.

Variable order: the specification's declaration order, each variable's digits most significant
first, and every BDD variable immediately followed by its next-step copy
(``x_0, x_0', x_1, x_1', ...``). Dynamic reordering is off unless the manager was made with it.
The alternative order ``"index"`` (see :func:`variable_order`) puts array elements with equal
indices next to each other (``d[1][1], a[1][1], d[1][2], ...``), which keeps relations between
arrays such as "some cell holds both players" linear instead of exponential.
The order ``"related"`` (the default of ``build_game`` and ``mtdra synth``) is the index order in
which the digits of integers compared with each other in the spec, at most three together,
alternate (``d1r.4, ar.4, d1r.3, ar.3, …``; see ``mtdra.symbolic.order``).

Valuations are ``dict[str, bool | int]`` from variable names to values (``bool`` for booleans,
``int`` for integers). "Smallest" means lexicographically smallest: variables in the order given
(callers pass spec order), each variable's values ascending, ``False < True``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from enum import StrEnum

from mtdra.bdd import Manager, Node
from mtdra.errors import InputError
from mtdra.spec.gr1spec import Variable
from mtdra.symbolic.order import width_groups

Value = bool | int
Valuation = dict[str, Value]

PRIME = "'"


class Order(StrEnum):
    """The BDD variable orders that :func:`variable_order` knows."""

    RELATED = "related"
    DECLARATION = "declaration"
    INDEX = "index"
    INTERLEAVE = "interleave"


def variable_order(variables: Sequence[Variable], order: str = "declaration") -> list[Variable]:
    """The BDD declaration order of ``variables``: ``"declaration"`` keeps it; ``"index"``
    sorts by array indices (scalars first), ties in declaration order; ``"interleave"`` is the
    index order whose integer variables of equal width also have their digits interleaved
    (``VarTable(interleave=True)``); ``"related"`` is the index order whose integers compared
    with each other in the spec have their digits interleaved (``mtdra.symbolic.order``, passed
    as ``VarTable(groups=...)``). Raises ``InputError`` for another name."""
    if order == "declaration":
        return list(variables)
    if order in ("index", "interleave", "related"):
        return [v for _, v in sorted(enumerate(variables),
                                     key=lambda item: (_indices(item[1].name), item[0]))]
    raise InputError(
        f"unknown variable order {order!r}", hint=f"choose one of: {', '.join(Order)}"
    )


def _indices(name: str) -> tuple[int, ...]:
    found = re.findall(r"\[(-?\d+)\]", name)
    return tuple(int(k) for k in found)


def _digit_order(digits: dict[str, tuple[str, ...]], variables: Sequence[Variable],
                 groups: Sequence[Sequence[str]]) -> list[str]:
    """The digits of ``variables`` in BDD order. Each group of integer variables is placed
    where its first member stands; its digits alternate by weight, most significant first
    (``x.2, y.2, x.1, y.1, …``; a narrower member joins at its own top digit), so that
    comparisons and sums between the members, such as the attacker's and the defender's rows,
    stay small. Variables in no group keep their digits together."""
    group_of: dict[str, int] = {}
    for k, members in enumerate(groups):
        for name in members:
            group_of[name] = k
    position = {v.name: k for k, v in enumerate(variables)}
    result: list[str] = []
    placed: set[int] = set()
    for v in variables:
        group = group_of.get(v.name)
        if group is None:
            result.extend(digits[v.name])
        elif group not in placed:
            placed.add(group)
            members = sorted(groups[group], key=position.__getitem__)
            width = max(len(digits[name]) for name in members)
            for weight in reversed(range(width)):
                for name in members:
                    own = digits[name]
                    if weight < len(own):
                        result.append(own[len(own) - 1 - weight])
    return result


def _digit_names(variable: Variable) -> tuple[str, ...]:
    if variable.is_bool:
        return (variable.name,)
    return tuple(f"{variable.name}.{k}" for k in reversed(range(variable.bits)))


class VarTable:
    """The BDD variables of a list of specification variables, declared in a fresh manager.

    ``variables`` is the spec order (used for valuations); ``bdd_order`` (default: the same)
    is the order in which digits are declared, each followed by its next-step copy. The digits
    of each group of integer variables in ``groups`` are interleaved (see ``_digit_order``);
    ``interleave`` makes the groups the integers of equal width instead. All
    methods that take a variable name raise ``KeyError`` for a name not in the table.
    """

    def __init__(
        self,
        manager: Manager,
        variables: Sequence[Variable],
        bdd_order: Sequence[Variable] | None = None,
        interleave: bool = False,
        groups: Sequence[Sequence[str]] = (),
    ) -> None:
        self.manager = manager
        self.variables: tuple[Variable, ...] = tuple(variables)
        self._by_name: dict[str, Variable] = {v.name: v for v in self.variables}
        self._digits: dict[str, tuple[str, ...]] = {}
        order: list[str] = []
        for variable in self.variables:
            self._digits[variable.name] = _digit_names(variable)
        declared = self.variables if bdd_order is None else tuple(bdd_order)
        if interleave:
            groups = width_groups([(v.name, v.bits) for v in declared if not v.is_bool])
        for digit in _digit_order(self._digits, declared, groups):
            order.extend((digit, digit + PRIME))
        manager.declare(*order)
        self.order: tuple[str, ...] = tuple(order)
        self._prime_map = {d: d + PRIME for d in order[0::2]}
        self._unprime_map = {d + PRIME: d for d in order[0::2]}
        self._domains: dict[tuple[str, bool], Node] = {}
        self._values: dict[tuple[str, bool], dict[int, Node]] = {}

    # -- names --------------------------------------------------------------------------------

    def variable(self, name: str) -> Variable:
        return self._by_name[name]

    def has(self, name: str) -> bool:
        return name in self._by_name

    def digits(self, name: str, primed: bool = False) -> tuple[str, ...]:
        """The BDD variable names of ``name``, most significant digit first."""
        digits = self._digits[name]
        return tuple(d + PRIME for d in digits) if primed else digits

    def digit_names(self, variables: Iterable[Variable], primed: bool = False) -> list[str]:
        return [d for v in variables for d in self.digits(v.name, primed)]

    # -- building blocks ----------------------------------------------------------------------

    def var(self, name: str, primed: bool = False) -> Node:
        """The BDD of a boolean variable (or of its next-step copy)."""
        (digit,) = self.digits(name, primed)
        return self.manager.var(digit)

    def eq(self, name: str, value: int, primed: bool = False) -> Node:
        """``name = value``; false for a value outside the variable's domain."""
        variable = self._by_name[name]
        if not variable.lo <= value <= variable.hi:
            return self.manager.false
        code = value - variable.lo
        result = self.manager.true
        digits = self.digits(name, primed)
        for k, digit in enumerate(digits):
            bit = (code >> (len(digits) - 1 - k)) & 1
            literal = self.manager.var(digit)
            result &= literal if bit else ~literal
        return result

    def values(self, name: str, primed: bool = False) -> dict[int, Node]:
        """``{v: name = v}`` over the variable's domain, in ascending order; made once per
        variable and copy (the compiler asks for it at every occurrence of the variable)."""
        key = (name, primed)
        if key not in self._values:
            variable = self._by_name[name]
            # The conditions of the codes, most significant digit first: each digit splits
            # every prefix in two, one conjunction each, in place of one per digit and code.
            prefixes = [self.manager.true]
            for digit in self.digits(name, primed):
                literal = self.manager.var(digit)
                prefixes = [p & bit for p in prefixes for bit in (~literal, literal)]
            self._values[key] = {variable.lo + code: prefixes[code]
                                 for code in range(variable.size)}
        return self._values[key]

    def domain(self, variables: Iterable[Variable], primed: bool = False) -> Node:
        """Conjunction of ``lo <= v <= hi`` over the given variables (code ≤ hi - lo)."""
        result = self.manager.true
        for variable in variables:
            key = (variable.name, primed)
            if key not in self._domains:
                self._domains[key] = self._code_at_most(
                    self.digits(variable.name, primed), variable.size - 1
                )
            result &= self._domains[key]
        return result

    def _code_at_most(self, digits: Sequence[str], bound: int) -> Node:
        # Built from the least significant digit up: "code <= bound" for the digits seen so far.
        result = self.manager.true
        width = len(digits)
        for k in range(width):
            literal = self.manager.var(digits[width - 1 - k])
            # A 1 in the bound lets a 0 here win outright; a 0 in the bound forbids a 1 here.
            result = (~literal | result) if (bound >> k) & 1 else (~literal & result)
        return result

    def prime(self, node: Node) -> Node:
        """Rename every current-state variable to its next-step copy (node must not use primes)."""
        return self.manager.let(self._prime_map, node)

    def unprime(self, node: Node) -> Node:
        """Rename next-step copies to current-state variables (node must use no current ones)."""
        return self.manager.let(self._unprime_map, node)

    # -- valuations ---------------------------------------------------------------------------

    def assignment(self, values: Mapping[str, Value], primed: bool = False) -> dict[str, bool]:
        """The digit assignment of a valuation; values must lie in their domains."""
        bits: dict[str, bool] = {}
        for name, value in values.items():
            variable = self._by_name[name]
            digits = self.digits(name, primed)
            code = int(value) - variable.lo
            if not 0 <= code < variable.size:
                raise ValueError(f"value {value!r} of {name!r} is outside {variable.type_text()}")
            for k, digit in enumerate(digits):
                bits[digit] = bool((code >> (len(digits) - 1 - k)) & 1)
        return bits

    def cube(self, values: Mapping[str, Value], primed: bool = False) -> Node:
        """The conjunction ``v = values[v]`` over the given variables."""
        return self.manager.cube(self.assignment(values, primed))

    def restrict(self, node: Node, values: Mapping[str, Value], primed: bool = False) -> Node:
        """Substitute the given values (the cofactor of ``node``)."""
        if not values:
            return node
        return self.manager.let(self.assignment(values, primed), node)

    def _project(self, node: Node, digits: Sequence[str]) -> Node:
        keep = set(digits)
        others = [d for d in self.manager.support(node) if d not in keep]
        return self.manager.exist(others, node) if others else node

    def pick(
        self, node: Node, variables: Sequence[Variable], primed: bool = False
    ) -> Valuation | None:
        """The smallest in-domain valuation of ``variables`` that some extension makes ``node``
        true, or None if there is none."""
        digits = self.digit_names(variables, primed)
        current = self._project(node & self.domain(variables, primed), digits)
        if current == self.manager.false:
            return None
        bits: dict[str, bool] = {}
        for digit in digits:
            low = self.manager.let({digit: False}, current)
            if low != self.manager.false:
                bits[digit], current = False, low
            else:
                bits[digit], current = True, self.manager.let({digit: True}, current)
        return self._decode(bits, variables, primed)

    def enumerate(
        self, node: Node, variables: Sequence[Variable], primed: bool = False
    ) -> Iterator[Valuation]:
        """Every in-domain valuation of ``variables`` that some extension makes ``node`` true,
        in ascending order (see the module docstring)."""
        digits = self.digit_names(variables, primed)
        start = self._project(node & self.domain(variables, primed), digits)
        for bits in self._walk(digits, 0, start, {}):
            yield self._decode(bits, variables, primed)

    def _walk(
        self, digits: Sequence[str], index: int, current: Node, bits: dict[str, bool]
    ) -> Iterator[dict[str, bool]]:
        # A method, not a nested closure: a self-referencing closure holding BDD nodes would
        # form a reference cycle, and dd.autoref complains when a cycle outlives its manager.
        if current == self.manager.false:
            return
        if index == len(digits):
            yield dict(bits)
            return
        digit = digits[index]
        for bit in (False, True):
            bits[digit] = bit
            yield from self._walk(digits, index + 1, self.manager.let({digit: bit}, current), bits)
        del bits[digit]

    def _decode(
        self, bits: Mapping[str, bool], variables: Sequence[Variable], primed: bool
    ) -> Valuation:
        values: Valuation = {}
        for variable in variables:
            code = 0
            for digit in self.digits(variable.name, primed):
                code = 2 * code + int(bits[digit])
            values[variable.name] = bool(code) if variable.is_bool else variable.lo + code
        return values
