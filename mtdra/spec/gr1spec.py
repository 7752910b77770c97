"""The checked form of a specification: scalar variables and classified GR(1) parts.

A ``GR1Spec`` is what every later stage reads (solver, verifier, exporters). Its formulas are
*core* formulas (see ``mtdra.spec.ast``): quantifiers, arrays and defines are expanded away,
array elements are scalar variables named like ``a[2][3]``, and the temporal wrappers are
stripped off:

* an **init** part is a formula over current values, no ``Next``;
* a **safety** part ``G φ`` is stored as ``φ``, which may use ``Next`` (not nested);
* a **liveness** part ``G F φ`` is stored as ``φ``; like Slugs we allow ``Next`` in it, so it is
  read as a predicate of a transition (for a formula without ``Next``, of the state it leaves).

The game is ``φd → φa`` with φd the assumptions (the environment) and φa the guarantees
(the system), as in Bloem et al. 2012.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from mtdra.errors import Span
from mtdra.spec.ast import Expr, Owner, Side


class Kind(Enum):
    INIT = "init"
    SAFETY = "safety"
    LIVENESS = "liveness"


@dataclass(frozen=True, slots=True)
class Variable:
    """A scalar variable. Booleans have ``is_bool`` set and the domain 0..1 (false, true)."""

    name: str
    owner: Owner
    lo: int
    hi: int
    is_bool: bool
    auxiliary: bool = False
    """True for memory the checker added (the rewrite of nested reachability guarantees)."""

    @property
    def size(self) -> int:
        return self.hi - self.lo + 1

    @property
    def bits(self) -> int:
        """Number of binary digits used to encode ``value - lo``."""
        return max(1, (self.size - 1).bit_length())

    def values(self) -> range:
        return range(self.lo, self.hi + 1)

    def type_text(self) -> str:
        return "bool" if self.is_bool else f"{self.lo}..{self.hi}"


@dataclass(frozen=True, slots=True)
class GR1Part:
    """One conjunct of the GR(1) form: its side, its kind and its core formula."""

    side: Side
    kind: Kind
    name: str | None
    formula: Expr
    span: Span | None = field(default=None, compare=False)
    note: str | None = field(default=None, compare=False)
    """Where the part came from when the checker wrote it (the nested-reach rewrite)."""


@dataclass(frozen=True, slots=True)
class GR1Spec:
    """A checked specification: its scalar variables and its parts in the GR(1) form."""

    name: str | None
    variables: tuple[Variable, ...]
    parts: tuple[GR1Part, ...]
    source: str = field(default="", compare=False)
    filename: str | None = field(default=None, compare=False)

    def variable(self, name: str) -> Variable:
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(name)

    def owned(self, owner: Owner) -> tuple[Variable, ...]:
        return tuple(v for v in self.variables if v.owner is owner)

    @property
    def env_vars(self) -> tuple[Variable, ...]:
        return self.owned(Owner.ENV)

    @property
    def sys_vars(self) -> tuple[Variable, ...]:
        return self.owned(Owner.SYS)

    def formulas(self, side: Side, kind: Kind) -> tuple[Expr, ...]:
        return tuple(p.formula for p in self.parts if p.side is side and p.kind is kind)

    def parts_of(self, side: Side, kind: Kind) -> tuple[GR1Part, ...]:
        return tuple(p for p in self.parts if p.side is side and p.kind is kind)

    # The six components, named as in the GR(1) literature.
    @property
    def env_init(self) -> tuple[Expr, ...]:
        return self.formulas(Side.ASSUME, Kind.INIT)

    @property
    def env_safety(self) -> tuple[Expr, ...]:
        return self.formulas(Side.ASSUME, Kind.SAFETY)

    @property
    def env_liveness(self) -> tuple[Expr, ...]:
        return self.formulas(Side.ASSUME, Kind.LIVENESS)

    @property
    def sys_init(self) -> tuple[Expr, ...]:
        return self.formulas(Side.GUARANTEE, Kind.INIT)

    @property
    def sys_safety(self) -> tuple[Expr, ...]:
        return self.formulas(Side.GUARANTEE, Kind.SAFETY)

    @property
    def sys_liveness(self) -> tuple[Expr, ...]:
        return self.formulas(Side.GUARANTEE, Kind.LIVENESS)


class Semantics(Enum):
    """Who sees whom within one step of the game (see docs/semantics.md).

    MEALY (default, as Slugs): the environment picks its next values first; the system sees them
    and answers. MOORE: the system commits to its next values without seeing the environment's.
    """

    MEALY = "mealy"
    MOORE = "moore"


class InitMode(Enum):
    """How the initial states are quantified.

    FORALL_EXISTS (default, as Slugs): for every initial environment valuation allowed by the
    assumptions, the system can pick an initial valuation that satisfies its guarantees and wins.
    FORALL_FORALL (Slugs' ``--sysInitRoboticsSemantics``): every joint valuation allowed by both
    init parts must be winning. EXISTS_FORALL: one system valuation wins against every initial
    environment valuation. EXISTS_EXISTS: some joint initial valuation is winning.
    """

    FORALL_EXISTS = "forall-exists"
    FORALL_FORALL = "forall-forall"
    EXISTS_FORALL = "exists-forall"
    EXISTS_EXISTS = "exists-exists"
