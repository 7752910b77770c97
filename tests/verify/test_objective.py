"""The semantic objective check (``mtdra.verify.objective``): strategies synthesized from generated
specs win their scenario's game; mutants fail, naming the violated objective; the CLI's
``--scenario``.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from profiles import examples
from scenario_gen import scenarios

from mtdra.errors import InputError
from mtdra.gr1 import Products, SolverOptions, synthesize
from mtdra.scenario.generate import generate_int, generate_onehot
from mtdra.scenario.model import Capture, Rules, Scenario, load_scenario
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import Semantics
from mtdra.verify.cli import main
from mtdra.verify.objective import check_objective
from mtdra.verify.report import ViolationKind
from mtdra.verify.scenario_game import GameState, next_phase, over, scenario_realizable
from mtdra.verify.strategy_check import check_strategy

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NO_SWAP = (Capture.SAME_CELL, Capture.ADJACENT)
MUTANTS = settings(max_examples=examples(25), deadline=None,
                   suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
SETTINGS = settings(max_examples=examples(60), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def strategy_of(scenario: Scenario, onehot: bool = False) -> dict[str, Any] | None:
    """The synthesized strategy of the generated spec as parsed JSON, None if unrealizable."""
    text = (generate_onehot if onehot else generate_int)(scenario)
    strategy = synthesize(parse_spec(text), SolverOptions(semantics=scenario.semantics),
                          Products(strategy=True)).explicit()
    return None if strategy is None else json.loads(strategy.to_json())


def position(values: dict[str, Any], k: int) -> GameState:
    """The integer encoding's state (without swap memory)."""
    return GameState((values["ar"], values["ac"]),
                     tuple((values[f"d{n}r"], values[f"d{n}c"]) for n in range(1, k + 1)),
                     values["phase"])


def add_state(data: dict[str, Any], values: dict[str, Any]) -> int:
    """Append a state with ``values`` (and no transitions of its own); its id."""
    new = max(s["id"] for s in data["states"]) + 1
    data["states"].append({"id": new, "values": values, "memory": 0})
    return new


def values_of(data: dict[str, Any]) -> dict[int, dict[str, Any]]:
    return {s["id"]: s["values"] for s in data["states"]}


# --- synthesized strategies pass --------------------------------------------------------


def test_paper_example_strategy_meets_the_objective() -> None:
    scenario = load_scenario(EXAMPLES / "paper_example1.yaml")
    data = strategy_of(scenario)
    assert data is not None
    result = check_objective(data, scenario)
    assert result.ok, result.report()
    assert result.states >= len(data["states"])


@SETTINGS
@given(scenario=scenarios(max_rows=4, max_cols=4, captures=NO_SWAP))
def test_synthesized_strategies_meet_the_objective(scenario: Scenario) -> None:
    data = strategy_of(scenario)
    assume(data is not None)
    assert data is not None
    result = check_objective(data, scenario)
    assert result.ok, result.report()


@settings(max_examples=examples(25), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scenario=scenarios(max_rows=3, max_cols=3, max_targets=2, captures=NO_SWAP))
def test_synthesized_onehot_strategies_meet_the_objective(scenario: Scenario) -> None:
    data = strategy_of(scenario, onehot=True)
    assume(data is not None)
    assert data is not None
    result = check_objective(data, scenario)
    assert result.ok, result.report()


@settings(max_examples=examples(30), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scenario=scenarios(max_rows=3, max_cols=3, captures=(Capture.SWAP,)))
def test_synthesized_swap_strategies_meet_the_objective(scenario: Scenario) -> None:
    data = strategy_of(scenario)
    assume(data is not None)
    assert data is not None
    assert check_objective(data, scenario).ok


def test_a_forced_swap_is_unrealizable() -> None:
    # 1x2: the attacker must step onto P11 as the defender steps onto P12, a swap capture.
    # Before the fix the generated spec forgot the capture a step later and was realizable,
    # and its strategy walked into the swap; both encodings must now be unrealizable, as the
    # reference says.
    scenario = Scenario("swap", 1, 2, ((1, 1),), (1, 2), ((1, 1),),
                        rules=Rules(capture=Capture.SWAP))
    assert not scenario_realizable(scenario)
    for onehot in (False, True):
        assert strategy_of(scenario, onehot) is None


