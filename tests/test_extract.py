"""Explicit extraction: narrowing the strategy relation for all states at once and state by
state give the same, byte-identical strategy file, under both semantics and backends."""

from __future__ import annotations

import importlib

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mtdra.gr1 import solve
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import InitMode, Semantics

# The module itself: ``mtdra.gr1.extract`` names the function once ``mtdra.gr1`` is imported.
extract_module = importlib.import_module("mtdra.gr1.extract")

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
        files.append(extract_module.extract(solution).to_json())
    assert files[0] == files[1]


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
