"""The matrix game of the paper's Eq. 18 and the optimal attacker moves of Eq. 20.

Geometry. Cell ``(i, j)`` (row ``i``, column ``j``, both 1-based, as ``P23`` = row 2, column 3)
is the rectangle whose centre is ``x = (j - 0.5) * cell_width``, ``y = (i - 0.5) * cell_height``.
Every distance below is the Euclidean distance between cell centres.

The game at one state. The attacker stands on ``a``, the defenders on ``d_1..d_k``, the current
target is ``T_s``. The attacker's options ``a'`` are ``scenario.neighbours(a,
stay=attacker_may_stay)``, each defender's options ``d_k'`` are ``neighbours(d_k,
stay=defender_may_stay)``; the defenders move independently, so a row is one *joint* defender move
``(d_1', .., d_k')`` (for one defender simply its next cell). Rows are the defenders' joint moves,
columns the attacker's moves, both sorted (cells row by row), as the paper prints its matrix.
The cost of a cell of the matrix is Eq. 18, extended to ``k`` defenders by the nearest one::

    L = inf                                   if the move ends in a capture,
        0                                     if a' = T_s and it is not a capture,
        alpha * |a' - T_s| + beta / min_k |a' - d_k'|    otherwise.

A move ends in a capture, under the scenario's capture rule, when for some defender ``k``:
``same_cell``: ``a' = d_k'``; ``adjacent``: also ``a'`` is a neighbour of ``d_k'`` (the scenario's
4- or 8-neighbourhood, obstacles ignored); ``swap``: also ``a' = d_k`` and ``d_k' = a`` (the two
crossed one edge in opposite directions). For one defender this is Eq. 18 exactly.

The attacker commits first (the paper's reading) and keeps every move of the min-max: the
argmin over columns of the column maxima, with all ties (Eq. 20 is a disjunction, so ties are
not broken). See :func:`minmax` for the tolerance and the corner cases.

Which games are solved (:func:`optimal_moves`). A state is ``(a, (d_1..d_k), phase)`` with
``phase`` in ``0..N-1`` the number of targets visited (the scenario game of
``docs/scenarios.md``). The game of a state uses target ``T_s`` with ``s = phase + 1``, except
when the attacker already stands on ``T_s``: then the phase advances on this very step (the
one-step delay of the paper's Eq. 16), so the move is chosen towards ``T_{s+1}``; if ``s = N`` the
state is *arrived* and over. Hence the distinct games are indexed by ``(a, d, s)`` with

* ``s`` in ``1..N``, ``a`` and every ``d_k`` free cells (defenders may share a cell);
* not caught on the state itself: no ``d_k = a`` (and, for ``adjacent``, no ``d_k`` next to
  ``a``). Under ``swap`` a state can also be caught through the previous cells; the same cells are
  reachable without a swap, so the game is solved all the same (the rule is used only when the
  game is not over);
* ``a != T_s``: such a state is either arrived (``s = N``) or uses the game ``(a, d, s + 1)``.

For one defender, ``same_cell`` and ``C`` free cells this is ``N * (C - 1)**2`` games:
Eq. 20's index range ``(i, j) in M, (l, k) != (i, j)`` has ``N * C * (C - 1)`` entries, of which
``N * (C - 1)`` have the attacker on the current target. Remark 1 of the paper states
``N * C * (C - 2)``, which is ``N`` fewer. :func:`game_key` maps a state to its game.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple, cast

import numpy as np
import numpy.typing as npt

from mtdra.errors import InputError
from mtdra.scenario.model import Capture, Cell, Scenario, cell_label

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

# A game: attacker cell, defenders' cells (one per defender), current target index s (1-based).
GameKey = tuple[Cell, tuple[Cell, ...], int]

DEFAULT_TOLERANCE = 1e-9

# Work on this many matrix entries at a time in optimal_moves (bounds the memory used).
_CHUNK_ENTRIES = 1 << 21


class CostMatrix(NamedTuple):
    """One matrix game: ``cost[r, c]`` is L for defender move ``r`` and attacker move ``c``."""

    attacker_moves: tuple[Cell, ...]
    defender_moves: tuple[tuple[Cell, ...], ...]
    cost: FloatArray


@dataclass(frozen=True, slots=True)
class OptimalMoves:
    """The min-max attacker moves of every solved game (see the module docstring).

    ``moves[(a, d, s)]`` is the sorted tuple of attacker next cells kept by the min-max of the game
    with the attacker on ``a``, the defenders on ``d`` (a tuple, one cell per defender) and target
    ``T_s``. Keys are in sorted order. ``games`` is the number of matrix games solved, which is
    ``len(moves)``.
    """

    moves: Mapping[GameKey, tuple[Cell, ...]]
    games: int
    alpha: float
    beta: float


def cell_centre(scenario: Scenario, cell: Cell) -> tuple[float, float]:
    """The centre ``((j - 0.5) * cell_width, (i - 0.5) * cell_height)`` of cell ``(i, j)``."""
    i, j = cell
    return ((j - 0.5) * scenario.cell_width, (i - 0.5) * scenario.cell_height)


def adjacent(scenario: Scenario, first: Cell, second: Cell) -> bool:
    """Whether two distinct cells are neighbours in the scenario's neighbourhood (obstacles
    ignored): 4 = share an edge, 8 = share an edge or a corner."""
    di, dj = abs(first[0] - second[0]), abs(first[1] - second[1])
    if scenario.rules.neighbourhood == 4:
        return di + dj == 1
    return max(di, dj) == 1


def caught_on(scenario: Scenario, attacker: Cell, defenders: Sequence[Cell]) -> bool:
    """Whether the state itself is caught, without the swap memory: some defender on the attacker
    or, under ``adjacent``, next to it."""
    if attacker in defenders:
        return True
    return scenario.rules.capture is Capture.ADJACENT and any(
        adjacent(scenario, attacker, d) for d in defenders)


def game_key(scenario: Scenario, attacker: Cell, defenders: Sequence[Cell],
             phase: int) -> GameKey | None:
    """The game whose min-max rule applies at state (attacker, defenders, phase), or None if the
    state is over (phase = N, caught, or arrived) and no rule applies."""
    n = len(scenario.targets)
    if not 0 <= phase < n or caught_on(scenario, attacker, defenders):
        return None
    s = phase + 1
    if attacker == scenario.targets[s - 1]:
        if s == n:
            return None
        s += 1
    return (attacker, tuple(defenders), s)


def cost_entries(scenario: Scenario, attacker: Cell, defenders: Sequence[Cell],
                 attacker_moves: Sequence[Cell], defender_moves: Sequence[Sequence[Cell]],
                 target: Cell, *, alpha: float, beta: float) -> FloatArray:
    """Eq. 18 for given move lists (rows: joint defender moves, columns: attacker moves).

    The moves are taken as given, legal or not, so the paper's printed options can be evaluated
    too; ``attacker`` and ``defenders`` are the current cells (used by the swap rule only).
    """
    cost = np.empty((len(defender_moves), len(attacker_moves)), dtype=np.float64)
    for r, joint in enumerate(defender_moves):
        if len(joint) != len(defenders):
            raise ValueError("a joint defender move needs one cell per defender")
        for c, a_next in enumerate(attacker_moves):
            cost[r, c] = _entry(scenario, attacker, defenders, a_next, joint, target, alpha, beta)
    return cost


def _entry(scenario: Scenario, attacker: Cell, defenders: Sequence[Cell], a_next: Cell,
           d_next: Sequence[Cell], target: Cell, alpha: float, beta: float) -> float:
    capture = scenario.rules.capture
    for d, dn in zip(defenders, d_next, strict=True):
        if a_next == dn:
            return math.inf
        if capture is Capture.ADJACENT and adjacent(scenario, a_next, dn):
            return math.inf
        if capture is Capture.SWAP and a_next == d and dn == attacker:
            return math.inf
    if a_next == target:
        return 0.0
    ax, ay = cell_centre(scenario, a_next)
    tx, ty = cell_centre(scenario, target)
    nearest = min(math.hypot(ax - cx, ay - cy)
                  for cx, cy in (cell_centre(scenario, dn) for dn in d_next))
    return alpha * math.hypot(ax - tx, ay - ty) + beta / nearest


def cost_matrix(scenario: Scenario, attacker: Cell, defender: Cell | Sequence[Cell],
                target_index: int, *, alpha: float | None = None,
                beta: float | None = None) -> CostMatrix:
    """The matrix game of Eq. 18 at one state, with target ``T_{target_index}`` (1-based).

    ``defender`` is one cell or a sequence of cells, one per defender of the scenario. ``alpha``
    and ``beta`` default to the scenario's ``optimal_rules``. Moves come from
    ``scenario.neighbours`` with the scenario's may-stay rules, sorted. Raises ``InputError`` for
    a cell outside the grid or on an obstacle, a wrong number of defenders, or a bad target index.
    """
    defenders = _defender_cells(defender)
    _check_state(scenario, attacker, defenders)
    if not 1 <= target_index <= len(scenario.targets):
        raise InputError(f"target index {target_index} is not in 1..{len(scenario.targets)}")
    rules = scenario.rules
    attacker_moves = tuple(sorted(scenario.neighbours(attacker, stay=rules.attacker_may_stay)))
    options = [sorted(scenario.neighbours(d, stay=rules.defender_may_stay)) for d in defenders]
    defender_moves = tuple(tuple(joint) for joint in itertools.product(*options))
    cost = cost_entries(scenario, attacker, defenders, attacker_moves, defender_moves,
                        scenario.targets[target_index - 1],
                        alpha=scenario.optimal.alpha if alpha is None else alpha,
                        beta=scenario.optimal.beta if beta is None else beta)
    return CostMatrix(attacker_moves, defender_moves, cost)


def _defender_cells(defender: Cell | Sequence[Cell]) -> tuple[Cell, ...]:
    if defender and isinstance(defender[0], int):
        return (cast(Cell, tuple(defender)),)
    return tuple(cast(Sequence[Cell], defender))


def _check_state(scenario: Scenario, attacker: Cell, defenders: Sequence[Cell]) -> None:
    if len(defenders) != len(scenario.defenders):
        raise InputError(f"the scenario has {len(scenario.defenders)} defender(s), "
                         f"{len(defenders)} given")
    for role, cell in [("attacker", attacker)] + [("defender", d) for d in defenders]:
        if not scenario.inside(cell):
            raise InputError(f"{role} cell {cell_label(cell)} is outside the "
                             f"{scenario.rows} x {scenario.cols} grid")
        if cell in scenario.obstacles:
            raise InputError(f"{role} cell {cell_label(cell)} is an obstacle")


def minmax(cost: FloatArray, tol: float = DEFAULT_TOLERANCE) -> tuple[float, tuple[int, ...]]:
    """The attacker's min-max: ``(value, columns)`` with value = min over columns of the column
    maximum, and columns = every column (ascending) whose maximum is within the tolerance of it.

    A column ties when ``colmax <= value + tol * max(1, |value|)`` (relative above 1, absolute
    below). Infinite values tie only with themselves: if every move ends in a capture, all moves
    are kept (value inf). With no rows (the defenders have no move) every column's maximum is
    -inf and all columns are kept. With no columns the value is inf and the set is empty.
    """
    matrix = np.asarray(cost, dtype=np.float64)
    if matrix.ndim != 2:
        raise ValueError("a cost matrix is two-dimensional")
    value, keep = _minmax_rows(matrix[np.newaxis], np.ones((1, matrix.shape[1]), dtype=bool), tol)
    return float(value[0]), tuple(int(c) for c in np.flatnonzero(keep[0]))


def _minmax_rows(cost: FloatArray, columns: BoolArray,
                 tol: float) -> tuple[FloatArray, BoolArray]:
    """Vectorized min-max of a stack ``cost[state, row, column]``; invalid rows must hold -inf,
    ``columns[state, column]`` says which columns are real moves."""
    if cost.shape[1] == 0:
        colmax = np.full((cost.shape[0], cost.shape[2]), -np.inf)
    else:
        colmax = cost.max(axis=1)
    colmax = np.where(columns, colmax, np.inf)
    value = colmax.min(axis=1, initial=np.inf)
    finite = np.isfinite(value)
    slack = np.where(finite, tol * np.maximum(1.0, np.abs(np.where(finite, value, 0.0))), 0.0)
    keep = columns & ((colmax == value[:, np.newaxis])
                      | (finite[:, np.newaxis] & (colmax <= (value + slack)[:, np.newaxis])))
    return value, keep


def solved_games(scenario: Scenario) -> list[GameKey]:
    """Every game :func:`optimal_moves` solves, sorted (see the module docstring)."""
    cells = scenario.cells()
    keys: list[GameKey] = []
    for a in cells:
        for ds in itertools.product(cells, repeat=len(scenario.defenders)):
            if caught_on(scenario, a, ds):
                continue
            for s, target in enumerate(scenario.targets, start=1):
                if a != target:
                    keys.append((a, ds, s))
    keys.sort()
    return keys


def optimal_moves(scenario: Scenario, *, alpha: float | None = None, beta: float | None = None,
                  tol: float = DEFAULT_TOLERANCE) -> OptimalMoves:
    """Solve the matrix game of every state that needs one (module docstring), vectorized over
    states; ``alpha``/``beta`` default to the scenario's ``optimal_rules``.

    With ``k`` defenders a state holds all ``k`` cells and rows are the joint moves, so the work
    grows as ``C**(k + 1)`` states times ``deg**k`` rows.
    """
    alpha = scenario.optimal.alpha if alpha is None else alpha
    beta = scenario.optimal.beta if beta is None else beta
    keys = solved_games(scenario)
    if not keys:
        return OptimalMoves({}, 0, alpha, beta)
    tables = _Tables.build(scenario)
    k = len(scenario.defenders)
    index = tables.index
    att = np.array([index[a] for a, _, _ in keys], dtype=np.int64)
    dfs = np.array([[index[d] for d in ds] for _, ds, _ in keys], dtype=np.int64).reshape(-1, k)
    tgt = np.array([index[scenario.targets[s - 1]] for _, _, s in keys], dtype=np.int64)
    per_state = max(1, tables.att_moves.shape[1] * tables.def_moves.shape[1] ** k)
    chunk = max(1, _CHUNK_ENTRIES // per_state)
    moves: dict[GameKey, tuple[Cell, ...]] = {}
    for start in range(0, len(keys), chunk):
        stop = min(start + chunk, len(keys))
        a_next, keep = _solve_chunk(tables, scenario.rules.capture, att[start:stop],
                                    dfs[start:stop], tgt[start:stop], alpha, beta, tol)
        for offset in range(stop - start):
            chosen = a_next[offset][keep[offset]]
            moves[keys[start + offset]] = tuple(tables.cells[c] for c in sorted(chosen.tolist()))
    return OptimalMoves(moves, len(moves), alpha, beta)


@dataclass(frozen=True, slots=True)
class _Tables:
    """Per-cell tables, cells numbered row by row: padded neighbour lists (-1 = none), centre
    distances and the capture adjacency."""

    cells: tuple[Cell, ...]
    index: Mapping[Cell, int]
    att_moves: IntArray
    def_moves: IntArray
    distance: FloatArray
    adjacency: BoolArray

    @staticmethod
    def build(scenario: Scenario) -> _Tables:
        cells = tuple(scenario.cells())
        index = {c: n for n, c in enumerate(cells)}

        def table(stay: bool) -> IntArray:
            lists = [sorted(index[m] for m in scenario.neighbours(c, stay=stay)) for c in cells]
            width = max((len(x) for x in lists), default=0)
            padded = np.full((len(cells), width), -1, dtype=np.int64)
            for n, row in enumerate(lists):
                padded[n, :len(row)] = row
            return padded

        centres = np.array([cell_centre(scenario, c) for c in cells], dtype=np.float64)
        delta = centres[:, np.newaxis, :] - centres[np.newaxis, :, :]
        distance = np.hypot(delta[..., 0], delta[..., 1])
        coords = np.array(cells, dtype=np.int64)
        step = np.abs(coords[:, np.newaxis, :] - coords[np.newaxis, :, :])
        if scenario.rules.neighbourhood == 4:
            adjacency = step.sum(axis=2) == 1
        else:
            adjacency = step.max(axis=2) == 1
        return _Tables(cells, index, table(scenario.rules.attacker_may_stay),
                       table(scenario.rules.defender_may_stay), distance, adjacency)


def _solve_chunk(tables: _Tables, capture: Capture, att: IntArray, dfs: IntArray, tgt: IntArray,
                 alpha: float, beta: float, tol: float) -> tuple[IntArray, BoolArray]:
    """Min-max of the games of a batch of states; returns the attacker move table (state,
    column) and which columns are kept. Axes of the cost stack: (state, joint row, column)."""
    a_next = tables.att_moves[att]                                    # (S, Ka)
    columns = a_next >= 0
    k = dfs.shape[1]
    per_defender = [tables.def_moves[dfs[:, m]] for m in range(k)]    # k x (S, Kd)
    width = tables.def_moves.shape[1]
    combos = list(itertools.product(range(width), repeat=k))
    joint = np.stack([np.stack([per_defender[m][:, combo[m]] for m in range(k)], axis=-1)
                      for combo in combos], axis=1) if combos else np.empty(
        (len(att), 0, k), dtype=np.int64)                             # (S, R, k)
    rows: BoolArray = np.asarray((joint >= 0).all(axis=2))            # (S, R)
    a_safe = np.where(columns, a_next, 0)[:, np.newaxis, :]           # (S, 1, Ka)
    d_safe = np.where(joint >= 0, joint, 0)                           # (S, R, k)
    captured = np.zeros((*rows.shape, a_next.shape[1]), dtype=bool)   # (S, R, Ka)
    nearest = np.full(captured.shape, np.inf)
    for m in range(k):
        dn = d_safe[:, :, m][:, :, np.newaxis]                        # (S, R, 1)
        hit = a_safe == dn
        if capture is Capture.ADJACENT:
            hit |= tables.adjacency[a_safe, dn]
        elif capture is Capture.SWAP:
            hit |= (a_safe == dfs[:, m][:, np.newaxis, np.newaxis]) & (
                dn == att[:, np.newaxis, np.newaxis])
        captured |= hit
        nearest = np.minimum(nearest, tables.distance[a_safe, dn])
    to_target = tables.distance[a_safe, tgt[:, np.newaxis, np.newaxis]]
    with np.errstate(divide="ignore", invalid="ignore"):
        cost = alpha * to_target + beta / nearest
    cost = np.where(a_safe == tgt[:, np.newaxis, np.newaxis], 0.0, cost)
    cost = np.where(captured, np.inf, cost)
    cost = np.where(rows[:, :, np.newaxis], cost, -np.inf)
    _, keep = _minmax_rows(cost, columns, tol)
    return a_next, keep
