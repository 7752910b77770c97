"""``mtdra check``, run as a separate process the way a user runs it."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_example1.gr1"


def mtdra(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "mtdra.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120, check=False)


def test_check_paper_example_lists_every_part_with_its_kind() -> None:
    result = mtdra("check", EXAMPLE)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    out = result.stdout
    assert out.startswith(f"{EXAMPLE}: ok (spec paper_example1)\n")
    assert "variables: 48 env (48 bits), 52 sys (52 bits)\n" in out
    assert "parts: 10\n" in out
    expected = [
        ("assume", "phi_d_init", "init"), ("assume", "phi_d_sing", "safety"),
        ("assume", "phi_d_term", "safety"), ("assume", "phi_d_rul", "safety"),
        ("assume", "phi_d_obj", "liveness"), ("guarantee", "phi_a_init", "init"),
        ("guarantee", "phi_a_sing", "safety"), ("guarantee", "phi_a_term", "safety"),
        ("guarantee", "phi_a_rul", "safety"), ("guarantee", "phi_a_obj", "liveness"),
    ]
    rows = re.findall(r"^  (assume|guarantee) +(\S+) +(init|safety|liveness) +line \d+$", out,
                      flags=re.MULTILINE)
    assert rows == expected
    assert re.search(r"^  sys  a\[6\]\[8\] +bool +1 bit", out, flags=re.MULTILINE)
    assert re.search(r"^  env  d\[4\]\[1\] +bool +1 bit", out, flags=re.MULTILINE)


def test_bad_spec_exits_2_with_a_located_message(tmp_path: Path) -> None:
    spec = tmp_path / "bad.gr1"
    spec.write_text("sys x : 0..3\nguarantee G (x' = xx + 1)\n", encoding="utf-8")
    result = mtdra("check", spec)
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr == (
        f"{spec}:2:19: error: undeclared name 'xx' (did you mean 'x'?)\n"
        "    guarantee G (x' = xx + 1)\n"
        "                      ^^\n")


def test_syntax_error_exits_2_without_traceback(tmp_path: Path) -> None:
    spec = tmp_path / "syntax.gr1"
    spec.write_text("sys x\nguarantee G (x &\n", encoding="utf-8")
    result = mtdra("check", spec)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{spec}:2:17: error: unexpected end of input\n")
    assert "Traceback" not in result.stderr


def test_non_gr1_spec_exits_2(tmp_path: Path) -> None:
    spec = tmp_path / "fg.gr1"
    spec.write_text("sys p\nguarantee F G p\n", encoding="utf-8")
    result = mtdra("check", spec)
    assert result.returncode == 2
    assert f"{spec}:2:11: error: this formula is not GR(1)" in result.stderr
    assert "hint: allowed forms" in result.stderr
    assert "Traceback" not in result.stderr


def test_missing_file_exits_2(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.gr1"
    result = mtdra("check", missing)
    assert result.returncode == 2
    assert result.stderr == f"{missing}: error: cannot read the file: No such file or directory\n"


def test_file_that_is_not_utf8_exits_2(tmp_path: Path) -> None:
    spec = tmp_path / "binary.gr1"
    spec.write_bytes(b"sys x\n\xff\xfe\n")
    result = mtdra("check", spec)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{spec}: error: not UTF-8 text")
    assert "Traceback" not in result.stderr


def test_usage_error_exits_2() -> None:
    result = mtdra("check")
    assert result.returncode == 2
    assert "usage: mtdra check" in result.stderr


def test_explain_shows_the_nested_reachability_rewrite(tmp_path: Path) -> None:
    spec = tmp_path / "reach.gr1"
    spec.write_text("env p1\nsys p2, p3\nguarantee visit: F (p1 & F (p2 & F p3))\n",
                    encoding="utf-8")
    result = mtdra("check", "--explain", spec)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert re.search(r"^  sys  visit_stage +0\.\.3 +2 bits +\(added by rewrite\)$", out,
                     flags=re.MULTILINE)
    rows = re.findall(r"^  guarantee (\S+) +(init|safety|liveness) +line (\d+)$", out,
                      flags=re.MULTILINE)
    assert rows == [("visit", "init", "3"), ("visit", "safety", "3"), ("visit", "liveness", "3")]
    assert "\n      visit_stage = 0\n" in out
    assert "\n      visit_stage = 3\n" in out
    assert "(p1 & p2 & p3 -> visit_stage' = 3)" in out
    assert ("rewrite: visit: nested reachability of 3 targets becomes memory "
            "'visit_stage : 0..3'") in out
    # Without --explain neither formulas nor rewrites are shown.
    plain = mtdra("check", spec).stdout
    assert "rewrite:" not in plain and "visit_stage =" not in plain


def test_installed_console_script_if_present() -> None:
    script = Path(sys.executable).parent / "mtdra"
    if not script.exists():
        # `make test` installs it, and the console script is the entry that mtdra.process
        # starts and ends: under CI its absence is a failure.
        if os.environ.get("CI") == "true":
            pytest.fail("the console script is missing under CI (`make test` installs it)")
        pytest.skip("the console script is not installed next to this interpreter")
    result = subprocess.run([str(script), "check", str(EXAMPLE)], capture_output=True, text=True,
                            timeout=120, check=False)
    assert result.returncode == 0
    assert "parts: 10" in result.stdout


def test_every_command_is_registered_under_its_own_name() -> None:
    import argparse
    import importlib

    from mtdra.cli import COMMANDS, build_parser

    for name, module in COMMANDS.items():
        parser = argparse.ArgumentParser()
        subparsers = parser.add_subparsers(dest="command")
        importlib.import_module(module).register(subparsers)
        assert list(subparsers.choices) == [name]
    def choices(parser: argparse.ArgumentParser) -> list[str]:
        action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        return list(action.choices)

    assert choices(build_parser([])) == list(COMMANDS)
    assert choices(build_parser(["bogus"])) == list(COMMANDS)
    assert choices(build_parser(["synth", "x.gr1"])) == ["synth"]


def test_a_verdict_run_loads_no_extraction_code(tmp_path: Path) -> None:
    # mtdra synth without -o imports the solver only; the products' modules, the strategy
    # file code and numpy are loaded by the steps that need them.
    code = ("import sys; from mtdra.cli import main; code = main(['synth', sys.argv[1]]); "
            "print(sorted(m for m in ('mtdra.gr1.extraction', 'mtdra.gr1.counter', "
            "'mtdra.gr1.bulk', 'mtdra.gr1.moves', 'mtdra.gr1.relation', "
            "'mtdra.gr1.symbolic_strategy', 'mtdra.gr1.writeback', 'mtdra.strategy', "
            "'numpy') if m in sys.modules)); "
            "sys.exit(code)")
    out = subprocess.run([sys.executable, "-c", code, str(EXAMPLE)], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
