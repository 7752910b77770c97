"""The strategy as BDDs, for games too large to enumerate (Bloem et al. 2012, Sect. 5).

For each system goal j, ``relation[j]`` is a predicate of the transition (s, s'): from a state s
in W pursuing goal j, every legal x' and every y' the system may answer. It allows every y' of
the first non-empty priority level of ``mtdra.gr1.extraction`` (the explicit strategy picks the
smallest of them), so it is a nondeterministic strategy; each of its determinizations wins.
The memory update is unchanged: j becomes j+1 mod n exactly when ``goals[j]`` holds on the
transition taken.

:func:`dump_symbolic` writes ``relation[j]``, ``goals[j]`` and the winning region in ``dd``'s
JSON dump format (written here, see :func:`bdd_json`), plus a small JSON file describing the
variable encoding.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mtdra.gr1.solver import Solution
from mtdra.output import write_text
from mtdra.spec.gr1spec import GR1Spec, Semantics
from mtdra.symbolic import Manager, Node
from mtdra.symbolic.encoding import PRIME

if TYPE_CHECKING:
    from mtdra.gr1.exclusive import ExclusiveGroup


def strategy_relation(solution: Solution) -> tuple[Node, ...]:
    """``relation[j]`` for each system goal j (see the module docstring).

    Raises ``ValueError`` unless the solution is complete and realizable.
    """
    relation = StrategyRelation(solution)
    m = solution.game.manager
    return tuple(relation.for_states(j, m.true) for j in range(len(solution.y)))


@dataclass(frozen=True)
class _Shell:
    """The states that first enter the x fixpoint of ring r and assumption i (``states``), with
    what their levels need: ``x`` that fixpoint, ``lower_next`` the ring below primed (false for
    r = 0) and ``second`` the target of level 2 (None where no level needs it whole)."""

    r: int
    i: int
    states: Node
    x: Node
    lower_next: Node
    second: Node | None


class StrategyRelation:
    """``relation[j]`` of the module docstring, built for the states asked for.

    The states of goal j are split into shells, one per ring and assumption: the states that
    first enter the x fixpoint of that ring and assumption. A state's answers depend only on
    its shell, so ``for_states(j, states)`` builds every level only for ``states`` within each
    shell: such sets are small, and so are the BDDs restricted to them. Built over the whole region
    and cut to a shell afterwards, as at first, the relation of a 64 x 64 grid took 10.7 s
    instead of 3.0 s; built for the states the explicit strategy reaches, one breadth-first
    layer at a time (``mtdra.gr1.extraction.chosen_transitions``), it is again several times
    cheaper. Raises ``ValueError`` unless the solution is complete and realizable.
    """

    def __init__(self, solution: Solution) -> None:
        if not (solution.realizable and solution.complete):
            raise ValueError("a strategy needs a complete solution of a realizable spec")
        game, table, m = solution.game, solution.game.table, solution.game.manager
        self._game, self._manager = game, m
        self._env_next = game.digits(game.env_vars, True)
        self._sys_next = game.digits(game.sys_vars, True)
        self._mealy = mealy = solution.semantics is Semantics.MEALY
        winning_next = table.prime(solution.winning)
        needs_second = not mealy or any(goal != m.true for goal in game.env_goals)
        # Per goal j: the answers of level 1, which do not depend on the ring (built once for
        # all states), and the shells in the order of the rings.
        self._first: list[Node] = []
        self._shells: list[list[_Shell]] = []
        for j, rings in enumerate(solution.y):
            first = game.sys_goals[j] & winning_next
            self._first.append(game.sys_trans & first if mealy
                               else self._answers(m.true, game.env_trans, first))
            shells: list[_Shell] = []
            covered = m.false
            lower_next = m.false
            for r in range(len(rings)):
                # Mealy games without assumptions to violate never need level 2's target whole.
                second = first | lower_next if needs_second else None
                for i, x in enumerate(solution.x[j][r]):
                    states = x & ~covered
                    covered |= states
                    if states != m.false:
                        shells.append(_Shell(r, i, states, x, lower_next, second))
                lower_next = table.prime(rings[r])
            self._shells.append(shells)

    def _answers(self, here: Node, here_env: Node, level: Node) -> Node:
        """The answers y' of ``level`` from the states ``here`` (``here_env`` = here ∧ ρe)."""
        game = self._game
        if self._mealy:
            # Per (s, x'): the answers y' of the level.
            return here_env & game.sys_trans & level
        # Per s: the answers y' of the level good for every legal x'.
        return here & self._manager.forall(self._env_next, ~here_env | (game.sys_trans & level))

    def for_states(self, j: int, states: Node) -> Node:
        """``relation[j] ∧ states``, built only for ``states``."""
        game, table, m = self._game, self._game.table, self._manager
        mealy, sys_next = self._mealy, self._sys_next
        first_all = self._first[j]
        pieces: list[Node] = []
        # The levels of the module docstring: 1. reach the goal; 2. also a lower ring;
        # 3. also stay in x, violating the assumption. Each includes the ones above it. Under
        # Mealy the answers of level 2 are those of level 1 and of the lower ring, so only the
        # latter is built per shell.
        for shell in self._shells[j]:
            here = shell.states & states
            if here == m.false:
                continue
            here_env = here & game.env_trans
            first_options = (here_env if mealy else here) & first_all
            allowed = first_options
            if shell.r > 0:
                if mealy:
                    second_options = first_options | self._answers(here, here_env,
                                                                   shell.lower_next)
                else:
                    assert shell.second is not None
                    second_options = self._answers(here, here_env, shell.second)
                allowed = first_options | (~m.exist(sys_next, first_options) & second_options)
            else:
                second_options = first_options
            assumption = game.env_goals[shell.i]
            if assumption != m.true:
                assert shell.second is not None
                third_options = self._answers(
                    here, here_env, shell.second | (~assumption & table.prime(shell.x)))
                allowed |= ~m.exist(sys_next, second_options) & third_options
            pieces.append(allowed if mealy else here_env & game.sys_trans & allowed)
        return disjunction(m, pieces)


