"""Importers of Slugs' formats: export → import keeps the verdict and the BDDs; errors point at
file:line:col."""

from __future__ import annotations

from pathlib import Path

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from profiles import examples

from mtdra.cli import main
from mtdra.exporters import slugsin, structuredslugs
from mtdra.exporters.slugs_import import SlugsImportError, read_slugsin, read_structuredslugs
from mtdra.gr1 import SolverOptions, solve
from mtdra.inputs import load_spec_or_scenario
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import GR1Spec, Semantics
from mtdra.symbolic import build_game

ROOT = Path(__file__).resolve().parents[2]
FORMATS = {"structuredslugs": (structuredslugs.export_spec, read_structuredslugs),
           "slugsin": (slugsin.export_spec, read_slugsin)}


def _round_trip(spec: GR1Spec, fmt: str) -> GR1Spec:
    export, read = FORMATS[fmt]
    return parse_spec(read(export(spec), f"x.{fmt}"))


def _same_game(a: GR1Spec, b: GR1Spec) -> None:
    # The imported spec declares the same variables in the same order, so its BDDs, built in
    # a manager of their own, must print as the same ITE expressions; compared within the
    # domain (Slugs' bits may also hold values outside it, where the parts may differ). The
    # index order depends on the declarations only; the default order also reads the
    # formulas, whose shape the round trip may change.
    texts = []
    for spec in (a, b):
        game = build_game(spec, "autoref", order="index")
        within = game.domain & game.table.domain(spec.variables, primed=True)
        parts = (game.env_init, game.sys_init, game.env_trans, game.sys_trans,
                 *game.env_goals, *game.sys_goals)
        texts.append([game.manager.to_expr(part & within) for part in parts])
    assert texts[0] == texts[1]


@pytest.mark.parametrize("fmt", FORMATS)
@settings(max_examples=examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=gr1_specs(max_env_bits=2, max_sys_bits=3))
def test_round_trip_keeps_the_verdict_and_the_bdds(fmt: str, spec: GR1Spec) -> None:
    back = _round_trip(spec, fmt)
    assert [v.name for v in back.variables] == [v.name for v in spec.variables]
    for semantics in (Semantics.MEALY, Semantics.MOORE) if fmt == "structuredslugs" else (
            Semantics.MEALY,):
        try:
            expected = solve(spec, SolverOptions(semantics=semantics)).realizable
        except Exception:  # Moore refuses specs whose ρs reads x'; so must the copy.
            continue
        assert solve(back, SolverOptions(semantics=semantics)).realizable == expected
    _same_game(spec, back)


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("example", ["paper_example1.yaml",
                                     pytest.param("paper_example1.gr1", marks=pytest.mark.slow),
                                     "defender_may_stay.yaml"])
def test_examples_round_trip(fmt: str, example: str) -> None:
    spec = load_spec_or_scenario(ROOT / "examples" / example)
    back = _round_trip(spec, fmt)
    assert solve(back).realizable == solve(spec).realizable
    assert len(back.variables) == len(spec.variables)


def test_structuredslugs_reads_slugs_syntax() -> None:
    text = ("[INPUT]\na\nb:0...10\n[OUTPUT]\nc:2...8\nd\n[ENV_INIT]\n! a\nb = 1\n"
            "[SYS_INIT]\nd\nc = 4\n[ENV_TRANS]\na -> (a' <-> ! a)\nb' = b + 1\n"
            "[SYS_TRANS]\nd -> (c' = 3)\n[ENV_LIVENESS]\n! a | (b = 3)\n"
            "[SYS_LIVENESS]\nd\nc = 2\n")
    dsl = read_structuredslugs(text, "doc_example.structuredslugs")
    assert "env b : 0..10" in dsl and "sys c : 2..8" in dsl
    assert "assume G (b' = b + 1)" in dsl
    parse_spec(dsl)


@pytest.mark.parametrize(("text", "where", "message"), [
    ("[INPUT]\na\n[SYS_TRANS]\na & & a\n", "4:5", "cannot read"),
    ("[INPUT]\na\n[SYS_TRANS]\nG a\n", "4:1", "temporal operator"),
    ("[INPUT]\na\n[ENV_TRANS]\nq\n", "4:1", "undeclared variable 'q'"),
    ("[INPUT]\na\n[OUTPUT]\ng\n[ENV_INIT]\ng\n", "6:1", "ENV_INIT may read"),
    ("[INPUTS]\na\n", "1:1", "unknown or unsupported section"),
    ("[INPUT]\nx-y\n", "2:1", "cannot be a variable name"),
])
def test_structuredslugs_errors_point_at_the_text(text: str, where: str, message: str) -> None:
    with pytest.raises(SlugsImportError, match=message) as caught:
        read_structuredslugs(text, "bad.structuredslugs")
    assert str(caught.value).startswith(f"bad.structuredslugs:{where}: error:")


@pytest.mark.parametrize(("text", "where", "message"), [
    ("[INPUT]\na\n[SYS_TRANS]\n& a\n", "4:4", "ends too early"),
    ("[INPUT]\na\n[SYS_TRANS]\n? 0\n", "4:1", "outside a memory buffer"),
    ("[INPUT]\na\n[SYS_TRANS]\n$ 2 a ? 3\n", "4:7", "does not name an earlier"),
    ("[INPUT]\nx@1\n", "2:1", "comes before its bit 0"),
    ("[INPUT]\na\n[ENV_TRANS]\n| a a a\n", "4:7", "after a whole formula"),
])
def test_slugsin_errors_point_at_the_text(text: str, where: str, message: str) -> None:
    with pytest.raises(SlugsImportError, match=message) as caught:
        read_slugsin(text, "bad.slugsin")
    assert str(caught.value).startswith(f"bad.slugsin:{where}: error:")


def test_cli_import(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    source = tmp_path / "p.structuredslugs"
    assert main(["export", str(ROOT / "examples" / "paper_example1.yaml"), "--format",
                 "structuredslugs", "-o", str(source)]) == 0
    target = tmp_path / "p.gr1"
    assert main(["import", str(source), "-o", str(target)]) == 0
    assert main(["check", str(target)]) == 0
    bad = tmp_path / "bad.slugsin"
    bad.write_text("[INPUT]\na\n[SYS_TRANS]\n& a\n")
    assert main(["import", str(bad)]) == 2
    assert "bad.slugsin:4:4: error:" in capsys.readouterr().err
