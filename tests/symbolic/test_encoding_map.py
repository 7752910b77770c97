"""A strategy for the one-hot encoding, translated state by state into the integer encoding,
is a strategy for the integer spec: the independent verifier accepts it there. This shows that
the two encodings are the same game, not only that they give the same verdict."""

from __future__ import annotations

import json
from typing import Any

from hypothesis import HealthCheck, assume, given, settings
from profiles import examples
from scenario_gen import scenarios

from mtdra.gr1 import Products, SolverOptions, synthesize
from mtdra.scenario.generate import generate_int, generate_onehot
from mtdra.scenario.model import Capture, Cell, Scenario
from mtdra.spec import parse_spec
from mtdra.verify.strategy_check import check_strategy


def _cell(values: dict[str, Any], vehicle: str, scenario: Scenario) -> Cell:
    cells = [(i, j) for i in range(1, scenario.rows + 1) for j in range(1, scenario.cols + 1)
             if values[f"{vehicle}[{i}][{j}]"]]
    assert len(cells) == 1, (vehicle, cells)
    return cells[0]


def _translate(values: dict[str, Any], scenario: Scenario, env_only: bool) -> dict[str, Any]:
    """One-hot values (all variables, or only the environment's) in the integer encoding."""
    k = len(scenario.defenders)
    one_defender = ["d"] if k == 1 else [f"d{n + 1}" for n in range(k)]
    prev = ["pd"] if k == 1 else [f"pd{n + 1}" for n in range(k)]
    out: dict[str, Any] = {}
    pairs = list(zip(one_defender, [f"d{n + 1}" for n in range(k)], strict=True))
    if "pa[1][1]" in values:
        pairs += [("pa", "pa"), *zip(prev, [f"pd{n + 1}" for n in range(k)], strict=True)]
    for onehot, integer in pairs:
        r, c = _cell(values, onehot, scenario)
        out[f"{integer}r"], out[f"{integer}c"] = r, c
    if not env_only:
        out["ar"], out["ac"] = _cell(values, "a", scenario)
        n = len(scenario.targets)
        out["phase"] = sum(bool(values[f"t[{s}]"]) for s in range(2, n + 1)) + int(
            bool(values["Accomplished"]))
    return out


def _mapped(onehot: dict[str, Any], integer_text: str, scenario: Scenario) -> dict[str, Any]:
    spec = parse_spec(integer_text)
    names = [v.name for v in spec.variables]
    variables = [{"name": v.name, "owner": v.owner.value,
                  **({"type": "bool"} if v.is_bool else {"type": "int", "lo": v.lo, "hi": v.hi}),
                  "auxiliary": v.auxiliary} for v in spec.variables]
    states = []
    for state in onehot["states"]:
        values = _translate(state["values"], scenario, env_only=False)
        states.append({"id": state["id"], "values": {n: values[n] for n in names},
                       "memory": state["memory"]})
    env_names = [v.name for v in spec.env_vars]
    transitions = []
    for t in onehot["transitions"]:
        inputs = _translate(t["inputs"], scenario, env_only=True)
        transitions.append({"from": t["from"], "inputs": {n: inputs[n] for n in env_names},
                            "to": t["to"]})
    return {**onehot, "spec": {"name": spec.name, "filename": None, "text": integer_text},
            "variables": variables, "states": states, "transitions": transitions}


@settings(max_examples=examples(80), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scenario=scenarios(max_rows=3, max_cols=3, max_targets=2))
def test_onehot_strategies_are_integer_strategies(scenario: Scenario) -> None:
    # The plain one-hot solve of two defenders with swap capture can take minutes even on
    # 3 x 3 (tests/gr1/test_exclusive.py covers that case through the exclusive groups).
    assume(len(scenario.defenders) == 1 or scenario.rules.capture is not Capture.SWAP)
    onehot = synthesize(parse_spec(generate_onehot(scenario)),
                        SolverOptions(semantics=scenario.semantics),
                        Products(strategy=True)).explicit()
    integer_text = generate_int(scenario)
    if onehot is None:
        assert synthesize(parse_spec(integer_text), SolverOptions(semantics=scenario.semantics),
                          Products(strategy=True)).explicit() is None
        return
    mapped = _mapped(json.loads(onehot.to_json()), integer_text, scenario)
    result = check_strategy(mapped, parse_spec(integer_text))
    assert result.ok, result.report()
