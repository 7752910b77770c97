"""Closed loops of strategies checked by real model checkers: NuSMV 2.5.4 and SPIN.

A verified strategy's closed loop must be proved by both; a mutant (one transition redirected
so that a guarantee breaks) must be refuted by both. The tools are found through ``$NUSMV`` /
``$SPIN`` or on PATH; a test whose tool is missing is skipped locally and fails under CI
(``CI=true``), where ``.ci/run`` installs them.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from profiles import examples

from mtdra.cli import main
from mtdra.exporters import promela, smv_loop
from mtdra.formats.strategy_file import read_strategy
from mtdra.gr1 import DEFAULT_OPTIONS, Products, synthesize
from mtdra.inputs import load_spec_or_scenario
from mtdra.spec.gr1spec import GR1Spec
from mtdra.verify.strategy_check import check_strategy

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_example1.yaml"


def _tool(variable: str, name: str) -> str:
    found = os.environ.get(variable) or shutil.which(name)
    if found is None or not Path(found).exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"{name} is missing under CI (set ${variable} or put it on PATH)")
        pytest.skip(f"{name} not installed (set ${variable}; tools/build-nusmv.sh builds NuSMV)")
    return found


def nusmv_verdicts(model: str, workdir: Path) -> list[bool]:
    """The truth values NuSMV prints for the model's specifications, in order."""
    binary = _tool("NUSMV", "NuSMV")
    path = workdir / "model.smv"
    path.write_text(model)
    run = subprocess.run([binary, str(path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, f"NuSMV failed (syntax or type error):\n{run.stdout}{run.stderr}"
    verdicts = re.findall(r"^-- specification .* is (true|false)$", run.stdout, re.M)
    assert verdicts, run.stdout
    return [v == "true" for v in verdicts]


def spin_verdict(model: str, workdir: Path) -> bool:
    """True iff SPIN finds no error (assertion or acceptance cycle under weak fairness)."""
    binary = _tool("SPIN", "spin")
    compiler = shutil.which("gcc") or shutil.which("cc")
    assert compiler is not None, "SPIN needs a C compiler"
    (workdir / "model.pml").write_text(model)
    subprocess.run([binary, "-a", "model.pml"], cwd=workdir, check=True, capture_output=True,
                   timeout=120)
    subprocess.run([compiler, "-O0", "-w", "-o", "pan", "pan.c"], cwd=workdir, check=True,
                   capture_output=True, timeout=300)
    run = subprocess.run(["./pan", "-a", "-f", "-m10000000"], cwd=workdir,
                         capture_output=True, text=True, timeout=300)
    out = run.stdout + run.stderr
    for trouble in ("max search depth too small", "out of memory"):
        assert trouble not in out, out
    errors = re.search(r"errors: (\d+)", out)
    assert errors is not None, out
    return errors.group(1) == "0"


def _mutant(data: dict[str, Any], spec: GR1Spec) -> dict[str, Any] | None:
    """The strategy with one transition redirected to a state with the same inputs, or else
    one state's system value changed, such that the verifier rejects it; None if no single
    such edit breaks it."""
    env = [v.name for v in spec.env_vars]
    return _redirected(data, spec, env) or _revalued(data, spec)


def _revalued(data: dict[str, Any], spec: GR1Spec) -> dict[str, Any] | None:
    for k, state in enumerate(data["states"]):
        for v in spec.sys_vars:
            for value in ([not state["values"][v.name]] if v.is_bool else v.values()):
                if value == state["values"][v.name]:
                    continue
                changed = json.loads(json.dumps(data))
                changed["states"][k]["values"][v.name] = value
                if not check_strategy(changed, spec).ok:
                    return changed
    return None


def _redirected(data: dict[str, Any], spec: GR1Spec, env: list[str]) -> dict[str, Any] | None:
    for k, transition in enumerate(data["transitions"]):
        for state in data["states"]:
            if state["id"] == transition["to"]:
                continue
            if any(state["values"][n] != transition["inputs"][n] for n in env):
                continue
            changed = json.loads(json.dumps(data))
            changed["transitions"][k]["to"] = state["id"]
            if not check_strategy(changed, spec).ok:
                return changed
    return None


def _check_both(spec: GR1Spec, data: dict[str, Any], tmp_path: Path) -> tuple[bool, bool]:
    strategy = read_strategy(data, spec)
    smv_ok = all(nusmv_verdicts(smv_loop.export_closed_loop(spec, strategy), tmp_path))
    spin_ok = spin_verdict(promela.export_closed_loop(spec, strategy), tmp_path)
    return smv_ok, spin_ok


def test_paper_example_closed_loop_is_proved_and_its_mutant_refuted(tmp_path: Path) -> None:
    _tool("NUSMV", "NuSMV")
    _tool("SPIN", "spin")
    out = tmp_path / "paper.json"
    assert main(["synth", str(PAPER), "-o", str(out)]) == 0
    spec = load_spec_or_scenario(PAPER)
    data = json.loads(out.read_text())
    assert _check_both(spec, data, tmp_path) == (True, True)
    mutant = _mutant(data, spec)
    assert mutant is not None
    assert _check_both(spec, mutant, tmp_path) == (False, False)


@settings(max_examples=examples(8), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(spec=gr1_specs(max_env_bits=2, max_sys_bits=2, min_sys_liveness=1))
def test_random_closed_loops_agree_with_the_verifier(spec: GR1Spec, tmp_path: Path) -> None:
    _tool("NUSMV", "NuSMV")
    _tool("SPIN", "spin")
    strategy = synthesize(spec, DEFAULT_OPTIONS, Products(strategy=True)).explicit()
    if strategy is None:
        return
    data = strategy.to_dict()
    assert check_strategy(data, spec).ok
    assert _check_both(spec, data, tmp_path) == (True, True)
    mutant = _mutant(data, spec)
    if mutant is not None:
        assert _check_both(spec, mutant, tmp_path) == (False, False)


def test_a_revalued_state_is_refuted(tmp_path: Path) -> None:
    from mtdra.spec import parse_spec

    spec = parse_spec("spec t\nenv r : bool\nsys g : bool\nguarantee G (g' <-> r')\n"
                      "guarantee G F g\nassume G F r\n")
    strategy = synthesize(spec, DEFAULT_OPTIONS, Products(strategy=True)).explicit()
    assert strategy is not None
    data = strategy.to_dict()
    assert _check_both(spec, data, tmp_path) == (True, True)
    mutant = _revalued(data, spec)
    assert mutant is not None
    assert _check_both(spec, mutant, tmp_path) == (False, False)


def test_cli_exports_a_strategy(tmp_path: Path) -> None:
    out = tmp_path / "paper.json"
    assert main(["synth", str(PAPER), "-o", str(out)]) == 0
    for fmt in ("smv", "promela"):
        target = tmp_path / f"loop.{fmt}"
        assert main(["export", str(out), "--format", fmt, "-o", str(target)]) == 0
        assert "closed loop" in target.read_text()
    assert main(["export", str(out), "--format", "slugsin"]) == 2


def test_nusmv_accepts_the_exported_game(tmp_path: Path) -> None:
    text = (ROOT / "tests" / "golden" / "paper_example1.smv").read_text()
    # Every behaviour of the unconstrained game does not satisfy φd → φa: NuSMV says false.
    assert nusmv_verdicts(text, tmp_path) == [False]
