"""Exporters: golden files for the paper's example, every operator in every format, errors."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from mtdra.cli import main
from mtdra.exporters import promela, slugsin, smv, structuredslugs, tlsf
from mtdra.exporters.common import ExportError
from mtdra.exporters.registry import SPEC_FORMATS, spec_exporters
from mtdra.formats.slugs_names import from_slugs, to_slugs
from mtdra.inputs import load_spec_or_scenario
from mtdra.spec.ast import (
    Arith,
    ArithOp,
    Binary,
    BinOp,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    IntConst,
    Name,
    Next,
    Not,
    Owner,
)
from mtdra.spec.gr1spec import GR1Spec, Variable

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).resolve().parents[1] / "golden"
PAPER = ROOT / "examples" / "paper_example1.yaml"
SUFFIX = {"structuredslugs": "structuredslugs", "slugsin": "slugsin", "smv": "smv",
          "tlsf": "tlsf"}


@pytest.mark.parametrize("fmt", SPEC_FORMATS)
def test_paper_example_matches_golden_file(fmt: str) -> None:
    text = spec_exporters()[fmt](load_spec_or_scenario(PAPER))
    golden = GOLDEN / f"paper_example1.{SUFFIX[fmt]}"
    if os.environ.get("MTDRA_UPDATE_GOLDEN") == "1":
        golden.write_text(text, encoding="utf-8")
    assert text == golden.read_text(encoding="utf-8")


SPEC = GR1Spec("ops", (Variable("b", Owner.ENV, 0, 1, True), Variable("c", Owner.SYS, 0, 1, True),
                       Variable("x", Owner.SYS, 0, 5, False)), ())
B, C, X = Name("b"), Name("c"), Name("x")
OPERATOR_FORMULAS: dict[str, Expr] = {
    **{f"binop {op.name}": Binary(op, B, Next(C)) for op in BinOp},
    **{f"cmpop {op.name}": Compare(op, X, IntConst(2)) for op in CmpOp},
    **{f"bool cmpop {op.name}": Compare(op, B, C) for op in (CmpOp.EQ, CmpOp.NE)},
    **{f"arithop {op.name}": Compare(CmpOp.EQ, Next(X), Arith(op, X, IntConst(1)))
       for op in ArithOp},
    "not": Not(B), "next": Next(Binary(BinOp.AND, B, C)), "true": BoolConst(True),
    "false": BoolConst(False), "intconst": Compare(CmpOp.LT, IntConst(3), X),
}
RENDERERS = {
    "structuredslugs": lambda e: structuredslugs.render(e, SPEC),
    "slugsin": lambda e: slugsin.render(e, SPEC),
    "smv": lambda e: smv.render(e, SPEC),
    "smv-next": lambda e: smv.render(e, SPEC, "next"),
    "promela": lambda e: promela.render(e, SPEC),
    "tlsf": lambda e: tlsf.render(e, SPEC),
}


@pytest.mark.parametrize("fmt", RENDERERS)
def test_every_operator_has_a_rendering_in_every_format(fmt: str) -> None:
    seen: dict[str, str] = {}
    for label, formula in OPERATOR_FORMULAS.items():
        text = RENDERERS[fmt](formula)
        assert text.strip(), label
        seen[label] = text
    # Distinct operators give distinct texts (no silent duplicate in a symbol table).
    for family in ("binop", "cmpop"):
        texts = [t for label, t in seen.items() if label.startswith(family)]
        assert len(set(texts)) == len(texts), (fmt, family, texts)


def test_the_operator_list_covers_the_core_ast() -> None:
    kinds = set()
    for formula in OPERATOR_FORMULAS.values():
        stack = [formula]
        while stack:
            node = stack.pop()
            kinds.add(type(node).__name__)
            stack += [getattr(node, a) for a in ("arg", "left", "right") if hasattr(node, a)]
    assert kinds == {"Binary", "Compare", "Arith", "Not", "Next", "BoolConst", "IntConst",
                     "Name"}


@pytest.mark.parametrize("name", ["a", "a[2][3]", "p[-1]", "W", "TRUE", "x_1[0]"])
def test_slugs_names_are_reversible(name: str) -> None:
    assert from_slugs(to_slugs(name)) == name


def test_slugs_rejects_negative_domains() -> None:
    spec = GR1Spec("neg", (Variable("x", Owner.ENV, -1, 2, False),), ())
    with pytest.raises(ExportError, match="negative bound"):
        structuredslugs.export_spec(spec)


def test_structuredslugs_writes_no_subtraction() -> None:
    formula = Compare(CmpOp.EQ, Next(X), Arith(ArithOp.SUB, X, IntConst(1)))
    assert structuredslugs.render(formula, SPEC) == "x' + 1 = x"


def test_cli_exports_and_refuses_a_strategy_format_for_a_spec(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.slugsin"
    assert main(["export", str(PAPER), "--format", "slugsin", "-o", str(out)]) == 0
    assert out.read_text() == (GOLDEN / "paper_example1.slugsin").read_text()
    assert main(["export", str(PAPER), "--format", "promela"]) == 2
    assert "for strategies" in capsys.readouterr().err
