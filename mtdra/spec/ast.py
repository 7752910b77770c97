"""The abstract syntax of mtdra specifications.

Nodes are frozen, slotted dataclasses. Source spans are kept on every node but do not take part
in equality, so ``parse(print(tree)) == tree`` compares structure only.

Two layers use these classes:

* the **surface** tree, as parsed: it may contain array indexing (``Index``), bounded
  quantifiers (``Quantifier``), tuples, references to ``define`` macros and the temporal
  operators ``G``, ``F``, ``U``;
* the **core** formulas of a checked ``GR1Spec`` (see ``mtdra.spec.gr1spec``): only
  ``BoolConst``, ``IntConst``, ``Name`` (a scalar variable; array elements are flattened to
  names such as ``a[2][3]``), ``Next``, ``Not``, ``Binary``, ``Compare`` and ``Arith``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import assert_never

from mtdra.errors import Span


class BinOp(Enum):
    """Boolean connectives, from the loosest to the tightest."""

    IFF = "<->"
    IMPLIES = "->"
    OR = "|"
    AND = "&"


class CmpOp(Enum):
    EQ = "="
    NE = "!="
    LT = "<"
    LE = "<="
    GT = ">"
    GE = ">="


class ArithOp(Enum):
    ADD = "+"
    SUB = "-"


class TempOp(Enum):
    """Unary temporal operators. ``X`` (next) has its own node, ``Next``."""

    ALWAYS = "G"
    EVENTUALLY = "F"


class QuantKind(Enum):
    FORALL = "forall"
    EXISTS = "exists"


class Owner(Enum):
    ENV = "env"
    SYS = "sys"


class Side(Enum):
    ASSUME = "assume"
    GUARANTEE = "guarantee"


@dataclass(frozen=True, slots=True)
class BoolConst:
    """``true`` or ``false``."""

    value: bool
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class IntConst:
    """An integer literal (negative when written with a minus sign)."""

    value: int
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Name:
    """A variable, a define or a quantified index; in core formulas always a scalar variable."""

    name: str
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Index:
    """An array element ``base[i][j]``; indices are compile-time integer expressions."""

    base: Name
    indices: tuple[Expr, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Next:
    """The next-step value of a formula or term: ``x'``, ``X f``, ``next(f)``, ``◯f``."""

    arg: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Not:
    """``!f``."""

    arg: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Binary:
    """A boolean connective: ``f & g``, ``f | g``, ``f -> g``, ``f <-> g``."""

    op: BinOp
    left: Expr
    right: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Compare:
    """A comparison of two terms (or, with ``=`` and ``!=``, of two formulas)."""

    op: CmpOp
    left: Expr
    right: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Arith:
    """``t + u`` or ``t - u``, over the unbounded integers."""

    op: ArithOp
    left: Expr
    right: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Temporal:
    """``G f`` (``[]f``) or ``F f`` (``<>f``)."""

    op: TempOp
    arg: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Until:
    """``f U g``."""

    left: Expr
    right: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Tuple:
    """``(e1, e2, ...)``, allowed only on both sides of ``=`` and ``!=``."""

    items: tuple[Expr, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Binder:
    """``i in lo..hi`` inside a quantifier."""

    name: str
    lo: Expr
    hi: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Quantifier:
    """``forall i in 1..6, j in 1..8 if guard: body``, expanded when the spec is checked."""

    kind: QuantKind
    binders: tuple[Binder, ...]
    guard: Expr | None
    body: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


Expr = (
    BoolConst | IntConst | Name | Index | Next | Not | Binary | Compare | Arith | Temporal | Until
    | Tuple | Quantifier
)


def children(e: Expr) -> tuple[Expr, ...]:
    """The operands of a node, left to right (a quantifier's bounds, guard, then body)."""
    # The common node types first, without the match: this runs for every node of every part.
    if isinstance(e, Name | BoolConst | IntConst):
        return ()
    if isinstance(e, Binary | Compare | Arith | Until):
        return (e.left, e.right)
    if isinstance(e, Not | Next | Temporal):
        return (e.arg,)
    match e:
        case Index(base=base, indices=indices):
            return (base, *indices)
        case Tuple(items=items):
            return items
        case Quantifier(binders=binders, guard=guard, body=body):
            bounds = tuple(x for b in binders for x in (b.lo, b.hi))
            return (*bounds, *(() if guard is None else (guard,)), body)
        case _:
            assert_never(e)


def with_children(e: Expr, kids: Sequence[Expr]) -> Expr:
    """``e`` with its operands replaced by ``kids``, given in the order of :func:`children`."""
    if isinstance(e, Binary | Compare | Arith | Until):
        return replace(e, left=kids[0], right=kids[1])
    if isinstance(e, Not | Next | Temporal):
        return replace(e, arg=kids[0])
    match e:
        case Name() | BoolConst() | IntConst():
            return e
        case Index():
            base = kids[0]
            assert isinstance(base, Name)
            return replace(e, base=base, indices=tuple(kids[1:]))
        case Tuple():
            return replace(e, items=tuple(kids))
        case Quantifier(binders=binders, guard=guard):
            bounds = iter(kids)
            new_binders = tuple(replace(b, lo=next(bounds), hi=next(bounds)) for b in binders)
            new_guard = None if guard is None else next(bounds)
            return replace(e, binders=new_binders, guard=new_guard, body=next(bounds))
        case _:
            assert_never(e)


def middle(start: int, stop: int) -> int:
    """Where a balanced tree over positions ``start .. stop - 1`` splits. Every tree of terms
    (:func:`balanced`, and the expander's trees of a quantifier's segments) splits here, so a
    formula has the same shape however it was made."""
    return start + (stop - start) // 2


def balanced(op: BinOp, terms: Sequence[Expr], span: Span | None = None) -> Expr:
    """``terms`` (at least one) joined with ``op`` as a balanced tree, split at
    :func:`middle`, so that thousands of terms give a formula of logarithmic depth. Every node
    gets ``span``; without one, each node's span runs from its first operand's start to its
    last operand's end."""
    return _balanced_range(op, terms, 0, len(terms), span)


def _balanced_range(op: BinOp, terms: Sequence[Expr], start: int, stop: int,
                    span: Span | None) -> Expr:
    if stop - start == 1:
        return terms[start]
    split = middle(start, stop)
    left = _balanced_range(op, terms, start, split, span)
    right = _balanced_range(op, terms, split, stop, span)
    own = span
    if own is None:
        first, last = left.span, right.span
        if first is not None and last is not None:
            own = Span(first.line, first.col, last.end_line, last.end_col)
    return Binary(op, left, right, own)


def names_in(expr: Expr) -> tuple[str, ...]:
    """The distinct names read anywhere in ``expr``, in order of first appearance."""
    names: dict[str, None] = {}
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, Name):
            names[node.name] = None
        else:
            stack.extend(reversed(children(node)))
    return tuple(names)


