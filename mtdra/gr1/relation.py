"""The strategy relation: every answer the system may give, as BDDs (Bloem et al. 2012, Sect. 5).

For each system goal j, ``relation[j]`` is a predicate of the transition (s, s'): from a state s
in W pursuing goal j, every legal x' and every y' the system may answer. It allows every y' of
the first non-empty priority level below (the explicit strategy, ``mtdra.gr1.moves``, picks the
smallest of them), so it is a nondeterministic strategy; each of its determinizations wins.
The levels, each including the ones above it:

1. ρs ∧ J_s^j ∧ W'                        (reach the goal, stay winning);
2. ρs ∧ y[j][r-1]'                         (move to a lower ring; absent for r = 0);
3. ρs ∧ ¬J_e^i ∧ x[j][r][i]'               (stay, violating assumption i),

where r is the least ring with s ∈ y[j][r] and i the least index with s ∈ x[j][r][i]. Under
Mealy the level is chosen for each legal x' separately; under Moore once per state, requiring
it to work for every legal x' (∀x'. ρe → level). The memory becomes j+1 mod n exactly when
J_s^j holds on the transition taken, else stays j. Every successor lies in W, so the ring
argument of the paper applies at every step.
"""

from __future__ import annotations

from dataclasses import dataclass

from mtdra.gr1.solver import Solution
from mtdra.spec.gr1spec import Semantics
from mtdra.symbolic import Node, disjunction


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
    shell: such sets are small, and so are the BDDs restricted to them, which is much cheaper
    than building the relation of the whole region and cutting it afterwards. The explicit
    strategy asks for the states it reaches, one breadth-first layer at a time
    (``mtdra.gr1.moves.chosen_transitions``). Raises ``ValueError`` unless the solution is
    complete and realizable.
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
