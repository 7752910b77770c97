"""The strategy as BDDs, for games too large to enumerate (Bloem et al. 2012, Sect. 5).

For each system goal j, ``relation[j]`` is a predicate of the transition (s, s'): from a state s
in W pursuing goal j, every legal x' and every y' the system may answer. It allows every y' of
the first non-empty priority level of ``mtdra.gr1.extract`` (the explicit strategy picks the
smallest of them), so it is a nondeterministic strategy; each of its determinizations wins.
The memory update is unchanged: j becomes j+1 mod n exactly when ``goals[j]`` holds on the
transition taken.

:func:`dump_symbolic` writes ``relation[j]``, ``goals[j]`` and the winning region with ``dd``'s
JSON dump, plus a small JSON file describing the variable encoding.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mtdra.gr1.solver import Solution
from mtdra.spec.gr1spec import Semantics
from mtdra.strategy import write_text_atomic
from mtdra.symbolic import Node


def strategy_relation(solution: Solution) -> tuple[Node, ...]:
    """``relation[j]`` for each system goal j (see the module docstring).

    Raises ``ValueError`` unless the solution is complete and realizable.
    """
    if not (solution.realizable and solution.complete):
        raise ValueError("a strategy needs a complete solution of a realizable spec")
    game, table, m = solution.game, solution.game.table, solution.game.manager
    env_next = game.digits(game.env_vars, True)
    sys_next = game.digits(game.sys_vars, True)
    winning_next = table.prime(solution.winning)
    relations: list[Node] = []
    for j, rings in enumerate(solution.y):
        relation, covered = m.false, m.false
        for r in range(len(rings)):
            for i, x in enumerate(solution.x[j][r]):
                here = x & ~covered
                covered |= here
                first = game.sys_goals[j] & winning_next
                second = first | table.prime(rings[r - 1]) if r > 0 else first
                third = second | (~game.env_goals[i] & table.prime(x))
                levels = (first, second, third)
                if solution.semantics is Semantics.MEALY:
                    # Per (s, x'): the answers y' of each level.
                    options = [game.sys_trans & level for level in levels]
                else:
                    # Per s: the answers y' of each level good for every legal x'.
                    options = [
                        m.forall(env_next, ~game.env_trans | (game.sys_trans & level))
                        for level in levels
                    ]
                exists = [m.exist(sys_next, option) for option in options]
                allowed = options[0] | (~exists[0] & options[1]) | (~exists[1] & options[2])
                relation |= here & game.env_trans & game.sys_trans & allowed
        relations.append(relation)
    return tuple(relations)


def dump_symbolic(solution: Solution, path: str | Path) -> tuple[Path, Path]:
    """Write the symbolic strategy to ``path`` (dd JSON) and ``path.vars.json``; return both.

    The roots are ``strategy[j]``, ``goal[j]`` (J_s^j) and ``winning``. The variables file
    lists each specification variable with its owner, domain and BDD variable names (current
    and next), most significant digit first, in the encoding of ``mtdra.symbolic.encoding``.
    """
    target = Path(path)
    relations = strategy_relation(solution)
    game = solution.game
    roots: dict[str, Node] = {"winning": solution.winning}
    for j, relation in enumerate(relations):
        roots[f"strategy[{j}]"] = relation
        roots[f"goal[{j}]"] = game.sys_goals[j]
    game.manager.dump(str(target), roots, filetype="json")
    variables: list[dict[str, Any]] = [
        {
            "name": v.name,
            "owner": v.owner.value,
            "type": "bool" if v.is_bool else "int",
            "lo": v.lo,
            "hi": v.hi,
            "digits": list(game.table.digits(v.name)),
            "next_digits": list(game.table.digits(v.name, primed=True)),
        }
        for v in game.spec.variables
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
    }
    meta_path = target.with_name(target.name + ".vars.json")
    write_text_atomic(meta_path, json.dumps(meta, indent=1) + "\n")
    return target, meta_path
