"""The verifier's symbolic mode (``mtdra.verify.symbolic_check``) against its explicit mode.

Both search breadth first, so on any strategy they agree on the verdict, on the step of the
first safety-like violation (init, dead end, safety, Moore; two kinds may show at the same
step, so the kind itself may differ) and on the goal a liveness violation starves (both try the
goals in order, and whether a goal can be starved does not depend on the method). Every
symbolic counterexample is also checked to be a real path of the strategy.
"""

from __future__ import annotations

import copy
import itertools
import json
from pathlib import Path
from typing import Any

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from profiles import examples
from test_verify_strategy import merge_memory

from mtdra.formats.strategy_file import read_strategy
from mtdra.gr1 import DEFAULT_OPTIONS, Products, SolverOptions, synthesize
from mtdra.scenario.generate import generate_onehot
from mtdra.scenario.model import load_scenario
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics
from mtdra.verify.cli import main
from mtdra.verify.evaluate import holds
from mtdra.verify.report import CheckResult, ViolationKind
from mtdra.verify.strategy_check import check_strategy_file
from mtdra.verify.symbolic_check import check_strategy_symbolically

ROOT = Path(__file__).resolve().parents[2]
HUB_TEXT = (ROOT / "tests" / "golden" / "hub.gr1").read_text(encoding="utf-8")


def both(data: dict[str, Any], spec: GR1Spec) -> tuple[CheckResult, CheckResult]:
    strategy = read_strategy(data, spec)
    return check_strategy_file(strategy, spec), check_strategy_symbolically(strategy, spec)


def assert_agree(data: dict[str, Any], spec: GR1Spec) -> CheckResult:
    explicit, symbolic = both(data, spec)
    assert explicit.ok == symbolic.ok, (explicit.report(), symbolic.report())
    if explicit.ok:
        assert (explicit.states, explicit.transitions) == (symbolic.states, symbolic.transitions)
        return symbolic
    one, other = explicit.counterexample, symbolic.counterexample
    assert one is not None and other is not None
    assert (one.kind is ViolationKind.LIVENESS) == (other.kind is ViolationKind.LIVENESS), (
        explicit.report(), symbolic.report())
    if one.kind is ViolationKind.LIVENESS:
        assert one.part == other.part
        assert other.cycle
    else:
        assert one.step == other.step, (explicit.report(), symbolic.report())
    assert_real_path(data, symbolic)
    return symbolic


def assert_real_path(data: dict[str, Any], result: CheckResult) -> None:
    """The stem starts at an initial state; each step follows a transition of the strategy;
    a cycle returns to the stem's last state."""
    cex = result.counterexample
    assert cex is not None
    steps = [*cex.stem, *cex.cycle]
    if not steps:
        return
    moves = {(t["from"], t["to"]) for t in data["transitions"]}
    values = {s["id"]: s["values"] for s in data["states"]}
    assert steps[0].state in data["initial"]
    for step in steps:
        assert dict(step.values) == values[step.state]
    for before, after in itertools.pairwise(steps):
        assert (before.state, after.state) in moves
    if cex.cycle:
        assert cex.cycle[-1].state == cex.stem[-1].state


