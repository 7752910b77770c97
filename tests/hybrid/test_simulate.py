"""``mtdra simulate`` and ``mtdra plot`` on the paper's Example 1: the Fig. 3 defender
sequences, determinism, refusal of a broken strategy, the counterstrategy defender."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mtdra.cli import main
from mtdra.hybrid import sample, simulate_paths
from mtdra.hybrid.closed_loop import run_strategy
from mtdra.hybrid.defenders import parse_defender
from mtdra.hybrid.geometry import Grid
from mtdra.scenario.model import cell_label, load_scenario
from mtdra.verify.run_check import check_run, check_run_dir

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
EXAMPLE1 = EXAMPLES / "paper_example1.yaml"

# paper-notes.md, Fig. 3: the defender's cells and the attacker's cells the paper prints.
FIG3 = {
    "a": ("P41 P31 P21 P22 P32 P33 P34 P44 P45 P46 P47",
          "P11 P12 P13 P23 P24 P25 P35 P36 P37 P47 P57"),
    "b": ("P41 P31 P21 P22 P23 P24 P25 P35 P36 P46 P47",
          "P11 P12 P13 P23 P24 P25 P35 P45 P46 P56 P57"),
}
# What our strategy for Example 1 answers (deterministic; recorded, not the paper's claim).
OURS = {
    "a": "P11 P12 P13 P23 P24 P25 P35 P36 P37 P47 P57",
    "b": "P11 P12 P13 P23 P24 P25 P35 P36 P37 P47 P57",
}


@pytest.fixture(scope="module")
def strategy_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("strategy") / "strategy.json"
    assert main(["synth", str(EXAMPLE1), "-o", str(path)]) == 0
    return path


@pytest.mark.parametrize("figure", ["a", "b"])
def test_fig3_defender_sequences_pass_the_run_checker(strategy_file: Path, figure: str) -> None:
    scenario = load_scenario(EXAMPLE1)
    defender_cells, paper_attacker = FIG3[figure]
    defender = parse_defender("sequence:" + defender_cells.replace(" ", ","), scenario)
    discrete = run_strategy(json.loads(strategy_file.read_text()), scenario, defender, 50)
    assert discrete.outcome == "attacker wins"
    assert " ".join(cell_label(c) for c in discrete.path(1)) == defender_cells
    ours = " ".join(cell_label(c) for c in discrete.path(0))
    assert ours == OURS[figure]
    assert (ours == paper_attacker) == (figure == "a")
    grid = Grid(scenario.rows, scenario.cols, scenario.cell_width, scenario.cell_height)
    run = simulate_paths(grid, [("a", discrete.path(0), 1.0), ("d1", discrete.path(1), 1.0)])
    from run_gen import checker_input

    result = check_run(*checker_input(run, sample(run, 24)))
    assert result.ok, result.report()
    assert result.crossings == 20
    assert result.min_corner_distance > 0.3


def _simulate(out: Path, *extra: str) -> int:
    return main(["simulate", str(EXAMPLE1), "--defender",
                 "sequence:" + FIG3["b"][0].replace(" ", ","), "--frames-per-step", "2",
                 "-o", str(out), *extra])


@pytest.mark.slow
def test_cli_end_to_end_is_byte_identical(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    first, second = tmp_path / "one", tmp_path / "two"
    assert _simulate(first) == 0
    report = capsys.readouterr().out
    assert "verified:" in report and "run check: ok" in report
    assert "attacker: " + OURS["b"] in report
    assert _simulate(second) == 0
    names = sorted(p.name for p in first.iterdir())
    assert names == ["fig1_grid.png", "fig2_automaton.png", "fig3_trajectories.png", "run.gif",
                     "run.json", "strategy.dot", "strategy.json", "trajectory.csv"]
    for name in names:
        assert (first / name).read_bytes() == (second / name).read_bytes(), name
    assert check_run_dir(first).ok
    data = json.loads((first / "run.json").read_text())
    assert data["vehicles"][0]["labels"] == OURS["b"]
    assert data["outcome"] == "attacker wins"
    # mtdra plot redraws the same figures from the saved run.
    redrawn = tmp_path / "redrawn"
    assert main(["plot", str(first), "-o", str(redrawn), "--frames-per-step", "2"]) == 0
    for name in ("fig1_grid.png", "fig2_automaton.png", "fig3_trajectories.png", "run.gif"):
        assert (redrawn / name).read_bytes() == (first / name).read_bytes(), name


def test_a_strategy_that_fails_verification_is_refused(
        strategy_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(strategy_file.read_text())
    data["states"][1]["values"]["ac"] = 5  # the attacker jumps from P11 to P15
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(data, indent=1) + "\n")
    code = main(["simulate", str(broken), "--scenario", str(EXAMPLE1), "--no-gif",
                 "-o", str(tmp_path / "out")])
    assert code == 1
    out = capsys.readouterr().out
    assert "refused" in out and "violated" in out
    assert not (tmp_path / "out" / "run.json").exists()


def test_strategy_input_needs_its_scenario(strategy_file: Path, tmp_path: Path) -> None:
    assert main(["simulate", str(strategy_file), "-o", str(tmp_path)]) == 2


@pytest.mark.parametrize("defender", ["random:7", "greedy", "camp"])
def test_other_defenders_lose_and_pass_the_check(strategy_file: Path, tmp_path: Path,
                                                 defender: str) -> None:
    code = main(["simulate", str(strategy_file), "--scenario", str(EXAMPLE1), "--defender",
                 defender, "--no-gif", "-o", str(tmp_path)])
    assert code == 0
    data = json.loads((tmp_path / "run.json").read_text())
    assert data["outcome"] == "attacker wins"
    assert data["defender"] == defender


def test_unrealizable_scenario_plays_the_counterstrategy(tmp_path: Path) -> None:
    scenario = EXAMPLES / "defender_may_stay.yaml"
    assert main(["simulate", str(scenario), "--steps", "30", "--no-gif",
                 "-o", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "run.json").read_text())
    assert data["outcome"] != "attacker wins"
    assert (tmp_path / "counterstrategy.json").is_file()
    assert check_run_dir(tmp_path).ok
    # The same counterstrategy read from its file gives the same run.
    again = tmp_path / "again"
    assert main(["simulate", str(scenario), "--steps", "30", "--no-gif", "--defender",
                 f"counter:{tmp_path / 'counterstrategy.json'}", "-o", str(again)]) == 0
    assert (again / "trajectory.csv").read_bytes() == (tmp_path / "trajectory.csv").read_bytes()
