"""Mutually exclusive booleans solved as one integer each.

The paper writes positions one proposition per cell (``a[i][j]``: the attacker is in cell
(i, j)) and adds "singularity" constraints: in every step exactly one of them is true. Solved as
written, each vehicle costs one BDD variable per cell (48 on the 6 x 8 grid) instead of six
binary digits. This module finds such groups and compresses the spec, each group encoded as
one integer; the pipeline (``mtdra.gr1.pipeline``) solves the compressed game and writes its
results back in the original variables (``mtdra.gr1.writeback``), so that the user sees no
difference.

**Groups.** A candidate is the set of boolean variables of one owner that share an array base
name (``a[1][1]``, ``a[1][2]``, ... have base ``a``), with at least :data:`MIN_MEMBERS` members.
It is kept only if both hold (:func:`find_groups`):

(a) the safety parts of its owner's side (assumptions for an environment group, guarantees for
    a system group) force "exactly one member true" on every next state: the top-level
    conjuncts of those parts that read nothing but the group's next values, taken together,
    imply exactly-one of the next values;
(b) every initial state has exactly one member true: for an environment group θe implies it,
    for a system group θe ∧ θs implies it (θe, θs: the conjunctions of the init parts).

Both are decided with a small BDD of just those conjuncts and the exactly-one constraint, never
the whole transition relation.

**Why the game does not change.** Call a state *exclusive* when every group has exactly one
member true, and let h map a valuation of the compressed spec to the exclusive valuation of the
original (code k of a group: its member k true, the others false). Every formula of the
compressed spec means at s what the original formula means at h(s), because ``a[i][j]`` was
replaced by ``a = k``. From an exclusive state every move that keeps the rules leads to an
exclusive state: the environment cannot pick a non-exclusive next value without breaking its
own safety assumption (a), and the system cannot without breaking its guarantee (a). So
ρe, ρs and the goals, evaluated from exclusive states on legal moves, see only exclusive
states, where they agree with the compressed game through h. Both controllable predecessors
(Mealy ``∀x'. ρe → ∃y'. ρs ∧ T``, Moore ``∃y'. ∀x'. ρe → ρs ∧ T``) and the environment's dual
therefore give, at an exclusive state, the value the compressed game gives at its preimage;
by induction over the iterates of the fixpoints, the winning region and every ring, restricted
to exclusive states, are the images of the compressed ones. (A move that breaks a rule is
handled alike in both games: an illegal x' is ignored, an illegal y' is never chosen, and a
code outside 0..n-1 is as illegal as a non-exclusive value.) A conjunct of (a) that exactly-one
alone implies (a singularity constraint) is true at every exclusive state, so the compressed
spec writes it as ``true``; the integer's domain says the same.

**Initial states, per init mode.** The solver looks only at initial states in θe (environment
part) and θe ∧ θs (joint), and (b) makes all of them exclusive:

* forall-exists: every environment start in θe must be answered by some system start with θs;
  the environment starts are exclusive by (b); the system picks its start, but every start it
  may pick (θs, given a θe start) is exclusive by (b) for system groups, so it cannot escape to
  a non-exclusive start the compressed game has no name for;
* forall-forall: every joint start in θe ∧ θs must win, and θe ∧ θs is empty in both games
  alike; both are exclusive by (b) (θe alone also decides the "θe satisfiable" case, so an
  environment group needs θe, not θe ∧ θs, to imply exactly-one);
* exists-forall: one system start y0 with θs for every θe start; the environment starts are
  exclusive, and a y0 that works for some θe start satisfies θe ∧ θs, so it is exclusive (if θe
  is empty both games are trivially realizable);
* exists-exists: some start in θe ∧ θs ∧ W, exclusive by (b).

The requirement (b) is the same for the four modes; where it cannot be proved (say the system
may choose its start freely), the group is left as booleans and solved as written.

**Same choices as the plain solver.** Codes run against the spec order: the last member in
spec order has code 0, the first has code n-1 (``ExclusiveGroup.members`` lists them by code).
Comparing exclusive valuations lexicographically with false < true, the one whose true member
comes later is smaller, so ascending codes are ascending valuations. The strategy extraction
picks the smallest answers and orders states and transitions by their values; with this
numbering, and a group whose members stand together in the spec (as declared arrays do), it
makes the same choices in both games, and the expanded strategy is the one the plain solver
writes for the original spec (``SolverOptions(exclusive=False)``).
``mtdra.gr1.writeback.expand_strategy`` renumbers the states in the file's documented order
(breadth first from the sorted initial states, inputs ascending) in any case, so the file is
canonical even when the choices differ.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from mtdra.spec.ast import (
    Arith,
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
from mtdra.symbolic import Compiler, Manager, Node, VarTable, exactly_one, make_manager

MIN_MEMBERS = 3
"""The smallest group worth an integer: with two members the booleans are as cheap."""

_ELEMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[-?\d+\])+)")


@dataclass(frozen=True, slots=True)
class ExclusiveGroup:
    """Boolean variables of which exactly one is true in every reachable state.

    ``name`` is the integer variable that stands for them in the compressed spec, with values
    0..len(members)-1; ``members[k]`` is the boolean that is true when the integer is k (the
    members in reverse spec order, see the module docstring).
    """

    name: str
    owner: Owner
    members: tuple[str, ...]
    implied: tuple[Expr, ...] = field(default=(), compare=False, repr=False)
    """The safety conjuncts, among those of (a), that exactly-one alone implies (the
    singularity constraints themselves): :func:`compress` writes them as ``true``."""

    @property
    def size(self) -> int:
        return len(self.members)

    def code(self, member: str) -> int:
        """The integer value that means ``member`` is the true one."""
        return self.members.index(member)


# --- finding groups --------------------------------------------------------------------------


def find_groups(spec: GR1Spec, backend: str = "cudd") -> tuple[ExclusiveGroup, ...]:
    """The groups of ``spec`` that are proved exactly-one in every reachable state (conditions
    (a) and (b) of the module docstring), in the spec order of their first members. A candidate
    that fails either condition is left out. The proof uses a small BDD manager of ``backend``
    (see ``mtdra.symbolic.make_manager``)."""
    candidates = _candidates(spec)
    if not candidates:
        return ()
    table = VarTable(make_manager(backend), spec.variables)
    compiler = Compiler(table)
    m = table.manager
    theta_e = _conjoin(m, compiler, spec.env_init)
    theta_joint = theta_e & _conjoin(m, compiler, spec.sys_init)
    if spec.variables:
        # Out-of-domain codes of other integers are no initial states.
        theta_e &= table.domain(spec.variables)
        theta_joint &= table.domain(spec.variables)
    conjuncts = {
        owner: [(c, _next_support(c)) for f in spec.formulas(side, Kind.SAFETY)
                for c in _conjuncts(f)]
        for owner, side in ((Owner.ENV, Side.ASSUME), (Owner.SYS, Side.GUARANTEE))
    }
    taken = {v.name for v in spec.variables}
    found: list[ExclusiveGroup] = []
    for owner, base, members in candidates:
        reading = [(conjunct, compiler.formula(conjunct)) for conjunct, support in conjuncts[owner]
                   if support and support <= set(members)]
        forced = m.true
        for _, node in reading:
            forced &= node
        one_next = _exactly_one(table, members, primed=True)
        init = theta_e if owner is Owner.ENV else theta_joint
        if not (_implies(m, forced, one_next)
                and _implies(m, init, _exactly_one(table, members, primed=False))):
            continue
        name = _free_name(base, taken)
        taken.add(name)
        implied = tuple(conjunct for conjunct, node in reading if _implies(m, one_next, node))
        found.append(ExclusiveGroup(name, owner, tuple(reversed(members)), implied))
    return tuple(found)


def _candidates(spec: GR1Spec) -> list[tuple[Owner, str, tuple[str, ...]]]:
    """(owner, base, members in spec order) of every array of booleans with enough members."""
    arrays: dict[tuple[Owner, str], list[str]] = {}
    for v in spec.variables:
        match = _ELEMENT.fullmatch(v.name)
        if v.is_bool and not v.auxiliary and match is not None:
            arrays.setdefault((v.owner, match.group(1)), []).append(v.name)
    return [(owner, base, tuple(members)) for (owner, base), members in arrays.items()
            if len(members) >= MIN_MEMBERS]


def _free_name(base: str, taken: set[str]) -> str:
    """``base`` if no variable is named so (nor has a name whose digits could clash), else
    ``base_onehot``, ``base_onehot2``, ...; never one of ``taken``."""

    def free(name: str) -> bool:
        return name not in taken and not any(t.startswith(name + ".") for t in taken)

    if free(base):
        return base
    n = 1
    while True:
        name = f"{base}_onehot" + (str(n) if n > 1 else "")
        if free(name):
            return name
        n += 1


def _conjoin(m: Manager, compiler: Compiler, formulas: Iterable[Expr]) -> Node:
    result = m.true
    for formula in formulas:
        result &= compiler.formula(formula)
    return result


def _implies(m: Manager, u: Node, v: Node) -> bool:
    return bool((u & ~v) == m.false)


def _exactly_one(table: VarTable, members: Sequence[str], primed: bool) -> Node:
    """Exactly one of the boolean ``members`` is true."""
    return exactly_one(table.manager, [table.var(name, primed) for name in members])


def _conjuncts(formula: Expr) -> list[Expr]:
    """The top-level conjuncts of a formula, left to right."""
    result: list[Expr] = []
    stack = [formula]
    while stack:
        expr = stack.pop()
        if isinstance(expr, Binary) and expr.op is BinOp.AND:
            stack.extend((expr.right, expr.left))
        else:
            result.append(expr)
    return result


def _next_support(formula: Expr) -> frozenset[str] | None:
    """The variables a core formula reads as next values; None as soon as it reads a current
    value (no such conjunct is used in condition (a), and the large rules of the one-hot spec
    read ``over`` first)."""
    found: set[str] = set()
    seen: tuple[set[int], set[int]] = (set(), set())  # nodes visited as current, as next
    stack: list[tuple[Expr, bool]] = [(formula, False)]
    while stack:
        expr, primed = stack.pop()
        visited = seen[primed]
        if id(expr) in visited:
            continue
        visited.add(id(expr))
        if isinstance(expr, Name):
            if not primed:
                return None
            found.add(expr.name)
        elif isinstance(expr, Next):
            stack.append((expr.arg, True))
        elif isinstance(expr, Not):
            stack.append((expr.arg, primed))
        elif isinstance(expr, Binary | Compare | Arith):
            # Right below left, so that the left operand is read first.
            stack.append((expr.right, primed))
            stack.append((expr.left, primed))
    return frozenset(found)


# --- the compressed spec ---------------------------------------------------------------------


def compress(spec: GR1Spec, groups: Sequence[ExclusiveGroup]) -> GR1Spec:
    """``spec`` with each group one integer variable ``group.name : 0..size-1``, standing where
    the group's first member stood in the spec order, and every ``Name(member)`` (also inside
    ``Next``) replaced by ``group.name = group.code(member)``. Parts keep their side, kind,
    name, span and note, and the spec its name, source and file name, so that messages about
    the compressed spec point at the user's text. Shared subformulas stay shared (the BDD
    compiler caches by node). The conjuncts in ``group.implied`` become ``true``: the integer's
    domain says exactly one member is true, and they say no more (their BDD would be the
    domain's again, at the cost of compiling one term per cell)."""
    if not groups:
        return spec
    replacement: dict[str, Expr] = {}
    first: dict[str, ExclusiveGroup] = {}
    for group in groups:
        integer = Name(group.name)
        for k, member in enumerate(group.members):
            replacement[member] = Compare(CmpOp.EQ, integer, IntConst(k))
        first[min(group.members, key=[v.name for v in spec.variables].index)] = group
    variables: list[Variable] = []
    for v in spec.variables:
        if v.name in first:
            group = first[v.name]
            variables.append(Variable(group.name, group.owner, 0, group.size - 1, False))
        elif v.name not in replacement:
            variables.append(v)
    rewrite = _Rewriter(replacement)
    for group in groups:
        for conjunct in group.implied:
            rewrite.memo[id(conjunct)] = (conjunct, BoolConst(True, conjunct.span))
    parts = tuple(GR1Part(p.side, p.kind, p.name, rewrite(p.formula), p.span, p.note)
                  for p in spec.parts)
    return GR1Spec(spec.name, tuple(variables), parts, spec.source, spec.filename)


class _Rewriter:
    """Replaces names in core formulas, keeping the sharing of subformulas."""

    def __init__(self, replacement: Mapping[str, Expr]) -> None:
        self.replacement = replacement
        self.memo: dict[int, tuple[Expr, Expr]] = {}

    def __call__(self, expr: Expr) -> Expr:
        hit = self.memo.get(id(expr))
        if hit is not None:
            return hit[1]
        result = self._rewrite(expr)
        # The original is kept in the value so that its id stays valid.
        self.memo[id(expr)] = (expr, result)
        return result

    def _rewrite(self, expr: Expr) -> Expr:
        match expr:
            case Name(name=name):
                return self.replacement.get(name, expr)
            case Next(arg=arg, span=span):
                return Next(self(arg), span)
            case Not(arg=arg, span=span):
                return Not(self(arg), span)
            case Binary(op=op, left=left, right=right, span=span):
                return Binary(op, self(left), self(right), span)
            case Compare(op=op, left=left, right=right, span=span):
                return Compare(op, self(left), self(right), span)
            case Arith(op=op, left=left, right=right, span=span):
                return Arith(op, self(left), self(right), span)
            case BoolConst() | IntConst():
                return expr
            case _:
                raise ValueError(f"not a core expression: {type(expr).__name__}")
