"""Symbolic strategies (``mtdra synth --symbolic``) checked by ``mtdra-verify``'s symbolic mode,
and their files written byte for byte the same on every run."""

from __future__ import annotations

import json
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.errors import InputError
from mtdra.gr1 import SolverOptions, solve
from mtdra.gr1.relation import strategy_relation
from mtdra.gr1.symbolic_strategy import bdd_json, symbolic_strategy
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics
from mtdra.verify.cli import main
from mtdra.verify.report import ViolationKind
from mtdra.verify.symbolic_check import check_symbolic_strategy

ROOT = Path(__file__).resolve().parents[2]
HUB_TEXT = (ROOT / "tests" / "golden" / "hub.gr1").read_text(encoding="utf-8")
HUB = parse_spec(HUB_TEXT, "hub.gr1")


def dump(spec: GR1Spec, folder: Path, semantics: Semantics = Semantics.MEALY,
         init: InitMode = InitMode.FORALL_EXISTS) -> tuple[Path, Path] | None:
    solution = solve(spec, SolverOptions(semantics=semantics, init=init))
    if not solution.realizable:
        return None
    return symbolic_strategy(solution).write(folder / "strategy.dd.json")


def meta_of(path: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return data


def test_a_symbolic_strategy_is_verified_from_either_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = dump(HUB, tmp_path)
    assert files is not None
    bdds, meta = files
    for name in (bdds, meta):
        assert main([str(name)]) == 0
        assert capsys.readouterr().out.startswith("verified: 8 states, 16 transitions")
    assert meta_of(meta)["spec"]["text"] == HUB_TEXT
    assert main([str(bdds), "--scenario", "x.yaml"]) == 2
    assert "--scenario checks explicit strategies only" in capsys.readouterr().err


def test_symbolic_strategy_files_are_the_same_on_every_run(tmp_path: Path) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    first.mkdir()
    second.mkdir()
    one, two = dump(HUB, first), dump(HUB, second)
    assert one is not None and two is not None
    assert one[0].read_bytes() == two[0].read_bytes()
    assert one[1].read_text().replace("strategy.dd.json", "") == two[1].read_text().replace(
        "strategy.dd.json", "")


def dd_dump(bdd: Any, roots: dict[str, Any]) -> str:
    """The reference for ``bdd_json``: ``dd``'s own JSON dump of ``roots``, its node numbers
    (memory addresses) replaced by 2, 3, ... in the order dd writes the nodes, the sign of a
    complemented edge kept, the levels sorted, and a constant root written 1 or -1."""
    with tempfile.TemporaryDirectory() as folder:
        raw = Path(folder) / "dump.json"
        bdd.dump(str(raw), roots, filetype="json")
        lines = raw.read_text(encoding="utf-8").splitlines()
    entries = [json.loads("{" + line.rstrip(",") + "}") for line in lines
               if line not in ("{", "}") and line.strip()]
    number: dict[int, int] = {}
    nodes: list[tuple[int, list[Any]]] = []
    levels: dict[str, int] = {}
    named: dict[str, Any] = {}
    for entry in entries:
        if "level_of_var" in entry:
            levels = entry["level_of_var"]
        elif "roots" in entry:
            named = entry["roots"]
        else:
            ((key, node),) = entry.items()
            number[int(key)] = len(number) + 2
            nodes.append((int(key), node))

    def renamed(ref: Any) -> Any:
        if isinstance(ref, str):
            return ref
        if abs(ref) not in number:
            return 1 if ref > 0 else -1
        return number[ref] if ref > 0 else -number[-ref]

    body = [f'"level_of_var": {json.dumps(dict(sorted(levels.items())))}',
            f'"roots": {json.dumps({k: renamed(v) for k, v in named.items()})}']
    for key, (level, low, high) in nodes:
        body.append(f'"{number[key]}": {json.dumps([level, renamed(low), renamed(high)])}')
    return "{\n" + ",\n".join(body) + "\n}\n"


@pytest.mark.parametrize("backend", ["cudd", "autoref"])
def test_bdd_json_is_dds_dump_renumbered_and_loads_back(backend: str, tmp_path: Path) -> None:
    from dd import autoref, cudd

    module = cudd if backend == "cudd" else autoref
    bdd = module.BDD()
    bdd.declare("a", "b", "c")
    u = bdd.add_expr(r"(a /\ ~ b) \/ c")
    v = ~u & bdd.var("b")
    roots = {"u": u, "v": v, "not u": ~u, "true": bdd.true, "false": bdd.false}
    text = bdd_json(bdd, roots)
    assert text == dd_dump(bdd, roots)
    again = cudd.BDD()
    again.declare("a", "b", "c")
    copy = tmp_path / "copy.json"
    copy.write_text(text, encoding="utf-8")
    loaded = again.load(str(copy))
    assert again.to_expr(loaded["u"]) == again.to_expr(again.add_expr(r"(a /\ ~ b) \/ c"))
    assert loaded["v"] == ~loaded["u"] & again.var("b")
    assert loaded["not u"] == ~loaded["u"]
    assert (loaded["true"], loaded["false"]) == (again.true, again.false)


def test_bdd_json_walks_bdds_deeper_than_pythons_recursion_limit(tmp_path: Path) -> None:
    import sys

    from dd import cudd

    depth = sys.getrecursionlimit() + 500
    bdd = cudd.BDD()
    names = [f"x{k}" for k in range(depth)]
    bdd.declare(*names)
    chain = bdd.true
    for name in reversed(names):
        chain = ~bdd.var(name) | ~chain  # alternating signs, one node per level
    text = bdd_json(bdd, {"chain": chain})
    assert text.count("\n") == depth + 4  # "{", the levels, the roots, the nodes, "}"
    copy = tmp_path / "chain.json"
    copy.write_text(text, encoding="utf-8")
    again = cudd.BDD()
    again.declare(*names)
    assert again.load(str(copy))["chain"] == bdd.copy(chain, again)


@settings(max_examples=examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=gr1_specs(), backend=st.sampled_from(["cudd", "autoref"]))
def test_bdd_json_of_random_strategies_is_dds_dump_renumbered(spec: GR1Spec,
                                                              backend: str) -> None:
    ours, dds = both_dumps(spec, backend)
    assert ours == dds


def both_dumps(spec: GR1Spec, backend: str) -> tuple[str, str]:
    """``bdd_json`` and ``dd_dump`` of the strategy's BDDs ("" twice if there is none), in a
    function of its own so that every node is released with the manager that holds it."""
    solution = solve(spec, SolverOptions(backend=backend))
    if not solution.realizable:
        return "", ""
    roots = {"winning": solution.winning, "not winning": ~solution.winning}
    for j, relation in enumerate(strategy_relation(solution)):
        roots[f"strategy[{j}]"] = relation
    return bdd_json(solution.game.manager, roots), dd_dump(solution.game.manager, roots)


def _rewrite(bdds: Path, change: dict[str, Callable[[Any, dict[str, Any]], Any]]) -> None:
    """Replace roots of a symbolic strategy by ``change[name](bdd, roots)``, keeping the
    others."""
    from dd import cudd

    bdd = cudd.BDD()
    roots = bdd.load(str(bdds))
    for name, make in change.items():
        roots[name] = make(bdd, roots)
    bdds.write_text(bdd_json(bdd, roots), encoding="utf-8")


def test_a_strategy_that_forgets_its_goal_starves_one(tmp_path: Path) -> None:
    """Both goals' relations say: from the hub always take road 1. The memory still changes,
    but the strategy no longer reads it."""
    files = dump(HUB, tmp_path)
    assert files is not None
    bdds, meta = files
    digits = {v["name"]: v for v in meta_of(meta)["variables"]}
    hi, lo = digits["y"]["digits"]
    hi_next, lo_next = digits["y"]["next_digits"]

    def road_one(bdd: Any, roots: dict[str, Any]) -> Any:
        v = bdd.var
        return ((~v(hi) & ~v(lo) & ~v(hi_next) & v(lo_next))
                | ((v(hi) | v(lo)) & ~v(hi_next) & ~v(lo_next)))

    _rewrite(bdds, {"strategy[0]": road_one, "strategy[1]": road_one})
    result = check_symbolic_strategy(meta_of(meta), str(bdds), HUB)
    cex = result.counterexample
    assert cex is not None and cex.kind is ViolationKind.LIVENESS
    assert cex.part == "right" and cex.cycle
    assert all(dict(step.values)["y"] != 2 for step in (*cex.stem, *cex.cycle))
    assert result.report().splitlines()[1].split()[:3] == ["step", "state", "memory"]


def test_a_strategy_without_an_answer_for_some_input_is_a_dead_end(tmp_path: Path) -> None:
    files = dump(HUB, tmp_path)
    assert files is not None
    bdds, meta = files
    go = meta_of(meta)["variables"][0]["next_digits"][0]
    _rewrite(bdds, {"strategy[0]": lambda bdd, roots: roots["strategy[0]"] & ~bdd.var(go)})
    cex = check_symbolic_strategy(meta_of(meta), str(bdds), HUB).counterexample
    assert cex is not None and cex.kind is ViolationKind.DEAD_END and cex.step == 1
    assert dict(cex.inputs or ()) == {"go": True}


@pytest.mark.parametrize(("change", "message"), [
    (lambda m: m.__setitem__("format", "x"), "format: expected 'mtdra-symbolic-strategy'"),
    (lambda m: m.__setitem__("goals", 3), "goals: expected 2"),
    (lambda m: m["variables"][1].__setitem__("hi", 3),
     "variables[1].hi: 3, but the spec has 2 (variable 'y')"),
    (lambda m: m["variables"][1].__setitem__("digits", ["y.1"]),
     "variables[1].digits: expected 2 BDD variable names"),
    (lambda m: m["variables"].pop(), "variables: 1 entries, the spec declares 2 variables"),
    (lambda m: m.__setitem__("semantics", "both"), "semantics: expected one of mealy, moore"),
])
def test_a_variables_file_that_does_not_fit_the_spec(
    tmp_path: Path, change: Any, message: str
) -> None:
    files = dump(HUB, tmp_path)
    assert files is not None
    meta = meta_of(files[1])
    change(meta)
    with pytest.raises(InputError) as caught:
        check_symbolic_strategy(meta, str(files[0]), HUB)
    assert caught.value.message.startswith(message), caught.value.message


@settings(max_examples=examples(120), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_symbolic_strategies_of_random_specs_are_verified(
    data: st.DataObject, tmp_path_factory: pytest.TempPathFactory
) -> None:
    semantics = data.draw(st.sampled_from(Semantics), label="semantics")
    init = data.draw(st.sampled_from(InitMode), label="init")
    spec = data.draw(gr1_specs(moore=semantics is Semantics.MOORE), label="spec")
    files = dump(spec, tmp_path_factory.mktemp("symbolic"), semantics, init)
    if files is None:
        return
    result = check_symbolic_strategy(meta_of(files[1]), str(files[0]), spec)
    assert result.ok, result.report()


@pytest.mark.parametrize(("corrupt", "message"), [
    (lambda lines: lines[:3] + lines[4:], "is used before it is defined"),
    (lambda lines: [*lines[:1], '"level_of_var": {"zz": 0},', *lines[2:]],
     "BDD variables the variables file does not list: zz"),
    (lambda lines: ["{", "not json"], "not valid JSON"),
])
def test_a_damaged_bdd_file_is_an_input_error(
    tmp_path: Path, corrupt: Callable[[list[str]], list[str]], message: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    files = dump(HUB, tmp_path)
    assert files is not None
    bdds = files[0]
    bdds.write_text("\n".join(corrupt(bdds.read_text(encoding="utf-8").splitlines())) + "\n",
                    encoding="utf-8")
    assert main([str(bdds)]) == 2
    err = capsys.readouterr().err
    assert "error:" in err and message in err and "Traceback" not in err