def disjunction(manager: Manager, nodes: Sequence[Node]) -> Node:
    """The disjunction of ``nodes``, joined pairwise (cheaper than one by one into a BDD that
    keeps growing)."""
    layer = list(nodes)
    if not layer:
        return manager.false
    while len(layer) > 1:
        layer = [layer[k] | layer[k + 1] if k + 1 < len(layer) else layer[k]
                 for k in range(0, len(layer), 2)]
    return layer[0]


def dump_symbolic(solution: Solution, path: str | Path, spec: GR1Spec | None = None,
                  groups: Sequence[ExclusiveGroup] = ()) -> tuple[Path, Path]:
    """Write the symbolic strategy to ``path`` (dd JSON) and ``path.vars.json``; return both.

    The roots are ``strategy[j]``, ``goal[j]`` (J_s^j) and ``winning``. The variables file
    lists each specification variable with its owner, domain and BDD variable names (current
    and next), most significant digit first, in the encoding of ``mtdra.symbolic.encoding``,
    and holds the spec's text, so that ``mtdra-verify`` can check the strategy on its own.

    With ``groups``, ``solution`` is that of ``compress(spec, groups)``
    (``mtdra.gr1.exclusive``), and the file speaks of ``spec``'s own variables: each group's
    booleans in place of its integer (:func:`mtdra.gr1.exclusive.expand_symbolic`).
    """
    target = Path(path)
    game = solution.game
    roots: dict[str, Node] = {"winning": solution.winning}
    relations = strategy_relation(solution)
    for j, relation in enumerate(relations):
        roots[f"strategy[{j}]"] = relation
        roots[f"goal[{j}]"] = game.sys_goals[j]
    digits = {v.name: (game.table.digits(v.name), game.table.digits(v.name, primed=True))
              for v in game.spec.variables}
    written = game.spec
    if groups:
        from mtdra.gr1.exclusive import expand_symbolic

        assert spec is not None, "groups need the spec they were found in"
        roots = expand_symbolic(game.table, roots, groups)
        written = spec
        for group in groups:
            for member in group.members:
                digits[member] = ((member,), (member + PRIME,))
    listed = [d for v in written.variables for pair in digits[v.name] for d in pair]
    text = bdd_json(game.manager, roots, listed)
    variables: list[dict[str, Any]] = [
        {
            "name": v.name,
            "owner": v.owner.value,
            "type": "bool" if v.is_bool else "int",
            "lo": v.lo,
            "hi": v.hi,
            "digits": list(digits[v.name][0]),
            "next_digits": list(digits[v.name][1]),
        }
        for v in written.variables
    ]
    meta = {
        "format": "mtdra-symbolic-strategy",
        "version": 1,
        "semantics": solution.semantics.value,
        "init": solution.init.value,
        "bdd_file": target.name,
        "encoding": "value - lo in binary, most significant digit first",
        "variables": variables,
        "goals": len(relations),
        "spec": {"name": written.name, "filename": written.filename, "text": written.source},
    }
    write_text(target, text)
    meta_path = target.with_name(target.name + ".vars.json")
    write_text(meta_path, json.dumps(meta, indent=1) + "\n")
    return target, meta_path