# --- mutants fail -----------------------------------------------------------------------


@st.composite
def won_scenarios(draw: st.DrawFn, mealy: bool = False,
                  both_may_stay: bool = False) -> tuple[Scenario, dict[str, Any]]:
    """A scenario without swap capture and the strategy synthesized for it (if realizable).
    Mutants that change one answer of a Moore strategy break Moore first, hence ``mealy``."""
    scenario = draw(scenarios(max_rows=4, max_cols=4, captures=NO_SWAP,
                              semantics=Semantics.MEALY if mealy else None,
                              both_may_stay=both_may_stay))
    data = strategy_of(scenario)
    assume(data is not None)
    assert data is not None
    return scenario, data


def _open_transitions(scenario: Scenario, data: dict[str, Any]) -> list[dict[str, Any]]:
    """Transitions out of states where the game is not over."""
    values, k = values_of(data), len(scenario.defenders)
    return [t for t in data["transitions"]
            if not over(scenario, position(values[t["from"]], k))]


@MUTANTS
@given(case=won_scenarios(), data=st.data())
def test_dropping_a_transition_is_a_dead_end(case: tuple[Scenario, dict[str, Any]],
                                             data: st.DataObject) -> None:
    scenario, strategy = case
    assume(strategy["transitions"])
    mutant = copy.deepcopy(strategy)
    mutant["transitions"].pop(data.draw(st.integers(0, len(mutant["transitions"]) - 1)))
    violation = check_objective(mutant, scenario).violation
    assert violation is not None and violation.kind == "dead-end", violation
    assert violation.message.startswith("dead end at step")


@MUTANTS
@given(case=won_scenarios())
def test_another_initial_state_is_not_the_start(case: tuple[Scenario, dict[str, Any]]) -> None:
    scenario, strategy = case
    mutant = copy.deepcopy(strategy)
    first = next(s for s in mutant["states"] if s["id"] == mutant["initial"][0])
    others = [c for c in scenario.cells() if c != scenario.attacker]
    assume(others)
    first["values"]["ar"], first["values"]["ac"] = others[0]
    violation = check_objective(mutant, scenario).violation
    assert violation is not None and violation.kind == "init", violation
    assert "is not the start" in violation.message


@MUTANTS
@given(case=won_scenarios(mealy=True), data=st.data())
def test_stepping_onto_the_defender_is_a_capture(case: tuple[Scenario, dict[str, Any]],
                                                 data: st.DataObject) -> None:
    scenario, strategy = case
    values, k = values_of(strategy), len(scenario.defenders)
    stay = scenario.rules.attacker_may_stay
    candidates = [t for t in _open_transitions(scenario, strategy)
                  if (t["inputs"]["d1r"], t["inputs"]["d1c"]) in scenario.neighbours(
                      position(values[t["from"]], k).attacker, stay=stay)]
    assume(candidates)
    mutant = copy.deepcopy(strategy)
    index = strategy["transitions"].index(data.draw(st.sampled_from(candidates)))
    t = mutant["transitions"][index]
    target = dict(values[t["to"]])
    target["ar"], target["ac"] = t["inputs"]["d1r"], t["inputs"]["d1c"]
    t["to"] = add_state(mutant, target)
    violation = check_objective(mutant, scenario).violation
    assert violation is not None and violation.kind == "capture", violation
    assert violation.message.startswith("captured at step")


@MUTANTS
@given(case=won_scenarios(), data=st.data())
def test_raising_the_phase_skips_a_target(case: tuple[Scenario, dict[str, Any]],
                                          data: st.DataObject) -> None:
    scenario, strategy = case
    n = len(scenario.targets)
    values = values_of(strategy)
    candidates = [t for t in strategy["transitions"] if values[t["to"]]["phase"] < n]
    assume(candidates)
    mutant = copy.deepcopy(strategy)
    index = strategy["transitions"].index(data.draw(st.sampled_from(candidates)))
    t = mutant["transitions"][index]
    target = dict(values[t["to"]])
    skipped = scenario.targets[target["phase"]]
    target["phase"] += 1
    t["to"] = add_state(mutant, target)
    violation = check_objective(mutant, scenario).violation
    assert violation is not None and violation.kind == "phase", violation
    assert violation.message.startswith(f"target P{skipped[0]}{skipped[1]} skipped")


