"""The benchmark families ``bench.suites``: AMBA AHB and GenBuf spec text for every size.

Each generated spec parses and checks, is the same text on every call and in every process,
has the variables and parts its module docstring counts, and the small sizes are realizable.
Leaving out an assumption the arbiter or the buffer needs makes the game unrealizable, so the
realizable verdicts are not won by a vacuous environment. The strategy of AMBA with two
masters is checked by the independent verifier (its symbolic mode: the explicit strategy has
tens of thousands of states).
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from bench.suites.amba import SIZES as AMBA_SIZES
from bench.suites.amba import amba_spec
from bench.suites.genbuf import SIZES as GENBUF_SIZES
from bench.suites.genbuf import genbuf_spec
from mtdra.gr1.options import Reordering, SolverOptions
from mtdra.gr1.pipeline import Products, synthesize
from mtdra.spec import parse_spec
from mtdra.spec.ast import Side
from mtdra.spec.gr1spec import Kind
from mtdra.verify.cli import main as verify_main

ROOT = Path(__file__).resolve().parents[2]
REORDER = SolverOptions(reordering=Reordering.DYNAMIC)


def _bits(n: int) -> int:
    """ceil(log2 n), at least 1: the width of AMBA's hmaster and GenBuf's SLC."""
    bits = 1
    while 2 ** bits < n:
        bits += 1
    return bits


def _without(text: str, label: str) -> str:
    """``text`` without the one statement line that starts with ``label``."""
    lines = text.splitlines(keepends=True)
    kept = [line for line in lines if not line.startswith(label)]
    assert len(kept) == len(lines) - 1, label
    return "".join(kept)


def _realizable(text: str, name: str) -> bool:
    return synthesize(parse_spec(text, name), REORDER).realizable


def test_the_published_sizes() -> None:
    """AMBA with 2 to 12 masters, GenBuf with 1 to 64 senders (the module docstrings say
    where these ranges come from)."""
    assert (AMBA_SIZES.start, AMBA_SIZES.stop, AMBA_SIZES.step) == (2, 13, 1)
    assert (GENBUF_SIZES.start, GENBUF_SIZES.stop, GENBUF_SIZES.step) == (1, 65, 1)


@pytest.mark.parametrize("n", [-1, 0, 1])
def test_amba_needs_two_masters(n: int) -> None:
    with pytest.raises(ValueError, match="n >= 2"):
        amba_spec(n)


@pytest.mark.parametrize("n", [-1, 0])
def test_genbuf_needs_one_sender(n: int) -> None:
    with pytest.raises(ValueError, match="n >= 1"):
        genbuf_spec(n)


GENERATORS: dict[str, Callable[[int], str]] = {"amba": amba_spec, "genbuf": genbuf_spec}
# GenBuf's sizes past 16 are checked in steps: each text takes seconds to check at 64.
EVERY_SIZE = ([("amba", n) for n in AMBA_SIZES]
              + [("genbuf", n) for n in GENBUF_SIZES if n <= 16 or n % 16 == 0 or n == 24])


def _stated(family: str, n: int) -> tuple[int, int, list[int], dict[str, list[str]]]:
    """What the module docstring states for ``n``: the numbers of inputs and outputs, of parts
    (env init, safety, liveness, then sys init, safety, liveness), and runs of variables named
    by a prefix, in order."""
    b = _bits(n)
    if family == "amba":
        return 2 * n + 3, 2 * n + b + 10, [1, 1, 2, 1, 11, n], {
            "hbusreq": [f"hbusreq{i}" for i in range(n)],
            "hmaster": [f"hmaster{j}" for j in range(b)],
            "stateG10_": [f"stateG10_{i}" for i in range(1, n)]}
    return n + 4, n + b + 7, [1, 4, 2, 1, 11 if n > 1 else 10, n + 1], {
        "StoB_REQ": [f"StoB_REQ{i}" for i in range(n)],
        "BtoS_ACK": [f"BtoS_ACK{i}" for i in range(n)],
        "SLC": [f"SLC{j}" for j in range(b)]}


@pytest.mark.parametrize(("family", "n"), EVERY_SIZE)
def test_every_size_has_the_variables_and_parts_it_states(family: str, n: int) -> None:
    text = GENERATORS[family](n)
    assert GENERATORS[family](n) == text
    spec = parse_spec(text, f"{family}{n}.gr1")
    assert spec.name == f"{family}{n}"
    inputs, outputs, parts, runs = _stated(family, n)
    assert all(v.is_bool for v in spec.variables)
    assert (len(spec.env_vars), len(spec.sys_vars)) == (inputs, outputs)
    assert [len(spec.parts_of(side, kind)) for side in Side for kind in Kind] == parts
    names = [v.name for v in spec.variables]
    for prefix, expected in runs.items():
        assert [name for name in names if name.startswith(prefix)] == expected


def test_the_text_is_the_same_in_every_process() -> None:
    """No hash order leaks into the text: two interpreters with other hash seeds agree with
    this one, byte for byte."""
    code = ("import sys; sys.path.insert(0, sys.argv[1]);"
            "from bench.suites.amba import amba_spec; from bench.suites.genbuf import genbuf_spec;"
            "sys.stdout.write(amba_spec(5) + genbuf_spec(5))")
    expected = amba_spec(5) + genbuf_spec(5)
    for seed in ("1", "2"):
        out = subprocess.run([sys.executable, "-c", code, str(ROOT)], capture_output=True,
                             text=True, check=True, env={"PYTHONHASHSEED": seed})
        assert out.stdout == expected


@pytest.mark.parametrize(("family", "n"), [
    ("amba", 2), pytest.param("amba", 3, marks=pytest.mark.slow), ("genbuf", 2), ("genbuf", 3),
])
def test_the_small_sizes_are_realizable(family: str, n: int) -> None:
    text = GENERATORS[family](n)
    assert _realizable(text, f"{family}{n}.gr1")


@pytest.mark.parametrize(("family", "label"), [
    ("amba", "assume A2:"),    # G F hready: without it no new transfer may start
    ("amba", "assume A1:"),    # a locked INCR burst may hold the bus forever
    ("genbuf", "assume A2_0:"),  # a receiver that never acknowledges: the FIFO never drains
    ("genbuf", "assume A2_1:"),
])
def test_without_a_needed_assumption_the_game_is_lost(family: str, label: str) -> None:
    text = GENERATORS[family](2)
    assert not _realizable(_without(text, label), f"{family}2.gr1")


@pytest.mark.slow
@pytest.mark.parametrize(("family", "old", "new"), [
    # no transfer may start after the first: the bus stays with master 0
    ("amba", "guarantee G1: G (!hready -> !start')", "guarantee G1: G !start'"),
    # never a dequeue: the FIFO's data is never taken
    ("genbuf", "G (EMPTY -> !DEQ)", "G !DEQ"),
])
def test_a_guarantee_made_too_strong_loses_the_game(family: str, old: str, new: str) -> None:
    text = GENERATORS[family](2)
    assert text.count(old) == 1
    assert not _realizable(text.replace(old, new), f"{family}2.gr1")


def test_the_amba_strategy_passes_the_independent_verifier(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = parse_spec(amba_spec(2), "amba2.gr1")
    result = synthesize(spec, REORDER, Products(symbolic=True))
    assert result.symbolic is not None
    bdds, _ = result.symbolic.write(tmp_path / "amba2.dd.json")
    assert verify_main([str(bdds)]) == 0
    assert capsys.readouterr().out.startswith("verified: ")
