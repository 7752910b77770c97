"""The matrix game of Eq. 18, the optimal moves of Eq. 20, ``mtdra game``, ``mtdra reproduce``."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.commands.reproduce import render
from mtdra.scenario.matrix import (
    cell_centre,
    cost_entries,
    cost_matrix,
    game_key,
    minmax,
    optimal_moves,
)
from mtdra.scenario.model import (
    Capture,
    Cell,
    OptimalRules,
    Rules,
    Scenario,
    load_scenario,
)

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE1 = ROOT / "examples" / "paper_example1.yaml"
INF = math.inf


def mtdra(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "mtdra.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120, check=False, cwd=ROOT)


def line(rows: int, cols: int, capture: Capture = Capture.SAME_CELL, *,
         neighbourhood: int = 4, targets: tuple[Cell, ...] = ((1, 1),),
         defenders: int = 1, width: float = 1.0, height: float = 1.0) -> Scenario:
    return Scenario("t", rows, cols, targets, (1, 1), ((rows, cols),) * defenders,
                    rules=Rules(capture=capture, neighbourhood=neighbourhood),
                    cell_width=width, cell_height=height)


# --- cost entries, computed by hand

def test_example2_entries_by_hand() -> None:
    scenario = load_scenario(EXAMPLE1)
    game = cost_matrix(scenario, (1, 1), (6, 1), 1, alpha=1.0, beta=5.0)
    assert game.attacker_moves == ((1, 2), (2, 1))
    assert game.defender_moves == (((5, 1),), ((6, 2),))
    # Centres (x = column - 0.5, y = row - 0.5): T1 = P23 at (2.5, 1.5).
    p12_t = math.hypot(1.5 - 2.5, 0.5 - 1.5)        # sqrt 2
    p21_t = math.hypot(0.5 - 2.5, 1.5 - 1.5)        # 2
    expected = [  # rows P51 (0.5, 4.5), P62 (1.5, 5.5); columns P12, P21
        [p12_t + 5 / math.hypot(1.5 - 0.5, 0.5 - 4.5),
         p21_t + 5 / math.hypot(0.5 - 0.5, 1.5 - 4.5)],
        [p12_t + 5 / math.hypot(1.5 - 1.5, 0.5 - 5.5),
         p21_t + 5 / math.hypot(0.5 - 1.5, 1.5 - 5.5)],
    ]
    np.testing.assert_allclose(game.cost, expected, rtol=0, atol=1e-12)
    assert game.cost[1, 0] == pytest.approx(math.sqrt(2) + 1.0)
    assert minmax(game.cost) == (pytest.approx(max(expected[0][0], expected[1][0])), (0,))


def test_alpha_beta_default_from_scenario() -> None:
    scenario = Scenario("t", 2, 3, ((1, 3),), (1, 1), ((2, 3),),
                        optimal=OptimalRules(True, alpha=2.0, beta=0.5))
    game = cost_matrix(scenario, (1, 1), (2, 3), 1)
    # attacker P12 (1.5, 0.5), defender P22 (1.5, 1.5), target P13 (2.5, 0.5)
    row = game.defender_moves.index(((2, 2),))
    col = game.attacker_moves.index((1, 2))
    assert game.cost[row, col] == pytest.approx(2.0 * 1.0 + 0.5 / 1.0)


def test_cell_size_convention() -> None:
    scenario = line(2, 3, width=2.0, height=0.5, targets=((2, 3),))
    assert cell_centre(scenario, (2, 3)) == (5.0, 0.75)
    game = cost_matrix(scenario, (1, 1), (2, 3), 1, alpha=1.0, beta=1.0)
    col = game.attacker_moves.index((1, 2))      # centre (3.0, 0.25)
    row = game.defender_moves.index(((1, 3),))   # centre (5.0, 0.25)
    assert game.cost[row, col] == pytest.approx(math.hypot(2.0, 0.5) + 1.0 / 2.0)


def test_target_reached_costs_zero_unless_captured() -> None:
    scenario = line(1, 5, targets=((1, 2),))
    game = cost_matrix(scenario, (1, 1), (1, 4), 1, alpha=1.0, beta=1.0)
    assert game.attacker_moves == ((1, 2),)
    assert [r for (r,) in game.defender_moves] == [(1, 3), (1, 5)]
    assert game.cost[:, 0].tolist() == [0.0, 0.0]
    caught = cost_matrix(scenario, (1, 1), (1, 3), 1, alpha=1.0, beta=1.0)
    assert caught.defender_moves == (((1, 2),), ((1, 4),))
    assert caught.cost[:, 0].tolist() == [INF, 0.0]


# --- capture rules

def test_same_cell_capture_is_infinite() -> None:
    game = cost_matrix(line(1, 5, targets=((1, 5),)), (1, 1), (1, 3), 1, alpha=1.0, beta=1.0)
    assert game.cost.tolist() == [[INF], [1.0 / 2.0 + 3.0]]       # rows P12, P14


def test_adjacent_capture_is_infinite() -> None:
    scenario = line(1, 6, Capture.ADJACENT, targets=((1, 6),))
    game = cost_matrix(scenario, (1, 1), (1, 4), 1, alpha=1.0, beta=1.0)
    # a' = P12; d' = P13 is next to it, d' = P15 is three cells away
    assert [r for (r,) in game.defender_moves] == [(1, 3), (1, 5)]
    assert game.cost[:, 0].tolist() == [INF, 4.0 + 1.0 / 3.0]
    same = cost_matrix(line(1, 6, targets=((1, 6),)), (1, 1), (1, 4), 1, alpha=1.0, beta=1.0)
    assert same.cost[0, 0] == pytest.approx(4.0 + 1.0)


def test_adjacent_capture_with_diagonals() -> None:
    scenario = line(3, 3, Capture.ADJACENT, neighbourhood=8, targets=((3, 1),))
    game = cost_matrix(scenario, (1, 1), (3, 3), 1, alpha=1.0, beta=1.0)
    col = game.attacker_moves.index((1, 2))
    row = game.defender_moves.index(((2, 3),))     # diagonal to P12: a capture under 8
    assert game.cost[row, col] == INF
    four = line(3, 3, Capture.ADJACENT, targets=((3, 1),))
    four_game = cost_matrix(four, (1, 1), (3, 3), 1, alpha=1.0, beta=1.0)
    col4 = four_game.attacker_moves.index((1, 2))
    row4 = four_game.defender_moves.index(((2, 3),))
    assert four_game.cost[row4, col4] == pytest.approx(math.hypot(1.0, 2.0) + 1 / math.sqrt(2))


def test_swap_capture_is_infinite() -> None:
    swap = cost_matrix(line(1, 3, Capture.SWAP, targets=((1, 3),)), (1, 1), (1, 2), 1,
                       alpha=1.0, beta=1.0)
    assert swap.attacker_moves == ((1, 2),)
    assert [r for (r,) in swap.defender_moves] == [(1, 1), (1, 3)]
    assert swap.cost[:, 0].tolist() == [INF, 1.0 + 1.0]  # d' = P11 crosses the edge P11-P12
    same = cost_matrix(line(1, 3, targets=((1, 3),)), (1, 1), (1, 2), 1, alpha=1.0, beta=1.0)
    assert same.cost[:, 0].tolist() == [1.0 + 1.0, 1.0 + 1.0]


def test_two_defenders_rows_are_joint_moves_and_nearest_counts() -> None:
    scenario = Scenario("t", 1, 6, ((1, 6),), (1, 1), ((1, 4), (1, 6)))
    game = cost_matrix(scenario, (1, 1), ((1, 4), (1, 6)), 1, alpha=1.0, beta=1.0)
    assert game.defender_moves == (((1, 3), (1, 5)), ((1, 5), (1, 5)))
    assert game.cost[:, 0].tolist() == [4.0 + 1.0 / 1.0, 4.0 + 1.0 / 3.0]


# --- min-max

def test_ties_are_kept_whole() -> None:
    cost = np.array([[1.0, 4.0, 2.0, 3.0], [3.0, 1.0, 3.0 + 1e-12, 5.0]])
    assert minmax(cost) == (3.0, (0, 2))
    assert minmax(np.array([[4.0, 4.0, 4.0]])) == (4.0, (0, 1, 2))
    assert minmax(np.array([[1.0, 1.0 + 1e-6]])) == (1.0, (0,))
    # relative tolerance for large values
    assert minmax(np.array([[1e6, 1e6 * (1 + 1e-10)]]))[1] == (0, 1)


def test_minmax_corner_cases() -> None:
    assert minmax(np.array([[INF, INF], [1.0, 2.0]])) == (INF, (0, 1))
    assert minmax(np.array([[INF, 1.0], [1.0, 2.0]])) == (2.0, (1,))
    assert minmax(np.empty((0, 3))) == (-INF, (0, 1, 2))
    assert minmax(np.empty((2, 0))) == (INF, ())


# --- optimal_moves against a plain-Python oracle

def _oracle(scenario: Scenario, alpha: float, beta: float) -> dict[object, tuple[Cell, ...]]:
    """Plain loops, written from the contract, sharing no code with the module."""
    rules = scenario.rules
    cells = scenario.cells()
    targets = scenario.targets

    def centre(c: Cell) -> tuple[float, float]:
        return ((c[1] - 0.5) * scenario.cell_width, (c[0] - 0.5) * scenario.cell_height)

    def dist(p: Cell, q: Cell) -> float:
        (x1, y1), (x2, y2) = centre(p), centre(q)
        return math.hypot(x1 - x2, y1 - y2)

    def near(p: Cell, q: Cell) -> bool:
        di, dj = abs(p[0] - q[0]), abs(p[1] - q[1])
        return (di + dj == 1) if rules.neighbourhood == 4 else (max(di, dj) == 1)

    def moves(c: Cell, stay: bool) -> list[Cell]:
        steps = ([(-1, 0), (1, 0), (0, -1), (0, 1)] if rules.neighbourhood == 4 else
                 [(x, y) for x in (-1, 0, 1) for y in (-1, 0, 1) if (x, y) != (0, 0)])
        out = [(c[0] + x, c[1] + y) for x, y in steps] + ([c] if stay else [])
        return sorted(m for m in out if m in cells)

    result: dict[object, tuple[Cell, ...]] = {}
    for a in cells:
        for ds in itertools.product(cells, repeat=len(scenario.defenders)):
            if a in ds or (rules.capture is Capture.ADJACENT and any(near(a, d) for d in ds)):
                continue
            for phase in range(len(targets)):
                s = phase + 1
                if a == targets[s - 1]:
                    if s == len(targets):
                        continue
                    s += 1
                key = (a, ds, s)
                t = targets[s - 1]
                best: float | None = None
                column_max: dict[Cell, float] = {}
                for an in moves(a, rules.attacker_may_stay):
                    worst = -INF
                    for dn in itertools.product(*(moves(d, rules.defender_may_stay) for d in ds)):
                        caught = any(
                            an == e or (rules.capture is Capture.ADJACENT and near(an, e))
                            or (rules.capture is Capture.SWAP and an == d and e == a)
                            for d, e in zip(ds, dn, strict=True))
                        if caught:
                            cost = INF
                        elif an == t:
                            cost = 0.0
                        else:
                            cost = alpha * dist(an, t) + beta / min(dist(an, e) for e in dn)
                        worst = max(worst, cost)
                    column_max[an] = worst
                    best = worst if best is None else min(best, worst)
                kept = []
                for an, worst in column_max.items():
                    assert best is not None
                    if worst == best or (math.isfinite(best) and
                                         worst <= best + 1e-9 * max(1.0, abs(best))):
                        kept.append(an)
                result[key] = tuple(sorted(kept))
    return result


@st.composite
def scenarios(draw: st.DrawFn) -> tuple[Scenario, float, float]:
    rows = draw(st.integers(1, 3))
    cols = draw(st.integers(1, 4))
    grid = [(i, j) for i in range(1, rows + 1) for j in range(1, cols + 1)]
    obstacles = draw(st.sets(st.sampled_from(grid), max_size=max(0, len(grid) - 2)))
    free = [c for c in grid if c not in obstacles]
    targets = draw(st.lists(st.sampled_from(free), min_size=1, max_size=min(3, len(free)),
                            unique=True))
    k = draw(st.integers(1, 2))
    defenders = tuple(draw(st.sampled_from(free)) for _ in range(k))
    rules = Rules(draw(st.booleans()), draw(st.booleans()), draw(st.sampled_from(list(Capture))),
                  draw(st.sampled_from([4, 8])))
    alpha = draw(st.sampled_from([0.0, 1.0, 0.3, 2.5]))
    beta = draw(st.sampled_from([0.0, 5.0, 1.7]))
    scenario = Scenario("r", rows, cols, tuple(targets), draw(st.sampled_from(free)), defenders,
                        frozenset(obstacles), rules,
                        cell_width=draw(st.sampled_from([1.0, 2.0])),
                        cell_height=draw(st.sampled_from([1.0, 0.5])))
    return scenario, alpha, beta


@settings(max_examples=examples(150), deadline=None)
@given(scenarios())
def test_optimal_moves_equal_plain_loops(case: tuple[Scenario, float, float]) -> None:
    scenario, alpha, beta = case
    result = optimal_moves(scenario, alpha=alpha, beta=beta)
    expected = _oracle(scenario, alpha, beta)
    assert dict(result.moves) == expected
    assert result.games == len(expected)
    assert list(result.moves) == sorted(result.moves)
    # every state that is not over maps to a solved game
    for a in scenario.cells():
        for ds in itertools.product(scenario.cells(), repeat=len(scenario.defenders)):
            for phase in range(len(scenario.targets) + 1):
                key = game_key(scenario, a, ds, phase)
                assert key is None or key in result.moves


def test_example1_count_and_formula() -> None:
    scenario = load_scenario(EXAMPLE1)
    result = optimal_moves(scenario)
    c, k = 48, 3
    assert result.games == k * (c - 1) ** 2 == 6627
    assert result.games - k * c * (c - 2) == k          # Remark 1
    assert k * c * (c - 1) - result.games == k * (c - 1)  # Eq. 20 range: attacker on T_s
    assert result.moves[((1, 1), ((6, 1),), 1)] == ((1, 2),)


@pytest.mark.parametrize(("rows", "cols", "n"), [(1, 3, 1), (2, 3, 2), (3, 4, 3), (4, 2, 2)])
def test_count_formula_one_defender_same_cell(rows: int, cols: int, n: int) -> None:
    cells = [(i, j) for i in range(1, rows + 1) for j in range(1, cols + 1)]
    scenario = Scenario("t", rows, cols, tuple(cells[-n:]), (1, 1), ((rows, cols),))
    assert optimal_moves(scenario).games == n * (len(cells) - 1) ** 2


def test_cost_entries_takes_any_moves() -> None:
    scenario = load_scenario(EXAMPLE1)
    cost = cost_entries(scenario, (1, 1), ((6, 1),), ((1, 2),), (((5, 2),),), (2, 3),
                        alpha=1.0, beta=5.0)
    assert cost.tolist() == [[pytest.approx(math.sqrt(2) + 5 / 4)]]


# --- mtdra game

def test_game_cli_prints_matrix_value_and_argmin() -> None:
    result = mtdra("game", EXAMPLE1, "--attacker", "P11", "--defender", "P61", "--target", "P23",
                   "--alpha", "1", "--beta", "5")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert "defender \\ attacker    P12    P21" in lines
    assert "P51                  2.627  3.667" in lines
    assert "P62                  2.414  3.213" in lines
    assert "column max           2.627  3.667" in lines
    assert "min-max value: 2.627" in lines
    assert lines[-1] == "argmin (attacker moves kept by Eq. 20): P12"
    again = mtdra("game", EXAMPLE1, "--attacker", "1,1", "--defender", "[6, 1]", "--target", "T1")
    assert again.stdout == result.stdout


def test_game_cli_alpha_changes_the_matrix() -> None:
    result = mtdra("game", EXAMPLE1, "--attacker", "P11", "--defender", "P61", "--alpha", "0",
                   "--beta", "5")
    assert result.returncode == 0, result.stderr
    assert "P62                  1.000  1.213" in result.stdout.splitlines()


@pytest.mark.parametrize(("args", "message"), [
    (["--attacker", "P71"], "--attacker: P71 is outside the 6 x 8 grid"),
    (["--defender", "P09"], "--defender: P09 is outside the 6 x 8 grid"),
    (["--attacker", "Q1"], "--attacker: 'Q1' is not a cell"),
    (["--target", "P24"], "--target: P24 is not a target of the scenario (T1 = P23, T2 = P35"),
    (["--target", "T4"], "--target: T4 is not a target"),
    (["--attacker", "P41"], "the attacker on P41 is already caught"),
    (["--attacker", "P23"], "the attacker already stands on the target P23"),
    (["--defender", "P61", "--defender", "P62"], "the scenario has 1 defender(s)"),
])
def test_game_cli_bad_input_exits_2(args: list[str], message: str) -> None:
    result = mtdra("game", EXAMPLE1, *args)
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr.startswith("mtdra game: error: ")
    assert message in result.stderr


# --- mtdra reproduce

@pytest.mark.slow
def test_reproduce_is_byte_identical(tmp_path: Path) -> None:
    # One run of the command against this process's render(): with the committed file (written
    # by an earlier run, see the next test) that is three runs giving the same bytes.
    first = tmp_path / "a.md"
    assert mtdra("reproduce", "-o", first).returncode == 0
    assert first.read_text(encoding="utf-8") == render()


def test_committed_reproduction_is_fresh() -> None:
    committed = ROOT / "docs" / "reproduction.md"
    assert committed.read_text(encoding="utf-8") == render(), (
        "docs/reproduction.md is stale: run `mtdra reproduce`")


def test_reproduction_reports_the_computed_numbers() -> None:
    text = render()
    assert "| P62 | 2.414 | 3.213 |" in text
    assert "| P52 | 2.25 | 2.58 |" in text
    assert "| games `optimal_moves` solves | 6627 |" in text
    assert "Readings with the stated target P23 that reproduce the printed entries: 0" in text


def test_reproduce_unwritable_exits_2(tmp_path: Path) -> None:
    result = mtdra("reproduce", "-o", tmp_path / "missing" / "r.md")
    assert result.returncode == 2
    assert "cannot write the file" in result.stderr


def test_reproduction_reports_the_fig3_findings() -> None:
    text = render()
    fig3a = text.split("### Fig. 3 (a)")[1].split("### Fig. 3 (b)")[0]
    assert "| mealy, no optimal rules | reproduces the run exactly |" in fig3a
    assert "| 5 | 9 of 10 moves | step 8: P37 -> P47, min-max moves P38 |" in fig3a
    fig3b = text.split("### Fig. 3 (b)")[1].split("## Realizability")[0]
    assert "| mealy, no optimal rules | diverges at step 7 |" in fig3b
    assert "| no | same_cell | alpha = 1, beta = 5 | mealy | unrealizable |" in text


def test_reproduction_reports_the_literal_formulas() -> None:
    text = render().split("## The formulas as printed")[1]
    assert "against its own (printed) formulas: verified" in text
    assert "against the scenario's objective (targets in order, never captured): violated" in text
    assert "the defender has no legal move from it" in text
