"""The symbolic GR(1) game of a specification (Bloem et al. 2012, Sect. 3; Slugs' reading).

From a ``GR1Spec`` this builds, in one BDD manager:

* ``domain``: every current variable within its domain;
* ``env_init`` θe (env init parts ∧ env domain) and ``sys_init`` θs (sys init parts ∧ sys
  domain);
* ``env_trans`` ρe(x, y, x') = env safety ∧ current domain ∧ x' in domain;
* ``sys_trans`` ρs(x, y, x', y') = sys safety ∧ current domain ∧ x', y' in domain;
* ``env_goals`` J_e^i and ``sys_goals`` J_s^j as transition predicates (a formula without Next
  is a predicate of the state left); an empty list stands for the single goal ``true``.

The game itself (who moves first, winning condition) is defined in ``mtdra.gr1``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from mtdra.bdd import Manager, Node
from mtdra.spec.ast import Expr
from mtdra.spec.gr1spec import GR1Spec, Variable
from mtdra.symbolic.compiler import Compiler
from mtdra.symbolic.encoding import VarTable, variable_order
from mtdra.symbolic.manager import keep_pairs, make_manager
from mtdra.symbolic.order import related_groups


@dataclass(frozen=True)
class SymbolicGame:
    """The BDDs of one specification's game; all share ``table.manager``."""

    spec: GR1Spec
    table: VarTable
    compiler: Compiler
    domain: Node
    env_init: Node
    sys_init: Node
    env_trans: Node
    sys_trans: Node
    env_goals: tuple[Node, ...]
    sys_goals: tuple[Node, ...]

    @property
    def manager(self) -> Manager:
        return self.table.manager

    @property
    def env_vars(self) -> tuple[Variable, ...]:
        return self.spec.env_vars

    @property
    def sys_vars(self) -> tuple[Variable, ...]:
        return self.spec.sys_vars

    def digits(self, variables: tuple[Variable, ...], primed: bool) -> list[str]:
        return self.table.digit_names(variables, primed)

    def node_counts(self) -> dict[str, int]:
        """DAG sizes of the game's parts, for statistics."""
        counts = {
            "env_init": self.env_init.dag_size,
            "sys_init": self.sys_init.dag_size,
            "env_trans": self.env_trans.dag_size,
            "sys_trans": self.sys_trans.dag_size,
        }
        for name, goals in (("env_goal", self.env_goals), ("sys_goal", self.sys_goals)):
            for i, goal in enumerate(goals):
                counts[f"{name}[{i}]"] = goal.dag_size
        return {k: int(v) for k, v in counts.items()}


def build_game(
    spec: GR1Spec, backend: str = "cudd", reorder: bool = False, order: str = "related"
) -> SymbolicGame:
    """Encode ``spec`` in a fresh manager of ``backend`` (see ``make_manager``), declaring the
    BDD variables in the named ``order`` (see ``variable_order``).

    Raises ``InputError`` for an unknown backend and ``SpecError`` for a formula that is not a
    well-typed core formula.
    """
    compiler = encode(spec, backend, reorder, order)
    return game_of(spec, compiler, compiler.formula)


def encode(
    spec: GR1Spec, backend: str = "cudd", reorder: bool = False, order: str = "related"
) -> Compiler:
    """The manager, variable table and formula compiler of ``spec``'s game, before any part is
    compiled (the arguments as for :func:`build_game`). The ``related`` order reads the parts,
    so games of parts of ``spec`` built on this one encoding (:func:`game_of`) share the order
    the whole spec gets."""
    bdd_order = variable_order(spec.variables, order)
    manager = make_manager(backend, reorder=reorder)
    groups = related_groups(spec) if order == "related" else []
    table = VarTable(manager, spec.variables, bdd_order, interleave=order == "interleave",
                     groups=groups)
    if reorder:
        # A boolean and its next-step copy are read together by nearly every safety part
        # that mentions it (x' against x); sifting them apart costs reordering time and
        # rarely finds a smaller BDD. Integers stay free: their digits are interleaved with
        # those they are compared with, and pairing those digits made the grid games slower
        # (docs/performance.md).
        keep_pairs(manager, [d for v in spec.variables if v.is_bool
                             for d in table.digits(v.name)])
    return Compiler(table)


def game_of(spec: GR1Spec, compiler: Compiler, compile: Callable[[Expr], Node]) -> SymbolicGame:
    """The game of ``spec`` on ``compiler``'s manager, whose table must hold the variables of
    ``spec``; each part's formula is turned into a BDD by ``compile`` (``compiler.formula``,
    or a cache of it for a caller that builds the games of many specs with the same parts)."""
    table = compiler.table
    manager = table.manager

    def conj(formulas: tuple[Expr, ...]) -> Node:
        result = manager.true
        for formula in formulas:
            result &= compile(formula)
        return result

    def goals(formulas: tuple[Expr, ...]) -> tuple[Node, ...]:
        return tuple(compile(f) for f in formulas) or (manager.true,)

    domain = table.domain(spec.variables)
    env_next = table.domain(spec.env_vars, primed=True)
    sys_next = table.domain(spec.sys_vars, primed=True)
    return SymbolicGame(
        spec=spec,
        table=table,
        compiler=compiler,
        domain=domain,
        env_init=conj(spec.env_init) & table.domain(spec.env_vars),
        sys_init=conj(spec.sys_init) & table.domain(spec.sys_vars),
        env_trans=conj(spec.env_safety) & domain & env_next,
        sys_trans=conj(spec.sys_safety) & domain & env_next & sys_next,
        env_goals=goals(spec.env_liveness),
        sys_goals=goals(spec.sys_liveness),
    )
