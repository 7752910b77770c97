"""Strategies written by Slugs (``--explicitStrategy --jsonOutput``), checked by ``mtdra-verify``.

The golden files in ``tests/golden`` were written by the real Slugs (built from its public
repository) from our slugsin exports: ``paper_example1.slugs.json`` for the paper's Example 1
(integer encoding) and ``hub.slugs.json`` for ``hub.gr1``, a spec whose strategy needs memory.
Random strategies of ours, written in Slugs' format, must come back verified; their mutants must
not. When ``SLUGS`` names a Slugs binary, Slugs' own strategies for random specs are checked too.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.errors import InputError
from mtdra.exporters.slugsin import export_spec
from mtdra.formats.slugs_names import bit_names, to_slugs
from mtdra.gr1 import Products, SolverOptions, synthesize
from mtdra.scenario.generate import generate_int
from mtdra.scenario.model import load_scenario
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import GR1Spec, Semantics
from mtdra.verify.cli import main
from mtdra.verify.objective import check_objective
from mtdra.verify.report import ViolationKind
from mtdra.verify.slugs_strategy import from_slugs, is_slugs_strategy
from mtdra.verify.strategy_check import check_strategy

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"
PAPER_YAML = ROOT / "examples" / "paper_example1.yaml"
HUB_TEXT = (GOLDEN / "hub.gr1").read_text(encoding="utf-8")
HUB = parse_spec(HUB_TEXT, "hub.gr1")


def slugs_file(name: str) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((GOLDEN / name).read_text(encoding="utf-8"))
    return data


def paper_spec() -> tuple[GR1Spec, str]:
    text = generate_int(load_scenario(PAPER_YAML))
    return parse_spec(text, "paper_example1.gr1"), text


def to_slugs_format(data: dict[str, Any], spec: GR1Spec) -> dict[str, Any]:
    """Our strategy.json written as Slugs writes its explicit strategies (initial nodes first)."""
    bits: list[tuple[str, int]] = []
    names: list[str] = []
    for variable in spec.variables:
        own = [to_slugs(variable.name)] if variable.is_bool else bit_names(variable)
        names += own
        bits += [(variable.name, k) for k in range(len(own))]
    lows = {v.name: 0 if v.is_bool else v.lo for v in spec.variables}
    order = list(data["initial"]) + [s["id"] for s in data["states"]
                                     if s["id"] not in data["initial"]]
    number = {state_id: k for k, state_id in enumerate(order)}
    states = {s["id"]: s for s in data["states"]}
    nodes: dict[str, Any] = {}
    for state_id in order:
        values = states[state_id]["values"]
        nodes[str(number[state_id])] = {
            "rank": states[state_id]["memory"],
            "state": [(int(values[name]) - lows[name]) >> k & 1 for name, k in bits],
            "trans": [number[t["to"]] for t in data["transitions"] if t["from"] == state_id],
        }
    return {"version": 0, "slugs": "0.0.1", "variables": names, "nodes": nodes}


# --- Slugs' own strategies --------------------------------------------------------------


def test_slugs_strategy_for_the_paper_example_is_verified() -> None:
    spec, text = paper_spec()
    raw = slugs_file("paper_example1.slugs.json")
    assert is_slugs_strategy(raw)
    data = from_slugs(raw, spec, text, "paper_example1.gr1")
    result = check_strategy(data, spec)
    assert result.ok, result.report()
    assert (result.states, result.transitions) == (180, 507)
    objective = check_objective(data, load_scenario(PAPER_YAML))
    assert objective.ok, objective.report()


def test_slugs_initial_nodes_are_the_rank_0_nodes_meeting_both_inits() -> None:
    spec, text = paper_spec()
    data = from_slugs(slugs_file("paper_example1.slugs.json"), spec, text, None)
    # Example 1 has one start (attacker in P11, defender in P41): Slugs' node 0.
    assert data["initial"] == [0]
    start = data["states"][0]["values"]
    assert (start["ar"], start["ac"], start["d1r"], start["d1c"]) == (1, 1, 4, 1)


def test_the_hub_strategy_uses_slugs_ranks_as_memory() -> None:
    data = from_slugs(slugs_file("hub.slugs.json"), HUB, HUB_TEXT, "hub.gr1")
    result = check_strategy(data, HUB)
    assert result.ok, result.report()
    memories = {(s["values"]["y"], s["memory"]) for s in data["states"]}
    assert (0, 0) in memories and (0, 1) in memories  # y = 0 is visited with both goals


def test_breaking_the_memory_of_a_slugs_strategy_starves_a_goal() -> None:
    """Send every move into the node of the same valuation with rank 0: the strategy forgets
    which goal it was working on, and at the hub it always takes the same road."""
    raw = slugs_file("hub.slugs.json")
    data = from_slugs(raw, HUB, HUB_TEXT, None)
    forgetful = {tuple(sorted(s["values"].items())): s["id"]
                 for s in data["states"] if s["memory"] == 0}
    by_id = {s["id"]: s for s in data["states"]}
    mutant = copy.deepcopy(raw)
    for node in mutant["nodes"].values():
        node["trans"] = [forgetful.get(tuple(sorted(by_id[t]["values"].items())), t)
                         for t in node["trans"]]
    result = check_strategy(from_slugs(mutant, HUB, HUB_TEXT, None), HUB)
    cex = result.counterexample
    assert cex is not None and cex.kind is ViolationKind.LIVENESS, result.report()
    assert cex.part == "right" and "right is never met" in cex.message


def test_a_dropped_slugs_transition_is_a_dead_end() -> None:
    spec, text = paper_spec()
    raw = slugs_file("paper_example1.slugs.json")
    raw["nodes"]["5"]["trans"].pop()
    cex = check_strategy(from_slugs(raw, spec, text, None), spec).counterexample
    assert cex is not None and cex.kind is ViolationKind.DEAD_END
    assert "state 5 has no transition" in cex.message


def test_a_slugs_move_onto_the_defender_breaks_the_capture_guarantee() -> None:
    """Retarget node 0's first move to a node where the attacker stands on the defender's new
    cell (a node of the same defender move, so the file stays well formed). By parity the two
    are never one step apart after a defender move in Example 1, so the scenario check first
    sees an illegal attacker move; the spec check names the capture guarantee."""
    spec, text = paper_spec()
    raw = slugs_file("paper_example1.slugs.json")
    data = from_slugs(raw, spec, text, None)
    values = {s["id"]: s["values"] for s in data["states"]}
    target = values[raw["nodes"]["0"]["trans"][0]]
    raw["nodes"]["0"]["trans"][0] = _node_like(
        raw, spec, target, ar=target["d1r"], ac=target["d1c"])
    mutant = from_slugs(raw, spec, text, None)
    cex = check_strategy(mutant, spec).counterexample
    assert cex is not None and cex.kind is ViolationKind.SAFETY and cex.step == 1
    assert cex.part is not None and "phi_a" in cex.part, cex.part
    objective = check_objective(mutant, load_scenario(PAPER_YAML))
    assert objective.violation is not None and objective.violation.kind == "movement"


def _node_like(raw: dict[str, Any], spec: GR1Spec, values: dict[str, Any], **change: int) -> int:
    """Add a node (with no successors) holding ``values`` with ``change`` applied; its number."""
    new = {**values, **change}
    lows = {v.name: 0 if v.is_bool else v.lo for v in spec.variables}
    names: list[tuple[str, int]] = []
    for variable in spec.variables:
        width = 1 if variable.is_bool else len(bit_names(variable))
        names += [(variable.name, k) for k in range(width)]
    number = len(raw["nodes"])
    raw["nodes"][str(number)] = {
        "rank": 0, "trans": [],
        "state": [(int(new[name]) - lows[name]) >> k & 1 for name, k in names],
    }
    return number


# --- Slugs' bits of one- and two-value ranges ----------------------------------------------

ONE_VALUE_TEXT = """spec glitchy
env glitches : 0..0
env req : bool
sys pair : 3..4
sys grant : bool
guarantee G (grant' <-> req')
guarantee G F (pair = 4)
guarantee G F (pair = 3)
"""


def _one_value_strategy() -> tuple[GR1Spec, dict[str, Any]]:
    spec = parse_spec(ONE_VALUE_TEXT, "glitchy.gr1")
    strategy = synthesize(spec, SolverOptions(semantics=Semantics.MEALY),
                          Products(strategy=True)).explicit()
    assert strategy is not None
    return spec, to_slugs_format(json.loads(strategy.to_json()), spec)


def test_a_one_value_range_has_no_bit_in_slugs_strategies() -> None:
    """Slugs' compiler gives ``glitches: 0...0`` ceil(log2(1)) = 0 bits, and a two-value range
    one bit, ``pair@0.3.4``; its strategy is read with that layout."""
    spec, raw = _one_value_strategy()
    assert raw["variables"] == ["glitches@0.0.0", "req", "pair@0.3.4", "grant"]
    del raw["variables"][0]
    for node in raw["nodes"].values():
        del node["state"][0]
    data = from_slugs(raw, spec, ONE_VALUE_TEXT, None)
    assert {s["values"]["glitches"] for s in data["states"]} == {0}
    assert {s["values"]["pair"] for s in data["states"]} == {3, 4}
    result = check_strategy(data, spec)
    assert result.ok, result.report()


def test_our_bit_of_a_one_value_range_is_still_read() -> None:
    """Our slugsin export gives a one-value range one bit, never set; Slugs keeps it."""
    spec, raw = _one_value_strategy()
    assert check_strategy(from_slugs(raw, spec, ONE_VALUE_TEXT, None), spec).ok
    raw["nodes"]["0"]["state"][0] = 1
    with pytest.raises(InputError, match=r"glitches = 1 outside 0\.\.0"):
        from_slugs(raw, spec, ONE_VALUE_TEXT, None)


# --- bad input --------------------------------------------------------------------------


@pytest.mark.parametrize(("mutate", "message"), [
    (lambda d: d.pop("nodes"), "nodes: missing"),
    (lambda d: d["variables"].pop(), "variables: missing the spec's bit 'y@1'"),
    (lambda d: d["variables"].__setitem__(0, "stop"), "variables[0]: the spec has no bit 'stop'"),
    (lambda d: d["variables"].__setitem__(2, "go"), "variables[2]: bit 'go' is listed twice"),
    (lambda d: d["nodes"]["2"]["state"].pop(), 'nodes["2"].state: 2 bits, the spec has 3'),
    (lambda d: d["nodes"]["2"]["state"].__setitem__(1, 2),
     'nodes["2"].state[1]: expected 0 or 1, got 2'),
    (lambda d: d["nodes"]["2"].__setitem__("state", [0, 1, 1]),
     'nodes["2"].state: y = 3 outside 0..2'),
    (lambda d: d["nodes"]["2"].__setitem__("rank", 2),
     'nodes["2"].rank: expected a goal index 0..1, got 2'),
    (lambda d: d["nodes"]["2"]["trans"].append(99), 'nodes["2"].trans[2]: no node 99'),
    (lambda d: d["nodes"]["2"]["trans"].append(4),
     'nodes["2"].trans[2]: node 2 has two successors for the same environment move'),
    (lambda d: d["nodes"].__setitem__("x", {}), 'nodes["x"]: a node name must be a number'),
    (lambda d: d["nodes"]["2"].pop("trans"), 'nodes["2"].trans: missing'),
])
def test_malformed_slugs_files_name_the_key_path(mutate: Any, message: str) -> None:
    raw = slugs_file("hub.slugs.json")
    mutate(raw)
    with pytest.raises(InputError) as caught:
        from_slugs(raw, HUB, HUB_TEXT, None)
    assert caught.value.message.startswith(message), str(caught.value)


def test_cli_verifies_a_slugs_file_against_a_spec(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec_file = tmp_path / "hub.gr1"
    spec_file.write_text(HUB_TEXT, encoding="utf-8")
    strategy = str(GOLDEN / "hub.slugs.json")
    assert main([strategy, "--spec", str(spec_file)]) == 0
    assert capsys.readouterr().out.startswith("verified: 8 states, 16 transitions")
    assert main([strategy]) == 2
    assert "a Slugs strategy holds no spec; pass --spec SPEC" in capsys.readouterr().err
    paper = tmp_path / "paper.gr1"
    paper.write_text(paper_spec()[1], encoding="utf-8")
    assert main([str(GOLDEN / "paper_example1.slugs.json"), "--spec", str(paper),
                 "--scenario", str(PAPER_YAML)]) == 0
    assert "objective met" in capsys.readouterr().out
    # The hub spec's bits are not Example 1's: a clear input error, exit 2.
    assert main([str(GOLDEN / "paper_example1.slugs.json"), "--spec", str(spec_file)]) == 2
    assert "variables[0]: the spec has no bit 'd1r@0.1.6'" in capsys.readouterr().err


# --- random specs -----------------------------------------------------------------------


@settings(max_examples=examples(150), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_our_strategies_in_slugs_format_are_verified_and_mutants_are_not(
    data: st.DataObject,
) -> None:
    spec = data.draw(gr1_specs(), label="spec")
    strategy = synthesize(spec, SolverOptions(semantics=Semantics.MEALY),
                          Products(strategy=True)).explicit()
    if strategy is None:
        return
    ours = json.loads(strategy.to_json())
    raw = to_slugs_format(ours, spec)
    result = check_strategy(from_slugs(raw, spec, "", None), spec)
    assert result.ok, result.report()
    # Our strategies hold reachable states and legal moves only: dropping any successor
    # leaves a legal move of a reachable state unanswered, a dead end.
    if not ours["transitions"]:
        return
    node = data.draw(st.sampled_from(sorted({t["from"] for t in ours["transitions"]})),
                     label="node")
    number = [*ours["initial"], *(s["id"] for s in ours["states"]
                                  if s["id"] not in ours["initial"])].index(node)
    mutant = copy.deepcopy(raw)
    successors = mutant["nodes"][str(number)]["trans"]
    successors.pop(data.draw(st.integers(0, len(successors) - 1), label="which"))
    cex = check_strategy(from_slugs(mutant, spec, "", None), spec).counterexample
    assert cex is not None and cex.kind is ViolationKind.DEAD_END


SLUGS = os.environ.get("SLUGS")


@pytest.mark.skipif(SLUGS is None or shutil.which(SLUGS) is None,
                    reason="SLUGS does not name a Slugs binary (users build it themselves)")
@settings(max_examples=int(os.environ.get("SLUGS_EXAMPLES", examples(60))), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_real_slugs_strategies_for_random_specs_are_verified(
    data: st.DataObject, tmp_path_factory: pytest.TempPathFactory
) -> None:
    assert SLUGS is not None
    spec = data.draw(gr1_specs(), label="spec")
    folder = tmp_path_factory.mktemp("slugs")
    source = folder / "spec.slugsin"
    source.write_text(export_spec(spec), encoding="utf-8")
    done = subprocess.run([SLUGS, "--explicitStrategy", "--jsonOutput", str(source)],
                          capture_output=True, text=True, timeout=60, check=False)
    realizable = "Specification is realizable" in done.stderr + done.stdout
    assert realizable == (synthesize(spec, SolverOptions(semantics=Semantics.MEALY),
                                     Products(strategy=True)).explicit() is not None)
    event("realizable" if realizable else "unrealizable")
    if realizable:
        result = check_strategy(from_slugs(json.loads(done.stdout), spec, "", None), spec)
        assert result.ok, result.report()