@dataclass(frozen=True, slots=True)
class BoolType:
    """The type ``bool``."""

    span: Span | None = field(default=None, compare=False, repr=False)


Bound = int | Expr
"""A bound of an integer type or an array dimension, as written. A bound written as an integer
literal (``3``, ``-1``, also ``(3)``) is that ``int``, never an ``IntConst``; any other bound is
the expression (``N``, ``N - 1``), which the checker evaluates to an integer. Keeping literals
as ``int`` gives each bound one surface tree, so that printing and parsing are inverse."""


@dataclass(frozen=True, slots=True)
class IntType:
    """The type ``lo..hi``."""

    lo: Bound
    hi: Bound
    span: Span | None = field(default=None, compare=False, repr=False)


VarType = BoolType | IntType


@dataclass(frozen=True, slots=True)
class Dim:
    """One array dimension ``[lo..hi]``."""

    lo: Bound
    hi: Bound
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Declarator:
    """One declared name, with its array dimensions: ``p[1..3]``."""

    name: str
    dims: tuple[Dim, ...] = ()
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class VarDecl:
    """``env a, b : bool`` or ``sys p[1..3] : 0..47``; ``type`` is None when left out (bool)."""

    owner: Owner
    names: tuple[Declarator, ...]
    type: VarType | None
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Define:
    """``define name := body``, a macro."""

    name: str
    body: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Part:
    """``assume [name:] formula`` or ``guarantee [name:] formula``."""

    side: Side
    name: str | None
    formula: Expr
    span: Span | None = field(default=None, compare=False, repr=False)


Statement = VarDecl | Define | Part


@dataclass(frozen=True, slots=True)
class Spec:
    """A whole specification: its optional ``spec NAME`` and its statements in order."""

    name: str | None
    statements: tuple[Statement, ...]
    span: Span | None = field(default=None, compare=False, repr=False)
