"""The strategy as BDDs, for games too large to enumerate, and its files.

:func:`symbolic_strategy` collects the roots of a solution: ``strategy[j]`` the strategy
relation of goal j (``mtdra.gr1.relation``), ``goal[j]`` J_s^j, and ``winning`` the winning
region. :meth:`SymbolicStrategy.write` writes them in ``dd``'s JSON dump format (written here, see
:func:`bdd_json`), plus a small JSON file describing the variable encoding and holding the
spec, so that ``mtdra-verify`` can check the strategy on its own.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mtdra.gr1.relation import strategy_relation
from mtdra.gr1.solver import Solution
from mtdra.output import write_text
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics
from mtdra.symbolic import Manager, Node

Digits = dict[str, tuple[tuple[str, ...], tuple[str, ...]]]
"""For each variable, its BDD variables, current and next, most significant digit first."""


@dataclass(frozen=True)
class SymbolicStrategy:
    """A strategy as BDDs of ``manager``: ``roots`` are ``winning``, then ``strategy[j]`` and
    ``goal[j]`` for each system goal j, over the variables of ``spec`` encoded as ``digits``
    says (``value - lo`` in binary; a boolean is one digit)."""

    manager: Manager
    roots: dict[str, Node]
    spec: GR1Spec
    digits: Digits
    semantics: Semantics
    init: InitMode
    goals: int

    def write(self, path: str | Path) -> tuple[Path, Path]:
        """Write the strategy to ``path`` (dd JSON) and ``path.vars.json``; return both paths.

        The variables file lists each specification variable with its owner, domain and BDD
        variable names (current and next), most significant digit first, and holds the spec's
        text. Both are written atomically.
        """
        target = Path(path)
        spec, digits = self.spec, self.digits
        listed = [d for v in spec.variables for pair in digits[v.name] for d in pair]
        text = bdd_json(self.manager, self.roots, listed)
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
            for v in spec.variables
        ]
        meta = {
            "format": "mtdra-symbolic-strategy",
            "version": 1,
            "semantics": self.semantics.value,
            "init": self.init.value,
            "bdd_file": target.name,
            "encoding": "value - lo in binary, most significant digit first",
            "variables": variables,
            "goals": self.goals,
            "spec": {"name": spec.name, "filename": spec.filename, "text": spec.source},
        }
        write_text(target, text)
        meta_path = target.with_name(target.name + ".vars.json")
        write_text(meta_path, json.dumps(meta, indent=1) + "\n")
        return target, meta_path


def symbolic_strategy(solution: Solution) -> SymbolicStrategy:
    """The symbolic strategy of a complete solution of a realizable spec. Raises
    ``ValueError`` otherwise."""
    game = solution.game
    roots: dict[str, Node] = {"winning": solution.winning}
    relations = strategy_relation(solution)
    for j, relation in enumerate(relations):
        roots[f"strategy[{j}]"] = relation
        roots[f"goal[{j}]"] = game.sys_goals[j]
    digits = {v.name: (game.table.digits(v.name), game.table.digits(v.name, primed=True))
              for v in game.spec.variables}
    return SymbolicStrategy(game.manager, roots, game.spec, digits, solution.semantics,
                            solution.init, len(relations))


def bdd_json(manager: Manager, roots: Mapping[str, Node],
             listed: Sequence[str] | None = None) -> str:
    """The nodes reachable from ``roots`` in ``dd``'s JSON dump format, numbered so that the
    text does not depend on memory addresses; ``dd``'s loader reads it.

    This is the text of ``manager.dump(file, roots, filetype="json")`` with its node numbers
    replaced, written directly: dd's own dump keeps the nodes it has written in a ``shelve``
    database, which is slow for large strategies. As dd does, it walks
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
    names = set(manager.vars) if listed is None else set(listed)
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
