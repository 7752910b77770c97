"""Exclusive groups (issue 8): one-hot booleans solved as one integer each.

Checked here: which groups are found and which are refused; that the compressed game has the
verdict of the original; that the expanded strategy is a strategy of the original spec for the
independent verifier (and meets the scenario's own objective); that it is the very file the
plain solver writes; that runs are reproducible.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from profiles import examples
from scenario_gen import scenarios

from mtdra.formats.strategy_file import read_strategy
from mtdra.gr1 import Products, SolverOptions, solve, synthesize
from mtdra.gr1.counter import counterstrategy
from mtdra.gr1.exclusive import ExclusiveGroup, compress, find_groups
from mtdra.gr1.symbolic_strategy import symbolic_strategy
from mtdra.gr1.writeback import expand_counterstrategy, expand_strategy, expand_symbolic
from mtdra.scenario.generate import generate_onehot
from mtdra.scenario.model import Capture, Rules, Scenario, load_scenario
from mtdra.spec import parse_spec, print_expr
from mtdra.spec.ast import Owner
from mtdra.spec.gr1spec import GR1Spec, InitMode, Kind, Semantics, Variable
from mtdra.strategy import ExplicitStrategy
from mtdra.symbolic import exactly_one
from mtdra.verify.objective import check_objective
from mtdra.verify.strategy_check import check_strategy
from mtdra.verify.symbolic_check import check_strategy_symbolically, check_symbolic_strategy

ROOT = Path(__file__).resolve().parents[2]
STRATEGY = Products(strategy=True)


def solved_plainly(spec: GR1Spec, semantics: Semantics = Semantics.MEALY,
          init: InitMode = InitMode.FORALL_EXISTS) -> ExplicitStrategy | None:
    """The strategy of ``spec`` solved as written."""
    options = SolverOptions(semantics=semantics, init=init, exclusive=False)
    return synthesize(spec, options, STRATEGY).explicit()


def with_groups(spec: GR1Spec, semantics: Semantics = Semantics.MEALY,
                init: InitMode = InitMode.FORALL_EXISTS) -> ExplicitStrategy | None:
    """The strategy of ``spec`` with its exclusive groups solved as integers."""
    return synthesize(spec, SolverOptions(semantics=semantics, init=init), STRATEGY).explicit()
PAPER = ROOT / "examples" / "paper_example1.yaml"

def _plain_is_quick(scenario: Scenario) -> bool:
    """The plain solver takes minutes on one-hot specs with two defenders and swap capture
    (five arrays of booleans), so those are left out where it is the reference."""
    return len(scenario.defenders) == 1 or scenario.rules.capture is not Capture.SWAP


SMALL_SCENARIOS = scenarios(max_rows=3, max_cols=3, max_targets=2).filter(_plain_is_quick)

SLOW = settings(max_examples=examples(40), deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@pytest.fixture(scope="module")
def paper() -> tuple[Scenario, GR1Spec]:
    scenario = load_scenario(PAPER)
    return scenario, parse_spec(generate_onehot(scenario), "paper_example1.gr1")


def _summary(groups: tuple[ExclusiveGroup, ...]) -> list[tuple[str, Owner, int]]:
    return [(g.name, g.owner, g.size) for g in groups]


# --- finding groups --------------------------------------------------------------------------


def test_paper_example_has_both_vehicles_as_groups(paper: tuple[Scenario, GR1Spec]) -> None:
    _, spec = paper
    groups = find_groups(spec)
    # t[1..3] are booleans of one array too, but cumulative flags, not exactly-one.
    assert _summary(groups) == [("d", Owner.ENV, 48), ("a", Owner.SYS, 48)]
    a = groups[1]
    # Codes run against the spec order: code 0 is the last cell.
    assert a.members[0] == "a[6][8]" and a.members[-1] == "a[1][1]"
    assert a.code("a[1][1]") == 47
    compressed = compress(spec, groups)
    assert [(v.name, v.lo, v.hi, v.is_bool) for v in compressed.variables[:2]] == [
        ("d", 0, 47, False), ("a", 0, 47, False)]
    assert [p.name for p in compressed.parts] == [p.name for p in spec.parts]
    assert [(p.side, p.kind) for p in compressed.parts] == [(p.side, p.kind) for p in spec.parts]


HEADER = "sys x[1..4]\nenv e\n"
EXACTLY_ONE = ("G (exists i in 1..4: x[i]' & (forall k in 1..4 if k != i: !x[k]'))")
INIT_ONE = "x[1] & !x[2] & !x[3] & !x[4]"


@pytest.mark.parametrize(("text", "found"), [
    # The plain case, and exactly-one stated as a sum of two safety parts.
    (f"guarantee {INIT_ONE}\nguarantee {EXACTLY_ONE}\n", True),
    (f"guarantee {INIT_ONE}\nguarantee G (x[1]' | x[2]' | x[3]' | x[4]')\n"
     "guarantee G (forall i in 1..4, k in 1..4 if i < k: !(x[i]' & x[k]'))\n", True),
    # Split across conjuncts of one part, with an unrelated conjunct beside them.
    (f"guarantee {INIT_ONE}\nguarantee G (x[1]' | x[2]' | x[3]' | x[4]') & G (e -> x[1]')"
     " & G (forall i in 1..4, k in 1..4 if i < k: !(x[i]' & x[k]'))\n", True),
    # No exactly-one at all, only at least one, only at most one.
    (f"guarantee {INIT_ONE}\nguarantee G (x[1]' -> x[2]')\n", False),
    (f"guarantee {INIT_ONE}\nguarantee G (x[1]' | x[2]' | x[3]' | x[4]')\n", False),
    (f"guarantee {INIT_ONE}\n"
     "guarantee G (forall i in 1..4, k in 1..4 if i < k: !(x[i]' & x[k]'))\n", False),
    # Exactly-one only when something else holds: it reads e as well, so it does not count.
    (f"guarantee {INIT_ONE}\nguarantee G (e -> ({EXACTLY_ONE[3:-1]}))\n", False),
    # Init does not imply it: free, at least one, or two cells at once.
    (f"guarantee {EXACTLY_ONE}\n", False),
    (f"guarantee x[1] | x[2]\nguarantee {EXACTLY_ONE}\n", False),
    (f"guarantee x[1] & x[2]\nguarantee {EXACTLY_ONE}\n", False),
    # Exactly-one of the current values in safety says nothing about the next state.
    (f"guarantee {INIT_ONE}\nguarantee G (exists i in 1..4: x[i] & "
     "(forall k in 1..4 if k != i: !x[k]))\n", False),
])
def test_groups_are_found_only_when_proved(text: str, found: bool) -> None:
    spec = parse_spec(HEADER + text)
    assert _summary(find_groups(spec)) == ([("x", Owner.SYS, 4)] if found else [])


def test_singularity_constraints_become_true_and_nothing_else() -> None:
    # The exactly-one conjunct says no more than the integer's domain; "x[1]' | x[2]'" and
    # the rule that reads e say more, and stay.
    spec = parse_spec(HEADER + f"guarantee {INIT_ONE}\nguarantee {EXACTLY_ONE}\n"
                      "guarantee G (x[1]' | x[2]')\nguarantee G (e -> x[1]')\n")
    (group,) = find_groups(spec)
    assert group.implied == (spec.parts[1].formula,)
    compressed = compress(spec, (group,))
    safety = [print_expr(p.formula) for p in compressed.parts if p.kind is Kind.SAFETY]
    assert safety == ["true", "X (x = 3) | X (x = 2)", "e -> X (x = 3)"]
    # Same game: the winning region of the compressed spec, with and without the rewrite.
    kept = compress(spec, (dataclasses.replace(group, implied=()),))
    assert solve(compressed).realizable == solve(kept).realizable
    first, second = solved_plainly(compressed), solved_plainly(kept)
    assert first is not None and second is not None
    assert first.to_json() == second.to_json()


def test_paper_example_singularity_constraints_are_implied(
    paper: tuple[Scenario, GR1Spec]
) -> None:
    _, spec = paper
    d, a = find_groups(spec)
    sing = {p.name: p.formula for p in spec.parts if p.kind is Kind.SAFETY}
    assert [c is sing["phi_d_sing"] for c in d.implied] == [True]
    assert [c is sing["phi_a_sing"] for c in a.implied] == [True]


def test_sys_group_may_get_its_init_from_the_environment() -> None:
    # θe ∧ θs implies exactly-one though θs alone does not.
    text = ("env e\nsys x[1..3]\nassume e\n"
            "guarantee e -> (x[2] & !x[1] & !x[3])\n"
            "guarantee G (exists i in 1..3: x[i]' & (forall k in 1..3 if k != i: !x[k]'))\n")
    assert _summary(find_groups(parse_spec(text))) == [("x", Owner.SYS, 3)]


def test_env_group_needs_its_own_assumption() -> None:
    sing = "G (exists i in 1..3: y[i]' & (forall k in 1..3 if k != i: !y[k]'))"
    init = "assume y[1] & !y[2] & !y[3]\n"
    head = "env y[1..3]\nsys s\n"
    assert _summary(find_groups(parse_spec(head + init + f"assume {sing}\n"))) == [
        ("y", Owner.ENV, 3)]
    # The system cannot make the environment's moves exactly-one.
    assert find_groups(parse_spec(head + init + "assume G true\nguarantee G s\n")) == ()


def test_small_arrays_are_no_groups() -> None:
    text = ("sys x[1..2]\nguarantee x[1] & !x[2]\n"
            "guarantee G ((x[1]' | x[2]') & !(x[1]' & x[2]'))\n")
    assert find_groups(parse_spec(text)) == ()


def test_name_clash_gets_a_fresh_name() -> None:
    spec = parse_spec(HEADER + f"guarantee {INIT_ONE}\nguarantee {EXACTLY_ONE}\n")
    clashing = dataclasses.replace(
        spec, variables=(*spec.variables, Variable("x", Owner.SYS, 0, 3, False),
                         Variable("x_onehot", Owner.ENV, 0, 1, True)))
    (group,) = find_groups(clashing)
    assert group.name == "x_onehot2"
    names = [v.name for v in compress(clashing, (group,)).variables]
    assert len(names) == len(set(names))


# --- the game is the same --------------------------------------------------------------------


def _verified(strategy: ExplicitStrategy | None, spec: GR1Spec, scenario: Scenario) -> str:
    """The strategy's text, after checking it against the original spec and the scenario.
    The paper example has 2 x 48 booleans, which the explicit verifier takes tens of seconds
    over; the symbolic one (its own BDD code, not the solver's) does the same checks faster.
    The explicit verifier checks the random scenarios below."""
    assert strategy is not None
    data = json.loads(strategy.to_json())
    result = check_strategy_symbolically(read_strategy(data, spec), spec)
    assert result.ok, result.report()
    objective = check_objective(data, scenario)
    assert objective.ok, objective.report()
    return strategy.to_json()


@pytest.mark.slow
def test_paper_example_strategy_is_the_plain_one(paper: tuple[Scenario, GR1Spec]) -> None:
    scenario, spec = paper
    text = _verified(with_groups(spec), spec, scenario)
    plain = solved_plainly(spec)
    assert plain is not None
    assert text == plain.to_json()


@pytest.mark.slow
def test_paper_example_moore_agrees(paper: tuple[Scenario, GR1Spec]) -> None:
    scenario, spec = paper
    _verified(with_groups(spec, Semantics.MOORE), spec, scenario)
    assert solve(spec, SolverOptions(semantics=Semantics.MOORE)).realizable


def test_runs_are_reproducible(paper: tuple[Scenario, GR1Spec]) -> None:
    _, spec = paper
    first, second = with_groups(spec), with_groups(spec)
    assert first is not None and second is not None
    assert first.to_json() == second.to_json()
    assert find_groups(spec) == find_groups(spec)


@SLOW
@given(scenario=SMALL_SCENARIOS,
       semantics=st.sampled_from(list(Semantics)), init=st.sampled_from(list(InitMode)))
def test_random_one_hot_scenarios_agree(
    scenario: Scenario, semantics: Semantics, init: InitMode
) -> None:
    spec = parse_spec(generate_onehot(scenario))
    plain = solved_plainly(spec, semantics, init)
    strategy = with_groups(spec, semantics, init)
    assert (strategy is None) == (plain is None)
    if strategy is None or plain is None:
        return
    data = json.loads(strategy.to_json())
    result = check_strategy(data, spec)
    assert result.ok, result.report()
    if init is InitMode.FORALL_EXISTS:
        objective = check_objective(data, scenario)
        assert objective.ok, objective.report()
    # The arrays stand together in the spec, so the choices are the plain solver's.
    assert strategy.to_json() == plain.to_json()


@SLOW
@given(scenario=SMALL_SCENARIOS,
       semantics=st.sampled_from(list(Semantics)))
def test_counterstrategies_expand_to_the_plain_one(
    scenario: Scenario, semantics: Semantics
) -> None:
    spec = parse_spec(generate_onehot(scenario))
    groups = find_groups(spec)
    original = solve(spec, SolverOptions(semantics=semantics), early_stop=False)
    compressed = solve(compress(spec, groups), SolverOptions(semantics=semantics),
                       early_stop=False)
    assert compressed.realizable == original.realizable
    if original.realizable:
        return
    expanded = expand_counterstrategy(counterstrategy(compressed), spec, groups)
    assert expanded.to_json() == counterstrategy(original).to_json()


def _symbolic_files(spec: GR1Spec, folder: Path, semantics: Semantics, init: InitMode,
                    groups: tuple[ExclusiveGroup, ...]) -> tuple[Path, Path] | None:
    solution = solve(compress(spec, groups), SolverOptions(semantics=semantics, init=init))
    if not solution.realizable:
        return None
    return expand_symbolic(symbolic_strategy(solution), spec, groups).write(
        folder / "strategy.dd.json")


@SLOW
@given(scenario=SMALL_SCENARIOS,
       semantics=st.sampled_from(list(Semantics)), init=st.sampled_from(list(InitMode)))
def test_random_one_hot_symbolic_strategies_speak_of_the_booleans(
    scenario: Scenario, semantics: Semantics, init: InitMode,
    tmp_path_factory: pytest.TempPathFactory,
) -> None:
    """Solved with groups, the symbolic strategy is one of the original spec for the
    independent verifier, and its winning region is the plain solver's at exclusive states."""
    from dd import cudd

    spec = parse_spec(generate_onehot(scenario))
    groups = find_groups(spec)
    assume(groups)  # grids of fewer than three cells have none
    folder = tmp_path_factory.mktemp("onehot")
    files = _symbolic_files(spec, folder, semantics, init, groups)
    plain_folder = folder / "plain"
    plain_folder.mkdir()
    plain = _symbolic_files(spec, plain_folder, semantics, init, ())
    assert (files is None) == (plain is None)
    if files is None or plain is None:
        return
    meta = json.loads(files[1].read_text(encoding="utf-8"))
    assert [v["name"] for v in meta["variables"]] == [v.name for v in spec.variables]
    result = check_symbolic_strategy(meta, str(files[0]), spec)
    assert result.ok, result.report()
    bdd = cudd.BDD()
    ours, theirs = bdd.load(str(files[0])), bdd.load(str(plain[0]))
    exclusive = bdd.true
    for group in groups:
        exclusive &= exactly_one(bdd, [bdd.var(member) for member in group.members])
    assert ours["winning"] == theirs["winning"] & exclusive
    del ours, theirs, exclusive


SMALL = Scenario(name="small", rows=3, cols=4, targets=((1, 4), (3, 2)), attacker=(1, 1),
                 defenders=((3, 4),), obstacles=frozenset({(2, 2)}),
                 rules=Rules(False, False, Capture.SAME_CELL, 4), semantics=Semantics.MEALY)


def test_expansion_renumbers_in_the_documented_order() -> None:
    spec = parse_spec(generate_onehot(SMALL))
    groups = find_groups(spec)
    assert _summary(groups) == [("d", Owner.ENV, 12), ("a", Owner.SYS, 12)]
    # Number the codes the other way round: the choices differ from the plain solver's, but the
    # file is still a canonical, verified strategy of the original spec.
    flipped = tuple(dataclasses.replace(g, members=tuple(reversed(g.members))) for g in groups)
    strategy = solved_plainly(compress(spec, flipped))
    assert strategy is not None
    expanded = expand_strategy(strategy, spec, flipped)
    data = json.loads(expanded.to_json())
    assert check_strategy(data, spec).ok
    assert check_objective(data, SMALL).ok
    ids = [s.id for s in expanded.states]
    assert ids == list(range(len(ids)))
    keys = [(t.source, tuple(int(v) for v in t.inputs)) for t in expanded.transitions]
    assert keys == sorted(keys)
    plain = solved_plainly(spec)
    assert plain is not None
    assert expanded.variables == plain.variables
    assert expanded.spec_text == plain.spec_text


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_counterstrategy_of_a_staying_defender(semantics: Semantics) -> None:
    scenario = dataclasses.replace(SMALL, rules=Rules(True, False, Capture.SAME_CELL, 4))
    spec = parse_spec(generate_onehot(scenario))
    groups = find_groups(spec)
    assert len(groups) == 2
    assert with_groups(spec, semantics) is None
    compressed = solve(compress(spec, groups), SolverOptions(semantics=semantics),
                       early_stop=False)
    assert not compressed.realizable
    expanded = expand_counterstrategy(counterstrategy(compressed), spec, groups)
    assert expanded.play
    plain = counterstrategy(solve(spec, SolverOptions(semantics=semantics), early_stop=False))
    assert expanded.to_json() == plain.to_json()
    assert expanded.play_table() == plain.play_table()


@pytest.mark.slow
def test_synth_solves_groups_as_integers_and_writes_the_same_files(tmp_path: Path) -> None:
    """`mtdra synth` uses the groups unless --no-exclusive; the files are the same bytes."""
    import io

    from mtdra.commands.synth import Outputs, synth

    root = Path(__file__).resolve().parents[2] / "examples"
    for name, realizable in (("paper_example1.yaml", True), ("defender_may_stay.yaml", False)):
        spec = parse_spec(generate_onehot(load_scenario(root / name)))
        written = []
        for exclusive in (True, False):
            target = tmp_path / f"{name}.{exclusive}.json"
            out = io.StringIO()
            outputs = Outputs(strategy=str(target) if realizable else None,
                              counterstrategy=None if realizable else str(target))
            code = synth(spec, SolverOptions(exclusive=exclusive), outputs, out)
            assert code == (0 if realizable else 1)
            report = out.getvalue()
            assert ("exclusive groups solved as integers: d (48 booleans), a (48 booleans)"
                    in report) == exclusive
            written.append(target.read_bytes())
        assert written[0] == written[1]


@pytest.mark.slow
def test_synth_writes_a_one_hot_symbolic_strategy_in_the_booleans(tmp_path: Path) -> None:
    """`mtdra synth --symbolic` solves the groups as integers too; the files name the spec's
    own variables, pass the verifier and are the same bytes on a second run."""
    import io

    from mtdra.commands.synth import Outputs, synth
    from mtdra.verify.cli import main as verify

    spec = parse_spec(generate_onehot(load_scenario(PAPER)), "paper_example1.gr1")
    written = []
    for run in ("first", "second"):
        target = tmp_path / run / "strategy.dd.json"
        target.parent.mkdir()
        out = io.StringIO()
        assert synth(spec, SolverOptions(), Outputs(symbolic=str(target)), out) == 0
        assert "exclusive groups solved as integers: d (48 booleans), a (48 booleans)" in (
            out.getvalue())
        meta = json.loads(target.with_name(target.name + ".vars.json").read_text())
        assert meta["variables"][0]["digits"] == [spec.variables[0].name]
        assert verify([str(target)]) == 0
        written.append(target.read_bytes())
    assert written[0] == written[1]
