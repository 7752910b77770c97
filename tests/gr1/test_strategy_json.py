"""strategy.json: the schema, determinism, structure; the synth command's files."""

from __future__ import annotations

import io
import json
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from profiles import examples

from mtdra.commands.synth import Outputs, synth
from mtdra.gr1 import DEFAULT_OPTIONS, Products, SolverOptions, solve, synthesize
from mtdra.gr1.extraction import extract
from mtdra.gr1.relation import strategy_relation
from mtdra.gr1.symbolic_strategy import symbolic_strategy
from mtdra.spec.ast import (
    Arith,
    ArithOp,
    Binary,
    BinOp,
    CmpOp,
    Compare,
    IntConst,
    Name,
    Next,
    Not,
    Owner,
    Side,
)
from mtdra.spec.gr1spec import GR1Part, GR1Spec, InitMode, Kind, Semantics, Variable

BACKENDS = ["cudd", "autoref"]


def _next(v: str) -> Next:
    return Next(Name(v))


ARBITER = GR1Spec(
    "arbiter",
    (Variable("r1", Owner.ENV, 0, 1, True), Variable("r2", Owner.ENV, 0, 1, True),
     Variable("g1", Owner.SYS, 0, 1, True), Variable("g2", Owner.SYS, 0, 1, True),
     Variable("p", Owner.SYS, 0, 5, False)),
    (
        GR1Part(Side.ASSUME, Kind.INIT, None,
                Binary(BinOp.AND, Not(Name("r1")), Not(Name("r2")))),
        GR1Part(Side.GUARANTEE, Kind.SAFETY, "mutex",
                Not(Binary(BinOp.AND, _next("g1"), _next("g2")))),
        GR1Part(Side.GUARANTEE, Kind.SAFETY, None, Binary(
            BinOp.OR,
            Compare(CmpOp.EQ, _next("p"), Arith(ArithOp.ADD, Name("p"), IntConst(1))),
            Compare(CmpOp.EQ, _next("p"), IntConst(0)))),
        GR1Part(Side.GUARANTEE, Kind.LIVENESS, "serve1",
                Binary(BinOp.IMPLIES, Name("r1"), Name("g1"))),
        GR1Part(Side.GUARANTEE, Kind.LIVENESS, None,
                Binary(BinOp.IMPLIES, Name("r2"), Name("g2"))),
    ),
    source="spec arbiter\n",
    filename="arbiter.gr1",
)
UNREALIZABLE = GR1Spec(
    "grant-without-request",
    (Variable("r", Owner.ENV, 0, 1, True), Variable("g", Owner.SYS, 0, 1, True)),
    (GR1Part(Side.GUARANTEE, Kind.SAFETY, None,
             Binary(BinOp.IMPLIES, _next("g"), Name("r"))),
     GR1Part(Side.GUARANTEE, Kind.LIVENESS, None, Name("g"))),
)


def _schema() -> dict[str, Any]:
    text = resources.files("mtdra").joinpath("schema/strategy.schema.json").read_text()
    schema: dict[str, Any] = json.loads(text)
    return schema


_TYPES: dict[str, Any] = {"object": dict, "array": list, "string": str, "null": type(None),
                          "boolean": bool, "integer": int}


def _type_ok(value: Any, name: str) -> bool:
    if name == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, _TYPES[name])


def validate(value: Any, schema: dict[str, Any], where: str = "$") -> None:
    """The subset of JSON Schema 2020-12 our schema uses (jsonschema is not a dependency)."""
    if "type" in schema:
        names = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        assert any(_type_ok(value, t) for t in names), f"{where}: {value!r} not {names}"
    if "const" in schema:
        assert value == schema["const"] and type(value) is type(schema["const"]), where
    if "enum" in schema:
        assert value in schema["enum"], f"{where}: {value!r}"
    if "minimum" in schema:
        assert value >= schema["minimum"], where
    if "minLength" in schema:
        assert len(value) >= schema["minLength"], where
    if "oneOf" in schema:
        matches = 0
        for option in schema["oneOf"]:
            try:
                validate(value, option, where)
                matches += 1
            except AssertionError:
                pass
        assert matches == 1, f"{where}: matches {matches} alternatives"
    if isinstance(value, dict):
        for key in schema.get("required", []):
            assert key in value, f"{where}: missing {key}"
        props = schema.get("properties", {})
        for key, item in value.items():
            if key in props:
                validate(item, props[key], f"{where}.{key}")
            elif schema.get("additionalProperties") is False:
                raise AssertionError(f"{where}: unexpected {key}")
            elif isinstance(schema.get("additionalProperties"), dict):
                validate(item, schema["additionalProperties"], f"{where}.{key}")
    if isinstance(value, list):
        if schema.get("uniqueItems"):
            assert len({json.dumps(v) for v in value}) == len(value), where
        for k, item in enumerate(value):
            if "items" in schema:
                validate(item, schema["items"], f"{where}[{k}]")


