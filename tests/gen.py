"""Hypothesis strategies for random small GR(1) specs, built directly as ``GR1Spec`` objects.

Every formula uses core nodes only (see ``mtdra.spec.ast``) and respects the section rules:
env init reads current env values; sys init current values; env safety current values and next
env values; sys safety and both liveness sections anything (``moore=True``: sys safety reads no
next env value, as Moore semantics requires). Integer terms mix variables, small constants and
``+``/``-`` (over unbounded integers, so ``x' = x + 1`` can be false at the top of the domain).

Sizes are kept small so that the brute-force solver in ``mtdra.verify.explicit_solver`` stays fast:
``max_env_bits`` and ``max_sys_bits`` bound the bits each side uses (a bool is 1 bit, 0..2 and
1..3 are 2 bits, 0..4 is 3 bits).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from hypothesis import strategies as st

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
    Owner,
    Side,
)
from mtdra.spec.gr1spec import GR1Part, GR1Spec, Kind, Variable

Draw = Callable[[st.SearchStrategy[Any]], Any]

# (lo, hi, is_bool, bits)
_KINDS = ((0, 1, True, 1), (0, 2, False, 2), (1, 3, False, 2), (0, 4, False, 3))


@dataclass(frozen=True)
class Scope:
    """The variables a formula may read now and in the next step."""

    current: tuple[Variable, ...]
    following: tuple[Variable, ...]

    def bools(self, primed: bool) -> list[Variable]:
        return [v for v in (self.following if primed else self.current) if v.is_bool]

    def ints(self, primed: bool) -> list[Variable]:
        return [v for v in (self.following if primed else self.current) if not v.is_bool]


@st.composite
def variables(draw: Draw, owner: Owner, max_bits: int, prefix: str) -> tuple[Variable, ...]:
    """Variables of one side using 1..max_bits bits in all."""
    budget = draw(st.integers(1, max_bits))
    result: list[Variable] = []
    used = 0
    while used < budget:
        lo, hi, is_bool, bits = draw(st.sampled_from([k for k in _KINDS if k[3] <= budget - used]))
        result.append(Variable(f"{prefix}{len(result)}", owner, lo, hi, is_bool))
        used += bits
    return tuple(result)


# Choice lists put variables first and constants last: hypothesis shrinks towards the first
# entry, and constant formulas make dull games.


def _int_term(draw: Draw, scope: Scope, depth: int, under_next: bool) -> Expr:
    choices: list[str] = []
    if scope.ints(False) and not under_next:
        choices.append("var")
    if scope.ints(True):
        choices.append("next")
    if depth > 0:
        choices.append("arith")
    choices.append("const")
    match draw(st.sampled_from(choices)):
        case "const":
            return IntConst(draw(st.integers(-1, 5)))
        case "var":
            return Name(draw(st.sampled_from(scope.ints(False))).name)
        case "next":
            name = Name(draw(st.sampled_from(scope.ints(True))).name)
            return name if under_next else Next(name)
        case _:
            op = draw(st.sampled_from([ArithOp.ADD, ArithOp.SUB]))
            left = _int_term(draw, scope, depth - 1, under_next)
            right = _int_term(draw, scope, depth - 1, under_next)
            return Arith(op, left, right)


def _atom(draw: Draw, scope: Scope, under_next: bool) -> Expr:
    choices: list[str] = []
    if scope.bools(False) and not under_next:
        choices += ["var", "var"]
    if scope.bools(True):
        choices += ["next", "next"]
    if scope.ints(False) or scope.ints(True):
        choices += ["compare", "compare"]
    choices.append("const")
    match draw(st.sampled_from(choices)):
        case "const":
            return BoolConst(draw(st.booleans()))
        case "var":
            return Name(draw(st.sampled_from(scope.bools(False))).name)
        case "next":
            name = Name(draw(st.sampled_from(scope.bools(True))).name)
            return name if under_next else Next(name)
        case _:
            op = draw(st.sampled_from(list(CmpOp)))
            return Compare(
                op,
                _int_term(draw, scope, 1, under_next),
                _int_term(draw, scope, 1, under_next),
            )


def _formula(draw: Draw, scope: Scope, depth: int, under_next: bool = False) -> Expr:
    kinds = ["atom", "atom"]
    if depth > 0:
        kinds += ["not", "binary", "binary", "iff-compare"]
        if scope.following and not under_next:
            kinds.append("next-of")
    match draw(st.sampled_from(kinds)):
        case "atom":
            return _atom(draw, scope, under_next)
        case "not":
            return Not(_formula(draw, scope, depth - 1, under_next))
        case "binary":
            op = draw(st.sampled_from(list(BinOp)))
            return Binary(
                op,
                _formula(draw, scope, depth - 1, under_next),
                _formula(draw, scope, depth - 1, under_next),
            )
        case "iff-compare":
            # = and != between two truth values.
            op = draw(st.sampled_from([CmpOp.EQ, CmpOp.NE]))
            return Compare(
                op,
                _formula(draw, scope, depth - 1, under_next),
                _formula(draw, scope, depth - 1, under_next),
            )
        case _:
            # Next of a compound formula: its names are all read in the next step.
            inner = Scope(current=(), following=scope.following)
            return Next(_formula(draw, inner, depth - 1, under_next=True))


def formulas(scope: Scope, depth: int = 2) -> st.SearchStrategy[Expr]:
    """Boolean core formulas reading only what ``scope`` allows."""

    @st.composite
    def build(draw: Draw) -> Expr:
        return _formula(draw, scope, depth)

    return build()


@st.composite
def gr1_specs(
    draw: Draw,
    max_env_bits: int = 3,
    max_sys_bits: int = 3,
    moore: bool = False,
    max_liveness: int = 3,
    min_sys_liveness: int = 0,
) -> GR1Spec:
    """A random GR1Spec; with ``moore`` its system safety reads no next environment value.
    Each liveness section has 0..max_liveness parts (the system's at least min_sys_liveness)."""
    env = draw(variables(Owner.ENV, max_env_bits, "e"))
    sys = draw(variables(Owner.SYS, max_sys_bits, "s"))
    every = env + sys
    sections: Sequence[tuple[Side, Kind, Scope, int, int]] = (
        (Side.ASSUME, Kind.INIT, Scope(env, ()), 0, 1),
        (Side.GUARANTEE, Kind.INIT, Scope(every, ()), 0, 1),
        (Side.ASSUME, Kind.SAFETY, Scope(every, env), 0, 2),
        (Side.GUARANTEE, Kind.SAFETY, Scope(every, sys if moore else every), 0, 2),
        (Side.ASSUME, Kind.LIVENESS, Scope(every, every), 0, max_liveness),
        (Side.GUARANTEE, Kind.LIVENESS, Scope(every, every), min_sys_liveness, max_liveness),
    )
    parts: list[GR1Part] = []
    for side, kind, scope, least, most in sections:
        for _ in range(draw(st.integers(least, max(least, most)))):
            named = draw(st.booleans())
            name = f"{side.value[0]}{kind.value[0]}{len(parts)}" if named else None
            parts.append(GR1Part(side, kind, name, draw(formulas(scope))))
    return GR1Spec("random", every, tuple(parts))
