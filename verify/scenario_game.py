"""The grid game of a scenario, built and solved explicitly, straight from the ``Scenario``.

This is the independent reference for ``mtdra generate`` + ``mtdra synth``: it implements the
game of docs/scenarios.md ("The game") from the scenario's data, without the generated
formulas, and solves it as a reachability game (the attacker's objective, eventually ``p = N``,
is absorbing). The attacker is the system, the defenders the environment.

A game state is ``(a, d_1..d_k, p, pa, pd_1..pd_k)``: the attacker's cell, the defenders' cells,
the phase (targets visited so far, in order) and, with ``capture: swap`` only, the cells of the
previous step (initially the starts; ``None`` for the other capture rules).

* caught: ``same_cell``: some ``d_k = a``; ``adjacent``: some ``d_k`` is ``a`` or a neighbour of
  ``a`` (the scenario's neighbourhood, ignoring obstacles and the grid's edge); ``swap``: some
  ``d_k = a``, or the last step crossed one edge in opposite directions
  (``a = pd_k``, ``d_k = pa``, ``a != pa``).
* arrived: ``p = N - 1``, ``a = T_N``, not caught. over: ``p = N`` or arrived or caught.
* a step: when over, everybody stays; otherwise each defender moves within
  ``neighbours(d_k, stay=defender_may_stay)``, independently of the others, and the attacker
  within ``neighbours(a, stay=attacker_may_stay)``. The phase grows by one when ``p < N``, the
  attacker stands on ``T_{p+1}`` and is not caught (read on the state before the step). The
  swap memory becomes the cells before the step.
* Mealy: the defenders move first and the attacker sees their new cells; Moore: the attacker
  commits without seeing them. Defenders without a legal move: the attacker wins (the
  environment broke its assumptions); attacker without a legal move while the defenders have
  one: the attacker loses.

Capture is final (``capture_is_final=True``, the default): a caught state is lost for good.
Read literally, the step rule above does not give that for ``swap``: after a swap capture
everybody stays and the memory becomes the current cells, so the next state is no longer
caught, and the game would go on. That contradicts "a capture freezes the game with p < N, so
it is lost". ``capture_is_final=False`` plays the literal rule, to show the difference; for
``same_cell`` and ``adjacent`` the two agree (a frozen caught state stays caught).

Optimal rules (phi_a_opt, Eq. 20) are out of scope: such scenarios raise ``InputError``.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from mtdra.errors import InputError
from mtdra.scenario.model import Capture, Cell, Scenario
from mtdra.spec.gr1spec import Semantics


@dataclass(frozen=True, slots=True, order=True)
class GameState:
    """A position of the grid game; ``previous`` is ``(pa, pd_1..pd_k)`` under swap capture."""

    attacker: Cell
    defenders: tuple[Cell, ...]
    phase: int
    previous: tuple[Cell, ...] | None = None


@dataclass(frozen=True)
class ScenarioSolution:
    """The solved game: every state reachable from ``initial`` and the attacker's winning ones."""

    semantics: Semantics
    initial: GameState
    states: frozenset[GameState]
    winning: frozenset[GameState]

    @property
    def realizable(self) -> bool:
        return self.initial in self.winning


def caught(scenario: Scenario, state: GameState) -> bool:
    """Whether the attacker is captured in ``state`` under the scenario's capture rule."""
    a = state.attacker
    rule = scenario.rules.capture
    if any(d == a for d in state.defenders):
        return True
    if rule is Capture.ADJACENT:
        return any(a in _around(scenario, d) for d in state.defenders)
    if rule is Capture.SWAP:
        assert state.previous is not None, "swap capture keeps the previous cells"
        pa, pds = state.previous[0], state.previous[1:]
        return a != pa and any(a == pd and d == pa
                               for d, pd in zip(state.defenders, pds, strict=True))
    return False


def arrived(scenario: Scenario, state: GameState) -> bool:
    """The attacker stands, uncaught, on the last target in the last phase."""
    n = len(scenario.targets)
    return (state.phase == n - 1 and state.attacker == scenario.targets[-1]
            and not caught(scenario, state))


def over(scenario: Scenario, state: GameState) -> bool:
    """The game has ended: every target visited, the last one reached, or a capture."""
    return (state.phase == len(scenario.targets) or arrived(scenario, state)
            or caught(scenario, state))


def next_phase(scenario: Scenario, state: GameState) -> int:
    """The phase after one step from ``state`` (the same rule when over and when not)."""
    p = state.phase
    if p < len(scenario.targets) and state.attacker == scenario.targets[p] \
            and not caught(scenario, state):
        return p + 1
    return p


def initial_state(scenario: Scenario) -> GameState:
    """The starts, phase 0, and (swap) the starts as the previous cells."""
    previous = None
    if scenario.rules.capture is Capture.SWAP:
        previous = (scenario.attacker, *scenario.defenders)
    return GameState(scenario.attacker, scenario.defenders, 0, previous)


def defender_moves(scenario: Scenario, state: GameState) -> list[tuple[Cell, ...]]:
    """Every joint next cell of the defenders from ``state``, sorted (only staying when over)."""
    if over(scenario, state):
        return [state.defenders]
    options = [scenario.neighbours(d, stay=scenario.rules.defender_may_stay)
               for d in state.defenders]
    return sorted(itertools.product(*options))


