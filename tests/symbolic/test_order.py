"""The "related" variable order: which integers it groups, where their digits go, and that it
changes nothing but speed (same verdicts, byte-identical strategies as the index order)."""

from __future__ import annotations

from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples
from scenario_gen import scenarios

from mtdra.gr1 import SolverOptions, solve
from mtdra.gr1.extraction import extract
from mtdra.scenario.generate import generate
from mtdra.scenario.model import Capture, Rules, Scenario
from mtdra.spec import parse_spec
from mtdra.spec.ast import Owner
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics, Variable
from mtdra.symbolic import VarTable, make_manager, variable_order
from mtdra.symbolic.order import MAX_GROUP, related_groups


def _scenario(capture: Capture, defenders: int, size: int = 3) -> Scenario:
    cells = ((size, size), (size, 1), (1, size))[:defenders]
    return Scenario(name="s", rows=size, cols=size, targets=((1, size), (size, 1)),
                    attacker=(1, 1), defenders=cells, obstacles=frozenset(),
                    rules=Rules(True, True, capture, 4), semantics=Semantics.MEALY)


def test_rows_pair_with_rows_and_columns_with_columns() -> None:
    spec = parse_spec(generate(_scenario(Capture.SAME_CELL, 1)))
    assert related_groups(spec, max_zip=0) == [["d1r", "ar"], ["d1c", "ac"]]


def test_rows_and_columns_compared_together_are_zipped() -> None:
    # caught := ar = d1r & ac = d1c reads the rows group and the columns group together.
    spec = parse_spec(generate(_scenario(Capture.SAME_CELL, 1)))
    assert related_groups(spec) == [["d1r", "d1c", "ar", "ac"]]
    # With two defenders the groups have three members each: too large to zip.
    spec = parse_spec(generate(_scenario(Capture.SAME_CELL, 2)))
    assert related_groups(spec) == [["d1r", "d2r", "ar"], ["d1c", "d2c", "ac"]]


def test_groups_of_one_player_are_not_zipped() -> None:
    spec = parse_spec("""
env x : 0..7
env y : 0..7
env u : 0..7
env v : 0..7
sys a : 0..7
guarantee G ((x = u & y = v) -> a' = a)
guarantee G F a = 0
""")
    assert related_groups(spec) == [["x", "u"], ["y", "v"]]


def test_groups_stay_small_with_swap_capture_and_two_defenders() -> None:
    spec = parse_spec(generate(_scenario(Capture.SWAP, 2)))
    groups = related_groups(spec)
    assert groups and all(2 <= len(g) <= MAX_GROUP for g in groups)
    # Rows are never grouped with columns.
    for group in groups:
        assert len({name[-1] for name in group}) == 1
    assert related_groups(spec, max_group=1) == []


def test_one_hot_specs_have_no_groups() -> None:
    spec = parse_spec(generate(_scenario(Capture.SAME_CELL, 1), "onehot"))
    assert related_groups(spec) == []


def test_group_digits_alternate_by_weight() -> None:
    variables = (
        Variable("x", Owner.ENV, 0, 7, False),  # 3 digits
        Variable("b", Owner.ENV, 0, 1, True),
        Variable("y", Owner.SYS, 0, 3, False),  # 2 digits
        Variable("z", Owner.SYS, 0, 3, False),
    )
    table = VarTable(make_manager("autoref"), variables, groups=[["y", "x"]])
    current = [name for name in table.order if not name.endswith("'")]
    assert current == ["x.2", "x.1", "y.1", "x.0", "y.0", "b", "z.1", "z.0"]
    # The interleave order is the grouping of equal widths.
    table = VarTable(make_manager("autoref"), variables, interleave=True)
    current = [name for name in table.order if not name.endswith("'")]
    assert current == ["x.2", "x.1", "x.0", "b", "y.1", "z.1", "y.0", "z.0"]
    assert variable_order(variables, "related") == variable_order(variables, "index")


def _same_result(spec: GR1Spec, semantics: Semantics) -> None:
    results = []
    for order in ("index", "related"):
        solution = solve(spec, SolverOptions(semantics=semantics, init=InitMode.FORALL_EXISTS,
                                             order=order), early_stop=False)
        strategy = extract(solution).to_json() if solution.realizable else None
        results.append((solution.realizable, strategy))
    assert results[0] == results[1]


@settings(max_examples=examples(25), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenario=scenarios(max_rows=4, max_cols=4, max_targets=2))
def test_related_order_gives_the_same_strategy_on_scenarios(scenario: Scenario) -> None:
    _same_result(parse_spec(generate(scenario)), scenario.semantics)


@settings(max_examples=examples(40), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), semantics=st.sampled_from(list(Semantics)))
def test_related_order_gives_the_same_strategy_on_random_specs(
    data: st.DataObject, semantics: Semantics
) -> None:
    spec = data.draw(gr1_specs(moore=semantics is Semantics.MOORE), label="spec")
    _same_result(spec, semantics)


def test_related_order_on_swap_capture_with_two_defenders() -> None:
    scenario = _scenario(Capture.SWAP, 2)
    _same_result(parse_spec(generate(scenario)), scenario.semantics)
