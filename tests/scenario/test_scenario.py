"""Scenario files, the generator and its insights, through the public API and the CLI."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest

from mtdra.errors import InputError
from mtdra.gr1 import SolverOptions, solve
from mtdra.scenario.generate import generate, generate_literal
from mtdra.scenario.insights import explain
from mtdra.scenario.model import (
    Capture,
    OptimalRules,
    Rules,
    Scenario,
    load_scenario,
    parse_scenario,
)
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import Semantics

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_example1.yaml"

VALID = """\
grid: {rows: 3, cols: 4}
targets: [P12, P34]
attacker: {start: P11}
defenders: [{start: P33}]
"""


@pytest.mark.parametrize(("text", "fragment"), [
    ("grid: {rows: 3, cols: 4}\n", "targets: missing"),
    (VALID.replace("P34", "P44"), "targets[1]: P44 is outside the 3 x 4 grid"),
    (VALID.replace("P34", "P12"), "targets[1]: duplicate target P12"),
    (VALID + "colour: red\n", "colour: unknown key"),
    (VALID.replace("rows: 3", "rows: three"), "grid.rows: expected an integer, found the text"),
    (VALID.replace("rows: 3", "rows: 0"), "grid.rows: must be at least 1"),
    (VALID + "obstacles: [P11]\n", "attacker.start: start P11 is an obstacle"),
    (VALID + "obstacles: [P33]\n", "defenders[0].start: start P33 is an obstacle"),
    (VALID + "obstacles: [P12]\n", "targets[0]: target P12 is an obstacle"),
    (VALID.replace("P11", "Q11"), "attacker.start: 'Q11' is not a cell"),
    (VALID.replace("[{start: P33}]", "[]"), "defenders: expected a non-empty list"),
    (VALID + "rules: {capture: bump}\n", "rules.capture: 'bump' is not one of"),
    (VALID + "rules: {neighbourhood: 6}\n", "rules.neighbourhood: expected 4 or 8"),
    (VALID + "rules: {defender_may_stay: 1}\n", "rules.defender_may_stay: expected true or false"),
    (VALID + "semantics: simultaneous\n", "semantics: 'simultaneous' is not one of mealy, moore"),
    (VALID + "vmax: -1\n", "vmax: must be positive"),
    (VALID + "rules: {speed: 2}\n", "rules.speed: unknown key"),
    ("[1, 2\n", "s.yaml:2:1: error: not valid YAML"),
    # A key given twice: the loader would keep the last one without a word.
    (VALID.replace("cols: 4}", "cols: 4, rows: 5}"), "s.yaml:1:26: error: grid.rows: given twice"),
    (VALID + "targets: [P11]\n", "s.yaml:5:1: error: targets: given twice"),
    (VALID.replace("[{start: P33}]", "[{start: P33}, {start: P13, start: P14}]"),
     "s.yaml:4:40: error: defenders[1].start: given twice"),
])
def test_bad_scenarios_name_the_key(text: str, fragment: str) -> None:
    with pytest.raises(InputError) as caught:
        parse_scenario(text, "s.yaml")
    assert fragment in str(caught.value)
    assert str(caught.value).startswith("s.yaml")


def test_cells_in_both_notations() -> None:
    a = parse_scenario(VALID, "a.yaml")
    b = parse_scenario(VALID.replace("P12, P34", "[1, 2], [3, 4]"), "b.yaml")
    assert a.targets == b.targets == ((1, 2), (3, 4))


def _small(**rules: object) -> Scenario:
    base = Scenario("small", 3, 3, ((1, 3), (3, 3)), (1, 1), ((3, 1),))
    return dataclasses.replace(base, rules=dataclasses.replace(Rules(), **rules))


CASES = [
    {},
    {"defender_may_stay": True},
    {"attacker_may_stay": True, "defender_may_stay": True},
    {"capture": Capture.ADJACENT},
    {"capture": Capture.SWAP},
    {"capture": Capture.SWAP, "defender_may_stay": True},
    {"neighbourhood": 8, "defender_may_stay": True},
]


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
@pytest.mark.parametrize("rules", CASES, ids=lambda r: ",".join(f"{k}={v}" for k, v in r.items())
                         or "paper-rules")
def test_encodings_agree(rules: dict[str, object], semantics: Semantics) -> None:
    scenario = dataclasses.replace(_small(**rules), semantics=semantics)
    verdicts = {enc: solve(parse_spec(generate(scenario, enc)),
                           SolverOptions(semantics=semantics)).realizable
                for enc in ("int", "onehot")}
    assert verdicts["int"] == verdicts["onehot"]


def test_paper_example_verdicts() -> None:
    paper = load_scenario(PAPER)
    stays = load_scenario(ROOT / "examples" / "defender_may_stay.yaml")
    for semantics in Semantics:
        assert solve(parse_spec(generate(paper)), SolverOptions(semantics=semantics)).realizable
        assert not solve(parse_spec(generate(stays)), SolverOptions(semantics=semantics)).realizable


def test_literal_only_for_the_paper_rules() -> None:
    paper = load_scenario(PAPER)
    text = generate_literal(paper)
    assert "# LITERAL" in text
    parse_spec(text)
    with pytest.raises(InputError, match="only for its rules"):
        generate_literal(dataclasses.replace(paper, rules=Rules(defender_may_stay=True)))


def test_insights() -> None:
    paper = explain(load_scenario(PAPER))
    assert any("different colour" in fact and "vacuous" in fact for fact in paper)
    stays = explain(load_scenario(ROOT / "examples" / "defender_may_stay.yaml"))
    assert any("target 2 (P35) in 5 moves" in fact and "at least 6" in fact for fact in stays)
    # Same colour at the start: never adjacent, so a swap cannot happen.
    same = dataclasses.replace(_small(capture=Capture.SWAP), defenders=((3, 3),),
                               targets=((1, 3),))
    assert any("swap capture is same-cell capture" in fact for fact in explain(same))


def _mtdra(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "mtdra.cli", *args], capture_output=True,
                          text=True, check=False)


def test_generate_cli(tmp_path: Path) -> None:
    out = tmp_path / "spec.gr1"
    first = _mtdra("generate", str(PAPER), "-o", str(out), "--explain")
    assert first.returncode == 0, first.stderr
    assert "explain: parity" in first.stdout
    again = _mtdra("generate", str(PAPER))
    assert again.stdout == out.read_text(encoding="utf-8")
    bad = tmp_path / "bad.yaml"
    bad.write_text(VALID.replace("P34", "P94"), encoding="utf-8")
    failed = _mtdra("generate", str(bad), "-o", str(tmp_path / "x.gr1"))
    assert failed.returncode == 2
    assert "targets[1]: P94 is outside the 3 x 4 grid" in failed.stderr
    assert "Traceback" not in failed.stderr
    assert not (tmp_path / "x.gr1").exists()


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
@pytest.mark.parametrize("rules", CASES[:4],
                         ids=lambda r: ",".join(f"{k}={v}" for k, v in r.items()) or "paper-rules")
def test_encodings_agree_with_optimal_rules(rules: dict[str, object],
                                            semantics: Semantics) -> None:
    scenario = dataclasses.replace(_small(**rules), semantics=semantics,
                                   optimal=OptimalRules(enabled=True, alpha=1.0, beta=5.0))
    texts = {enc: generate(scenario, enc) for enc in ("int", "onehot")}
    assert all("guarantee phi_a_opt:" in text for text in texts.values())
    verdicts = {enc: solve(parse_spec(text), SolverOptions(semantics=semantics)).realizable
                for enc, text in texts.items()}
    assert verdicts["int"] == verdicts["onehot"]


def test_keys_read_twice_only_when_written_twice() -> None:
    """What the check of repeated keys lets through: one merge key with two mappings, an
    aliased mapping used in two places, and keys that differ in type (``1`` and ``'1'``); and
    what it refuses: a merge key given twice, of which the loader would keep the last."""
    from mtdra.readers import parse_yaml

    text = ("base: &b {x: 1}\nmore: &m {y: 2}\nboth: {<<: [*b, *m], z: 3}\nagain: *b\n"
            "types: {1: a, '1': b}\n")
    assert parse_yaml(text, "k.yaml") == {
        "base": {"x": 1}, "more": {"y": 2}, "both": {"x": 1, "y": 2, "z": 3},
        "again": {"x": 1}, "types": {1: "a", "1": "b"}}
    with pytest.raises(InputError, match=r"^k\.yaml:1:16: error: a\[1\]\.b: given twice"):
        parse_yaml("a: [{}, {b: 1, b: 2}]\n", "k.yaml")
    with pytest.raises(InputError, match=r"^k\.yaml:3:16: error: both\.<<: given twice"):
        parse_yaml(text.replace("<<: [*b, *m]", "<<: *b, <<: *m"), "k.yaml")