def attacker_moves(scenario: Scenario, state: GameState) -> list[Cell]:
    """Every next cell of the attacker from ``state``, sorted (only staying when over)."""
    if over(scenario, state):
        return [state.attacker]
    return sorted(scenario.neighbours(state.attacker, stay=scenario.rules.attacker_may_stay))


def successor(scenario: Scenario, state: GameState, attacker: Cell,
              defenders: tuple[Cell, ...]) -> GameState:
    """The state after the vehicles move to ``attacker`` and ``defenders`` (legal moves)."""
    previous = None
    if state.previous is not None:
        previous = (state.attacker, *state.defenders)
    return GameState(attacker, defenders, next_phase(scenario, state), previous)


def check_supported(scenario: Scenario) -> None:
    """InputError for the parts of a scenario this reference does not model."""
    if scenario.optimal.enabled:
        raise InputError("optimal_rules: the reference game does not model phi_a_opt (Eq. 20); "
                         "disable optimal_rules to check this scenario")


def solve_scenario(scenario: Scenario, semantics: Semantics | None = None, *,
                   capture_is_final: bool = True) -> ScenarioSolution:
    """Build the game reachable from the starts and solve it (``semantics`` defaults to the
    scenario's). Raises InputError for scenarios with optimal rules."""
    check_supported(scenario)
    semantics = scenario.semantics if semantics is None else semantics
    game = _Graph()
    start = initial_state(scenario)
    index: dict[GameState, int] = {}
    order: list[GameState] = []

    def node_of(state: GameState) -> int:
        if state not in index:
            index[state] = game.add(any_choice=True)
            order.append(state)
        return index[state]

    node_of(start)
    head = 0
    goal: list[int] = []
    while head < len(order):
        state = order[head]
        node = index[state]
        head += 1
        n = len(scenario.targets)
        if state.phase == n:
            goal.append(node)
            continue
        if caught(scenario, state) and capture_is_final:
            continue  # a choice node without choices: lost
        defenders = defender_moves(scenario, state)
        attackers = attacker_moves(scenario, state)
        if not defenders:
            goal.append(node)  # the defenders are stuck: the attacker wins
            continue
        if semantics is Semantics.MEALY:
            # Defenders choose (all of them must be answered), then the attacker (some answer).
            game.any_choice[node] = False
            for d in defenders:
                answer = game.add(any_choice=True)
                game.link(node, answer)
                for a in attackers:
                    game.link(answer, node_of(successor(scenario, state, a, d)))
        else:
            # The attacker commits (some choice), then the defenders move (all must be won).
            for a in attackers:
                reply = game.add(any_choice=False)
                game.link(node, reply)
                for d in defenders:
                    game.link(reply, node_of(successor(scenario, state, a, d)))
    won = game.attractor(goal)
    winning = frozenset(s for s, k in index.items() if k in won)
    return ScenarioSolution(semantics, start, frozenset(index), winning)


def scenario_realizable(scenario: Scenario, semantics: Semantics | None = None) -> bool:
    """Whether the attacker wins the scenario's game from the starts (see the module doc)."""
    return solve_scenario(scenario, semantics).realizable


def _around(scenario: Scenario, cell: Cell) -> list[Cell]:
    """The cells within one step of ``cell`` (the neighbourhood), ignoring obstacles and edges."""
    i, j = cell
    if scenario.rules.neighbourhood == 4:
        steps: Sequence[tuple[int, int]] = [(-1, 0), (1, 0), (0, -1), (0, 1)]
    else:
        steps = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]
    return [(i + di, j + dj) for di, dj in steps]


class _Graph:
    """A game graph of choice nodes: at an ``any_choice`` node the attacker picks one
    successor, at the others the defenders do; a node without successors is lost for
    whoever must choose there (an attacker node without successors is lost for the attacker,
    a defender node without successors is won by it), unless it is a goal."""

    def __init__(self) -> None:
        self.any_choice: list[bool] = []
        self.successors: list[list[int]] = []
        self.predecessors: list[list[int]] = []

    def add(self, *, any_choice: bool) -> int:
        self.any_choice.append(any_choice)
        self.successors.append([])
        self.predecessors.append([])
        return len(self.any_choice) - 1

    def link(self, source: int, target: int) -> None:
        self.successors[source].append(target)
        self.predecessors[target].append(source)

    def attractor(self, goal: Sequence[int]) -> set[int]:
        """The nodes from which the attacker can force a visit to ``goal`` (linear time:
        a defender node joins once all its successors have, an attacker node with the first)."""
        won = set(goal)
        missing = [len(set(s)) for s in self.successors]
        queue = deque(won)
        # A defender node without successors (the defenders stuck) needs nothing more; the
        # graph builder marks those as goals, so only the counters below matter.
        while queue:
            node = queue.popleft()
            for source in set(self.predecessors[node]):
                if source in won:
                    continue
                missing[source] -= 1
                if self.any_choice[source] or missing[source] == 0:
                    won.add(source)
                    queue.append(source)
        return won
