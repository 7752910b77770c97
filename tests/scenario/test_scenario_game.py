"""The explicit grid game (``mtdra.verify.scenario_game``): hand-made scenarios with verdicts worked
out by hand, then the main property: on random scenarios its verdict (and its winning set on the
reachable states) equals that of ``mtdra generate`` + the symbolic GR(1) solver, for the integer
and the one-hot encoding.

With ``capture: swap`` these comparisons found a bug in the generator (since fixed): the memory of
the previous cells was updated after a capture, so a swap capture was forgotten one step later.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from profiles import examples
from scenario_gen import scenarios

from mtdra.errors import InputError
from mtdra.gr1 import SolverOptions, solve
from mtdra.scenario import generate as generate_module
from mtdra.scenario.generate import generate_int
from mtdra.scenario.model import Capture, OptimalRules, Rules, Scenario, load_scenario
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import Semantics
from mtdra.verify.scenario_game import GameState, caught, scenario_realizable, solve_scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def corridor(cols: int, attacker: int, defender: int, targets: tuple[int, ...],
             **rules: object) -> Scenario:
    """A 1 x cols corridor; cells given by column."""
    return Scenario("corridor", 1, cols, tuple((1, t) for t in targets), (1, attacker),
                    ((1, defender),), rules=Rules(**rules))  # type: ignore[arg-type]


# --- hand-made verdicts ----------------------------------------------------------------


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_paper_example_is_realizable_when_both_must_move(semantics: Semantics) -> None:
    # P11 and P41 have different colours of the chessboard: the vehicles never meet.
    scenario = load_scenario(EXAMPLES / "paper_example1.yaml")
    solution = solve_scenario(scenario, semantics)
    assert solution.realizable
    assert solution.winning == solution.states


def test_paper_example_with_a_defender_that_may_stay_is_unrealizable() -> None:
    # The defender reaches P57 in 7 moves and waits; the attacker needs 10 moves.
    scenario = load_scenario(EXAMPLES / "defender_may_stay.yaml")
    assert not scenario_realizable(scenario)
    assert not scenario_realizable(scenario, Semantics.MOORE)


def test_corridor_where_the_defender_blocks_the_only_way() -> None:
    # 1x3: attacker P11 must move to P12, and the defender (P13) must move to P12 too.
    assert not scenario_realizable(corridor(3, 1, 3, (2,)))
    # The target behind the defender is never reached either, even when both may stay.
    assert not scenario_realizable(corridor(3, 1, 2, (3,), defender_may_stay=True,
                                            attacker_may_stay=True))


def test_corridor_reaching_a_target_next_to_the_start_wins() -> None:
    # 1x3, attacker P12, defender P11 (different colour), target P13: one step.
    assert scenario_realizable(corridor(3, 2, 1, (3,)))
    # The attacker starting on its only target arrives at once.
    assert scenario_realizable(corridor(3, 2, 1, (2,)))


def test_only_swap_capture_catches_the_attacker() -> None:
    # 1x3, attacker P11, defender P12, target P13. Both must move, so the first step is
    # attacker -> P12 and defender -> P11 (a swap) or P13. Under same-cell capture the
    # attacker then walks on to P13; under swap capture the swap catches it.
    same = corridor(3, 1, 2, (3,))
    swap = corridor(3, 1, 2, (3,), capture=Capture.SWAP)
    assert scenario_realizable(same)
    assert not scenario_realizable(swap)
    crossed = GameState((1, 2), ((1, 1),), 0, ((1, 1), (1, 2)))
    assert caught(swap, crossed) and not caught(same, crossed)
    # Read literally, the step rule forgets the swap one step later, and the attacker wins.
    assert solve_scenario(swap, capture_is_final=False).realizable


def test_adjacent_capture_keeps_the_attacker_off_a_target_next_to_the_defender() -> None:
    # 1x4, attacker P11, target P12, defender P14, both may stay. Same-cell: step to P12
    # at once. Adjacent: the defender moves to P13 and sits there; P12 is next to it.
    assert scenario_realizable(corridor(4, 1, 4, (2,), defender_may_stay=True,
                                        attacker_may_stay=True))
    assert not scenario_realizable(corridor(4, 1, 4, (2,), defender_may_stay=True,
                                            attacker_may_stay=True, capture=Capture.ADJACENT))


def test_mealy_and_moore_differ() -> None:
    # 2x2, 8-neighbourhood, both must move, attacker P12, defender P11, target P22. Under
    # Mealy the attacker sees where the defender goes and steps elsewhere (P22 when free);
    # under Moore the defender can always guess the attacker's cell.
    scenario = Scenario("diag", 2, 2, ((2, 2),), (1, 2), ((1, 1),),
                        rules=Rules(neighbourhood=8))
    assert scenario_realizable(scenario, Semantics.MEALY)
    assert not scenario_realizable(scenario, Semantics.MOORE)


def test_stuck_defender_loses_and_stuck_attacker_loses() -> None:
    # A defender walled in by obstacles (must move, no neighbour): the attacker wins at once.
    walled = Scenario("walled", 2, 3, ((2, 3),), (1, 3), ((1, 1),),
                      obstacles=frozenset({(1, 2), (2, 1)}))
    assert scenario_realizable(walled)
    # A walled-in attacker while the defender can move: lost.
    stuck = Scenario("stuck", 2, 3, ((2, 3),), (1, 1), ((1, 3),),
                     obstacles=frozenset({(1, 2), (2, 1)}))
    assert not scenario_realizable(stuck)


def test_two_defenders_catch_what_one_cannot() -> None:
    # 1x5 corridor, attacker P13, target P11, both may stay. One defender in P15 is too far
    # away; a second one already sitting on P11 keeps it.
    one = Scenario("one", 1, 5, ((1, 1),), (1, 3), ((1, 5),), rules=Rules(True, True))
    two = Scenario("two", 1, 5, ((1, 1),), (1, 3), ((1, 5), (1, 1)), rules=Rules(True, True))
    assert scenario_realizable(one)
    assert not scenario_realizable(two)


def test_optimal_rules_are_out_of_scope() -> None:
    scenario = Scenario("opt", 1, 3, ((1, 3),), (1, 1), ((1, 2),),
                        optimal=OptimalRules(enabled=True))
    with pytest.raises(InputError, match="phi_a_opt"):
        scenario_realizable(scenario)


# --- the reference against generate + solve --------------------------------------------


def _valuation(scenario: Scenario, state: GameState) -> dict[str, int]:
    """The integer encoding's valuation of a game state (the contract in scenario.md)."""
    values = {"ar": state.attacker[0], "ac": state.attacker[1], "phase": state.phase}
    for k, d in enumerate(state.defenders, start=1):
        values[f"d{k}r"], values[f"d{k}c"] = d
    if state.previous is not None:
        values["par"], values["pac"] = state.previous[0]
        for k, pd in enumerate(state.previous[1:], start=1):
            values[f"pd{k}r"], values[f"pd{k}c"] = pd
    return values


