"""Explicit extraction: the walk state by state, with the strategy relation narrowed for all
states at once or state by state, and the extraction in bulk (``mtdra.gr1.bulk``, arrays
written straight to the file) give the same, byte-identical strategy file, under both
semantics, all initial modes and both backends."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mtdra.gr1 import solve
from mtdra.gr1.bulk import extract_table
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import InitMode, Semantics

# The module itself: ``mtdra.gr1.extraction`` names the function once ``mtdra.gr1`` is imported.
extract_module = importlib.import_module("mtdra.gr1.extraction")

EXAMPLE = """
spec walk
env e : 0..3
sys s : 0..3
sys b : bool
assume G (e' = e + 1 | e' = e - 1 | e' = e)
guarantee s = 0 & !b
guarantee G (s' = s + 1 | s' = s - 1 | s' = s)
guarantee G F s = e
guarantee G F b
"""


def _both_ways(spec_text_or_spec: object, semantics: Semantics, init: InitMode,
               backend: str, monkeypatch: pytest.MonkeyPatch) -> None:
    spec = (parse_spec(spec_text_or_spec) if isinstance(spec_text_or_spec, str)
            else spec_text_or_spec)
    solution = solve(spec, semantics, init, backend, early_stop=False)
    if not solution.realizable:
        return
    files = []
    for budget in (10**12, 0):  # all states at once, then state by state
        monkeypatch.setattr(extract_module, "GLOBAL_BUDGET", budget)
        files.append(extract_module.walk(solution).to_json())
    assert files[0] == files[1]
    monkeypatch.setattr(extract_module, "GLOBAL_BUDGET", 10**12)
    table = extract_table(solution)
    if table is not None:
        assert "".join(table.json_chunks()) == files[0]
        assert table.to_explicit() == extract_module.walk(solution)
    assert extract_module.extract(solution).to_json() == files[0]


@pytest.mark.parametrize("backend", ["cudd", "autoref"])
@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_both_ways_agree_on_an_example(semantics: Semantics, backend: str,
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    _both_ways(EXAMPLE, semantics, InitMode.FORALL_EXISTS, backend, monkeypatch)


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data(), semantics=st.sampled_from(list(Semantics)),
       init=st.sampled_from(list(InitMode)))
def test_both_ways_agree_on_random_specs(data: st.DataObject, semantics: Semantics,
                                         init: InitMode, monkeypatch: pytest.MonkeyPatch) -> None:
    spec = data.draw(gr1_specs(moore=semantics is Semantics.MOORE), label="spec")
    _both_ways(spec, semantics, init, "cudd", monkeypatch)


def test_the_bulk_file_is_written_in_pieces_the_same(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    import mtdra.gr1.bulk as bulk

    solution = solve(parse_spec(EXAMPLE), Semantics.MEALY, InitMode.FORALL_FORALL, "cudd")
    table = extract_table(solution)
    assert table is not None and table.state_count > 3
    monkeypatch.setattr(bulk, "CHUNK", 2)  # several pieces of states and of transitions
    table.write(tmp_path / "s.json")
    assert (tmp_path / "s.json").read_text(encoding="utf-8") == (
        extract_module.walk(solution).to_json())


def test_states_too_wide_to_pack_are_walked() -> None:
    wide = "env e : 0..1\n" + "".join(f"sys s{k} : 0..3\n" for k in range(32)) + (
        "guarantee G F s0 = e\n")
    solution = solve(parse_spec(wide), Semantics.MEALY, InitMode.FORALL_EXISTS, "cudd")
    assert solution.realizable
    assert extract_table(solution) is None  # 65 bits of values
    assert len(extract_module.extract(solution).states) > 0


@settings(max_examples=200, deadline=None)
@given(rows=st.lists(st.lists(st.booleans(), min_size=8, max_size=8), min_size=4, max_size=4))
def test_the_smallest_answers_keep_the_least_answer_of_each_state(
        rows: list[list[bool]]) -> None:
    # A relation of two state digits s0 s1 and three answer digits y0 y1 y2: rows[s][y] says
    # whether answer y (y0 most significant) is allowed from state s.
    from mtdra.symbolic import make_manager

    m = make_manager("autoref")
    m.declare("s0", "y0", "s1", "y1", "y2")  # answer digits between the state's, as in games

    def cube(prefix: str, value: int, width: int) -> object:
        return m.cube({f"{prefix}{k}": bool(value >> (width - 1 - k) & 1) for k in range(width)})

    relation = m.false
    expected = m.false
    for s, allowed in enumerate(rows):
        answers = [y for y in range(8) if allowed[y]]
        for y in answers:
            relation |= cube("s", s, 2) & cube("y", y, 3)
        if answers:
            expected |= cube("s", s, 2) & cube("y", min(answers), 3)
    chosen = extract_module.smallest_answers(m, relation, ["y0", "y1", "y2"])
    assert chosen == expected