@MUTANTS
@given(case=won_scenarios(), data=st.data())
def test_forgetting_a_visited_target_breaks_the_memory(
        case: tuple[Scenario, dict[str, Any]], data: st.DataObject) -> None:
    """The phase is the attacker's memory of the targets it has visited: a move into a state
    that has forgotten the last one is rejected by both checks, each naming what broke."""
    scenario, strategy = case
    values = values_of(strategy)
    candidates = [t for t in strategy["transitions"] if values[t["to"]]["phase"] > 0]
    assume(candidates)
    mutant = copy.deepcopy(strategy)
    index = strategy["transitions"].index(data.draw(st.sampled_from(candidates)))
    t = mutant["transitions"][index]
    target = dict(values[t["to"]])
    target["phase"] -= 1
    t["to"] = add_state(mutant, target)
    violation = check_objective(mutant, scenario).violation
    assert violation is not None and violation.kind == "phase", violation
    assert violation.message.startswith("the phase falls behind")
    spec = parse_spec(mutant["spec"]["text"])
    cex = check_strategy(mutant, spec).counterexample
    assert cex is not None and cex.kind is ViolationKind.SAFETY and cex.part, cex


@pytest.mark.slow
@MUTANTS
@given(case=won_scenarios(mealy=True, both_may_stay=True), data=st.data())
def test_waiting_forever_never_reaches_the_last_target(
        case: tuple[Scenario, dict[str, Any]], data: st.DataObject) -> None:
    # Both may stay: answer "the defenders stay" by staying too, back into the same state.
    scenario, strategy = case
    values, k = values_of(strategy), len(scenario.defenders)

    def waits(t: dict[str, Any]) -> bool:
        now = position(values[t["from"]], k)
        moved = tuple((t["inputs"][f"d{n}r"], t["inputs"][f"d{n}c"]) for n in range(1, k + 1))
        return moved == now.defenders and next_phase(scenario, now) == now.phase

    candidates = [t for t in _open_transitions(scenario, strategy) if waits(t)]
    assume(candidates)
    mutant = copy.deepcopy(strategy)
    index = strategy["transitions"].index(data.draw(st.sampled_from(candidates)))
    mutant["transitions"][index]["to"] = mutant["transitions"][index]["from"]
    violation = check_objective(mutant, scenario).violation
    assert violation is not None and violation.kind == "reach", violation
    assert violation.message.startswith("never reaches the last target")
    assert violation.cycle


def test_variables_that_do_not_fit_the_scenario_are_an_input_error() -> None:
    scenario = load_scenario(EXAMPLES / "paper_example1.yaml")
    data = strategy_of(scenario)
    assert data is not None
    two = Scenario("two", 6, 8, scenario.targets, scenario.attacker, ((4, 1), (6, 8)))
    with pytest.raises(InputError, match="missing d2c, d2r"):
        check_objective(data, two)


# --- the command line -------------------------------------------------------------------


def test_cli_runs_both_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    yaml = EXAMPLES / "paper_example1.yaml"
    scenario = load_scenario(yaml)
    data = strategy_of(scenario)
    assert data is not None
    data["spec"]["text"] = generate_int(scenario)
    good = tmp_path / "good.json"
    good.write_text(json.dumps(data), encoding="utf-8")
    assert main([str(good), "--scenario", str(yaml)]) == 0
    out = capsys.readouterr().out
    assert "spec: verified" in out and "scenario: objective met" in out
    # Starting the attacker elsewhere breaks both the spec's init and the scenario's start.
    data["states"][0]["values"]["ac"] = 3
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data), encoding="utf-8")
    assert main([str(bad), "--scenario", str(yaml), "--json"]) == 1
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["verdict"] == "violated"
    assert verdict["objective"]["kind"] == "init"
    assert main([str(good)]) == 0  # without --scenario: the spec check alone, as before
    assert capsys.readouterr().out.startswith("verified")