def test_validator_rejects_a_broken_document() -> None:
    good = json.loads(synthesize(ARBITER, SolverOptions(backend="autoref"),
                                 Products(strategy=True)).explicit().to_json())  # type: ignore[union-attr]
    validate(good, _schema())
    for broken in ({**good, "version": 2}, {**good, "extra": 1},
                   {k: v for k, v in good.items() if k != "goals"}):
        with pytest.raises(AssertionError):
            validate(broken, _schema())


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("semantics", list(Semantics))
@pytest.mark.parametrize("init", list(InitMode))
def test_strategy_json_follows_the_schema(
    backend: str, semantics: Semantics, init: InitMode
) -> None:
    strategy = synthesize(ARBITER, SolverOptions(semantics=semantics, init=init, backend=backend),
                          Products(strategy=True)).explicit()
    assert strategy is not None
    document = json.loads(strategy.to_json())
    validate(document, _schema())
    try:
        import jsonschema
    except ImportError:
        pass
    else:
        jsonschema.validate(document, _schema())
    assert list(document) == ["format", "version", "spec", "semantics", "init", "variables",
                              "goals", "initial", "states", "transitions"]
    assert document["semantics"] == semantics.value and document["init"] == init.value
    assert document["goals"] == [{"index": 0, "name": "serve1"}, {"index": 1, "name": None}]
    assert document["variables"][4] == {"name": "p", "owner": "sys", "type": "int", "lo": 0,
                                        "hi": 5, "auxiliary": False}


@pytest.mark.parametrize("semantics", list(Semantics))
def test_strategy_json_is_byte_identical_across_runs_and_backends(semantics: Semantics) -> None:
    texts = {synthesize(ARBITER, SolverOptions(semantics=semantics, backend=b),
                        Products(strategy=True)).explicit().to_json()  # type: ignore[union-attr]
             for b in BACKENDS for _ in range(2)}
    assert len(texts) == 1
    (text,) = texts
    assert text.endswith("}\n") and text.startswith('{\n "format": "mtdra-strategy",')


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("semantics", list(Semantics))
def test_strategy_structure(backend: str, semantics: Semantics) -> None:
    strategy = synthesize(ARBITER, SolverOptions(semantics=semantics, backend=backend),
                          Products(strategy=True)).explicit()
    assert strategy is not None
    document = json.loads(strategy.to_json())
    states, transitions = document["states"], document["transitions"]
    assert [s["id"] for s in states] == list(range(len(states)))
    assert document["initial"] == [0]  # one legal initial input: r1 = r2 = false
    assert states[0]["values"] == {"r1": False, "r2": False, "g1": False, "g2": False, "p": 0}
    keys = [(t["from"], [int(v) for v in t["inputs"].values()]) for t in transitions]
    assert keys == sorted(keys)
    # No env safety: all four inputs from every state, and the answer carries them.
    for state in states:
        leaving = [t for t in transitions if t["from"] == state["id"]]
        assert len(leaving) == 4
        answers = set()
        for t in leaving:
            target = states[t["to"]]["values"]
            assert {k: target[k] for k in ("r1", "r2")} == t["inputs"]
            assert not (target["g1"] and target["g2"])
            assert target["p"] in (state["values"]["p"] + 1, 0)
            answers.add((target["g1"], target["g2"], target["p"]))
        if semantics is Semantics.MOORE:
            assert len(answers) == 1
    # BFS order: each state other than the initial one is first reached from a smaller id.
    first_from = {}
    for t in transitions:
        first_from.setdefault(t["to"], t["from"])
    assert all(first_from[s["id"]] < s["id"] for s in states[1:])


@pytest.mark.parametrize("backend", BACKENDS)
def test_symbolic_strategy_contains_the_explicit_one(backend: str, tmp_path: Path) -> None:
    solution = solve(ARBITER, SolverOptions(backend=backend))
    strategy = extract(solution)
    relations = strategy_relation(solution)
    table = solution.game.table
    names = [v.name for v in strategy.variables]
    for t in strategy.transitions:
        source, target = strategy.states[t.source], strategy.states[t.target]
        step = table.restrict(relations[source.memory],
                              dict(zip(names, source.values, strict=True)))
        step = table.restrict(step, dict(zip(names, target.values, strict=True)), primed=True)
        assert step == solution.game.manager.true
    bdd_file, vars_file = symbolic_strategy(solution).write(tmp_path / "strategy.bdd.json")
    assert set(json.loads(bdd_file.read_text())["roots"]) == {
        "winning", "strategy[0]", "strategy[1]", "goal[0]", "goal[1]"}
    meta = json.loads(vars_file.read_text())
    assert meta["variables"][4]["digits"] == ["p.2", "p.1", "p.0"]


def test_synth_command_writes_only_what_applies(tmp_path: Path) -> None:
    out = tmp_path / "strategy.json"
    counter = tmp_path / "counter.json"
    log = io.StringIO()
    options = SolverOptions(backend="autoref")
    outputs = Outputs(strategy=str(out), counterstrategy=str(counter))
    assert synth(ARBITER, options, outputs, log) == 0
    assert out.read_text() == synthesize(ARBITER, SolverOptions(backend="autoref"),
                                         Products(strategy=True)).explicit().to_json()  # type: ignore[union-attr]
    assert not counter.exists()
    assert "realizable" in log.getvalue() and "iterations" in log.getvalue()
    assert [p.name for p in tmp_path.iterdir()] == ["strategy.json"]  # no temporary left
    out.unlink()
    log = io.StringIO()
    assert synth(UNREALIZABLE, options, outputs, log) == 1
    assert not out.exists()
    first = counter.read_text()
    document = json.loads(first)
    assert document["format"] == "mtdra-counterstrategy"
    assert document["play"]["loop_start"] is not None
    assert "unrealizable" in log.getvalue() and "forever" in log.getvalue()
    assert synth(UNREALIZABLE, options, outputs, io.StringIO()) == 1
    assert counter.read_text() == first


@settings(max_examples=examples(150), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=gr1_specs())
def test_the_fast_layout_is_what_json_dumps_writes(spec: GR1Spec) -> None:
    strategy = synthesize(spec, DEFAULT_OPTIONS, Products(strategy=True)).explicit()
    if strategy is None:
        return
    assert strategy.to_json() == json.dumps(strategy.to_dict(), indent=1) + "\n"