def mutate(data: dict[str, Any], spec: GR1Spec, draw: st.DataObject,
           starve: bool = False) -> dict[str, Any]:
    """Starve a goal (``starve``); or redirect transitions to states holding the same inputs,
    drop one, change an initial state, or relabel as Moore."""
    mutant = copy.deepcopy(data)
    env = [v.name for v in spec.env_vars]
    states = mutant["states"]
    values = {s["id"]: s["values"] for s in states}
    if starve:
        # Redirect each move that meets a goal, or enters a state where it holds, to a state
        # with the same inputs where neither happens and the system's safety holds.
        goal = draw.draw(st.sampled_from(spec.sys_liveness), label="goal")

        def feeds(source: dict[str, Any], target: dict[str, Any]) -> bool:
            return holds(goal, source, target) or holds(goal, target, target)

        for t in mutant["transitions"]:
            if feeds(values[t["from"]], values[t["to"]]):
                others = [i for i, v in values.items()
                          if all(v[n] == t["inputs"][n] for n in env)
                          and not feeds(values[t["from"]], v)
                          and all(holds(f, values[t["from"]], v) for f in spec.sys_safety)]
                if others:
                    t["to"] = draw.draw(st.sampled_from(others), label="target")
        return mutant
    for _ in range(draw.draw(st.integers(0, 3), label="redirects")):
        if not mutant["transitions"]:
            break
        t = draw.draw(st.sampled_from(mutant["transitions"]), label="transition")
        same = [s["id"] for s in states if all(s["values"][n] == t["inputs"][n] for n in env)]
        t["to"] = draw.draw(st.sampled_from(same), label="target")
    if mutant["transitions"] and draw.draw(st.integers(0, 3), label="drop") == 0:
        mutant["transitions"].pop(draw.draw(st.integers(0, len(mutant["transitions"]) - 1)))
    if states and draw.draw(st.integers(0, 5), label="initial") == 0:
        mutant["initial"] = [draw.draw(st.sampled_from([s["id"] for s in states]))]
    if draw.draw(st.integers(0, 3), label="moore") == 0:
        mutant["semantics"] = "moore"
    return mutant


@settings(max_examples=examples(600), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), starve=st.booleans())
def test_symbolic_and_explicit_modes_agree(data: st.DataObject, starve: bool) -> None:
    semantics = data.draw(st.sampled_from(Semantics), label="semantics")
    spec = data.draw(gr1_specs(min_sys_liveness=1, moore=semantics is Semantics.MOORE,
                               max_env_bits=3, max_sys_bits=3), label="spec")
    init = data.draw(st.sampled_from(InitMode), label="init")
    strategy = synthesize(spec, SolverOptions(semantics=semantics, init=init),
                          Products(strategy=True)).explicit()
    if strategy is None:
        return
    ours = json.loads(strategy.to_json())
    assert assert_agree(ours, spec).ok
    verdict = assert_agree(mutate(ours, spec, data, starve), spec)
    event("verified" if verdict.counterexample is None else verdict.counterexample.kind.value)


@pytest.mark.slow
def test_the_paper_example_in_one_hot_propositions_is_verified() -> None:
    text = generate_onehot(load_scenario(ROOT / "examples" / "paper_example1.yaml"))
    spec = parse_spec(text)
    strategy = synthesize(spec, DEFAULT_OPTIONS, Products(strategy=True)).explicit()
    assert strategy is not None
    result = check_strategy_symbolically(read_strategy(json.loads(strategy.to_json()), spec),
                                         spec)
    assert result.ok and (result.states, result.transitions) == (180, 507), result.report()


def test_breaking_the_memory_starves_a_goal_in_symbolic_mode() -> None:
    spec = parse_spec(HUB_TEXT, "hub.gr1")
    strategy = synthesize(spec, DEFAULT_OPTIONS, Products(strategy=True)).explicit()
    assert strategy is not None
    data = json.loads(strategy.to_json())
    merge_memory(data)
    result = assert_agree(data, spec)
    cex = result.counterexample
    assert cex is not None and cex.kind is ViolationKind.LIVENESS and cex.part in ("left",
                                                                                    "right")


def test_cli_symbolic_mode(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = parse_spec(HUB_TEXT, "hub.gr1")
    strategy = synthesize(spec, DEFAULT_OPTIONS, Products(strategy=True)).explicit()
    assert strategy is not None
    path = tmp_path / "hub.json"
    path.write_text(strategy.to_json(), encoding="utf-8")
    assert main([str(path), "--symbolic"]) == 0
    assert capsys.readouterr().out.startswith("verified: 8 states, 16 transitions")
    data = json.loads(strategy.to_json())
    data["transitions"].pop()
    path.write_text(json.dumps(data), encoding="utf-8")
    assert main([str(path), "--symbolic", "--json"]) == 1
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["verdict"] == "violated" and verdict["kind"] == "dead-end"