def bdd_json(manager: Manager, roots: Mapping[str, Node],
             listed: Sequence[str] | None = None) -> str:
    """The nodes reachable from ``roots`` in ``dd``'s JSON dump format, numbered so that the
    text does not depend on memory addresses; ``dd``'s loader reads it.

    This is the text of ``manager.dump(file, roots, filetype="json")`` with its node numbers
    replaced, written directly: dd's own dump keeps the nodes it has written in a ``shelve``
    database, which took a third of a 64 x 64 grid's ``--symbolic`` run. As dd does, it walks
    the roots in order, each depth first, low child before high, writing a node after its
    children, keyed by the node of its positive (uncomplemented) form and written with the
    children of the first form it is met in. dd numbers the nodes by their addresses; here
    they are numbered 2, 3, ... in the order written (1 and -1 mean true and false to the
    loader), a negative number being a complemented edge. The variable levels are sorted by
    name. A root that is a constant is written 1 or -1 (dd writes an address there that its
    loader cannot read back). With ``listed``, only those variables are written with their
    levels (dd writes all of the manager's); raises ``ValueError`` if a root depends on
    another.
    """
    constants = (manager.true, manager.false)
    number: dict[int, int] = {}
    names = manager.vars if listed is None else set(listed)
    if listed is not None:
        outside = set().union(*(manager.support(u) for u in roots.values())) - names
        if outside:
            raise ValueError(f"the roots depend on unlisted variables: {sorted(outside)}")
    levels = dict(sorted((v, manager.level_of_var(v)) for v in names))
    lines = [f'"level_of_var": {json.dumps(levels)}', ""]
    # The walk recurses once per level: room for as many levels as the manager has, beyond
    # Python's usual limit of about a thousand frames (a one-hot spec of a large grid has more
    # variables than that; Python 3.11 keeps such frames off the C stack).
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(limit + len(manager.vars))
    try:
        named = {name: _json_edge(u, constants, number, lines) for name, u in roots.items()}
    finally:
        sys.setrecursionlimit(limit)
    written = {name: _ROOT.get(ref) or int(ref) for name, ref in named.items()}
    lines[1] = f'"roots": {json.dumps(written)}'
    return "{\n" + ",\n".join(lines) + "\n}\n"


_ROOT = {'"T"': 1, '"F"': -1}
"""How a constant root is written."""


def _json_edge(u: Node, constants: tuple[Node, Node], number: dict[int, int],
               lines: list[str]) -> str:
    """The reference to ``u`` in :func:`bdd_json`'s text (``"T"``, ``"F"`` or a node's
    number, negative where the edge complements), writing its nodes first if new.

    A function of the module, not a closure calling itself: such a closure is a reference
    cycle, freed only by the collector, which may free the manager before the nodes it holds.
    """
    if u == constants[0]:
        return '"T"'
    if u == constants[1]:
        return '"F"'
    negated = u.negated
    k = int(~u if negated else u)
    n = number.get(k)
    if n is None:
        low = _json_edge(u.low, constants, number, lines)
        high = _json_edge(u.high, constants, number, lines)
        n = number[k] = len(number) + 2
        lines.append(f'"{n}": [{u.level}, {low}, {high}]')
    return f"-{n}" if negated else str(n)