def _symbolic_verdict(text: str, scenario: Scenario,
                      states: frozenset[GameState]) -> tuple[bool, set[GameState]]:
    """Solve the generated spec; its verdict and which of ``states`` its W contains. Only plain
    values leave this function, so no BDD node outlives its manager in a failing test."""
    solution = solve(parse_spec(text), SolverOptions(semantics=scenario.semantics),
                     early_stop=False)
    table, true = solution.game.table, solution.game.manager.true
    inside = {s for s in states
              if table.restrict(solution.winning, _valuation(scenario, s)) == true}
    return solution.realizable, inside


def _compare_int(scenario: Scenario) -> None:
    try:
        text = generate_int(scenario)
    except InputError:
        assume(False)
        return
    reference = solve_scenario(scenario)
    realizable, winning = _symbolic_verdict(text, scenario, reference.states)
    assert realizable == reference.realizable, text
    assert winning == set(reference.winning), text


SETTINGS = settings(max_examples=examples(150), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@SETTINGS
@given(scenario=scenarios(captures=(Capture.SAME_CELL, Capture.ADJACENT)))
def test_reference_equals_generate_and_solve(scenario: Scenario) -> None:
    _compare_int(scenario)


@pytest.mark.slow
@settings(max_examples=examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenario=scenarios(captures=(Capture.SWAP,)))
def test_reference_equals_generate_and_solve_under_swap(scenario: Scenario) -> None:
    _compare_int(scenario)


def test_swap_minimal_disagreement() -> None:
    # 1x2: attacker P12 must step onto its target P11, the defender onto P12: a swap.
    scenario = Scenario("swap", 1, 2, ((1, 1),), (1, 2), ((1, 1),),
                        rules=Rules(capture=Capture.SWAP))
    assert not scenario_realizable(scenario)
    realizable = solve(parse_spec(generate_int(scenario))).realizable
    assert realizable is False


@settings(max_examples=examples(80), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scenario=scenarios(max_rows=3, max_cols=3, max_targets=2,
                          captures=(Capture.SAME_CELL, Capture.ADJACENT)))
def test_reference_equals_onehot_generate_and_solve(scenario: Scenario) -> None:
    generate_onehot = getattr(generate_module, "generate_onehot", None)
    if generate_onehot is None:
        pytest.fail("mtdra.scenario.generate.generate_onehot does not exist yet")
    try:
        text = generate_onehot(scenario)
    except InputError:
        assume(False)
        return
    realizable = solve(parse_spec(text), SolverOptions(semantics=scenario.semantics)).realizable
    assert realizable == scenario_realizable(scenario), text


def test_random_scenarios_cover_every_rule() -> None:
    # Guard against a generator that never draws some option. A fixed count, whatever the
    # hypothesis profile: the check needs that many draws, which are cheap.
    seen: set[tuple[str, object]] = set()

    @settings(max_examples=300, deadline=None, database=None,
              suppress_health_check=[HealthCheck.filter_too_much])
    @given(scenario=scenarios())
    def draw(scenario: Scenario) -> None:
        r = scenario.rules
        seen.update({("capture", r.capture), ("nb", r.neighbourhood), ("dms", r.defender_may_stay),
                     ("ams", r.attacker_may_stay), ("sem", scenario.semantics),
                     ("defenders", len(scenario.defenders)), ("targets", len(scenario.targets)),
                     ("obstacles", bool(scenario.obstacles))})

    draw()
    expected = ({("capture", c) for c in Capture} | {("nb", 4), ("nb", 8)}
                | {("dms", b) for b in (False, True)} | {("ams", b) for b in (False, True)}
                | {("sem", s) for s in Semantics} | {("defenders", 1), ("defenders", 2)}
                | {("targets", n) for n in (1, 2, 3)} | {("obstacles", b) for b in (False, True)})
    assert expected <= seen
