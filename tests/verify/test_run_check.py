"""The independent run checker accepts what the hybrid controller produces, on random
non-square grids, speeds and paths, and rejects broken trajectories (it can fail)."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples
from run_gen import PathCase, checker_input, one_vehicle, path_cases

from mtdra.hybrid import ControllerOptions, FieldKind, Grid, sample, simulate_paths
from mtdra.verify.run_check import check_run

PROPERTY = settings(max_examples=examples(60), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@PROPERTY
@given(path_cases(), st.floats(15.0, 75.0), st.booleans())
def test_funnel_runs_pass_the_checker(case: PathCase, theta: float, synchronized: bool) -> None:
    options = ControllerOptions(FieldKind.FUNNEL, math.radians(theta), synchronized)
    run = simulate_paths(case.grid, one_vehicle(case), options)
    result = check_run(*checker_input(run, sample(run, 16)))
    assert result.ok, result.report()
    moves = sum(1 for a, b in zip(case.path, case.path[1:], strict=False) if a != b)
    assert result.crossings == moves


@settings(max_examples=examples(15), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(path_cases(max_len=6), st.booleans())
def test_target_field_runs_pass_the_checker(case: PathCase, synchronized: bool) -> None:
    run = simulate_paths(case.grid, one_vehicle(case),
                         ControllerOptions(FieldKind.TARGET, synchronized=synchronized))
    result = check_run(*checker_input(run, sample(run, 16)))
    assert result.ok, result.report()


TURN = ((1, 1), (1, 2), (2, 2))


@pytest.mark.parametrize("width,height", [(1.0, 1.0), (2.0, 0.5)])
def test_constant_field_without_dwell_is_rejected_on_a_turn(width: float, height: float) -> None:
    grid = Grid(2, 2, width, height)
    run = simulate_paths(grid, [("a", TURN, 1.0)],
                         ControllerOptions(FieldKind.CONSTANT, dwell=0.0))
    result = check_run(*checker_input(run, sample(run, 24)))
    assert not result.ok
    text = "\n".join(result.failures)
    # It slides along the facet it entered by (never strictly inside P12) and leaves at a corner.
    assert "corner" in text and "differ from the discrete path P11 P12 P22" in text
    # The same field with the default dwell is fine: the dwell is what makes the turn safe.
    fixed = simulate_paths(grid, [("a", TURN, 1.0)], ControllerOptions(FieldKind.CONSTANT))
    assert check_run(*checker_input(fixed, sample(fixed, 24))).ok


def _good_run() -> tuple[dict[str, object], dict[str, list[float]]]:
    grid = Grid(3, 3, 1.5, 0.7)
    path = ((1, 1), (1, 2), (2, 2), (2, 2), (2, 1), (2, 2))
    run = simulate_paths(grid, [("a", path, 2.0)])
    data, columns = checker_input(run, sample(run, 20))
    assert check_run(data, columns).ok
    return data, columns


def test_a_sample_moved_into_a_third_cell_is_rejected() -> None:
    data, columns = _good_run()
    n = len(columns["t"]) // 3
    columns["a_x"][n] = 2.5 * 1.5  # the middle of column 3, a cell the path never visits
    columns["a_y"][n] = 2.5 * 0.7
    result = check_run(data, columns)
    assert not result.ok
    assert any("third cell" in f or "differ" in f for f in result.failures)


def test_speed_above_vm_is_rejected() -> None:
    data, columns = _good_run()
    fast = {k: ([1.5 * u for u in v] if k in ("a_ux", "a_uy") else v) for k, v in columns.items()}
    assert any("|u|" in f for f in check_run(data, fast).failures)
    # Same positions in half the time: the displacement check catches it without the u columns.
    hurried = {k: ([t / 2 for t in v] if k == "t" else v) for k, v in columns.items()}
    assert any("faster than Vm" in f for f in check_run(data, hurried).failures)


def test_crossing_outside_its_period_is_rejected() -> None:
    data, columns = _good_run()
    schedule = dict(data["schedule"])  # type: ignore[call-overload]
    schedule["exit_time"] = 0.5 * schedule["exit_time"]
    data = {**data, "schedule": schedule}
    assert any("outside" in f for f in check_run(data, columns).failures)


def test_capture_in_continuous_time() -> None:
    grid = Grid(1, 3)
    run = simulate_paths(grid, [("a", ((1, 1), (1, 2)), 1.0), ("d1", ((1, 3), (1, 2)), 1.0)])
    data, columns = checker_input(run, sample(run, 12))
    assert any("capture" in f for f in check_run(data, columns).failures)
    # Recorded as captured at step 1 (the discrete run ends there): expected, so accepted.
    assert check_run({**data, "captured_at_step": 1}, columns).ok


def test_unsynchronized_exits_meet_in_mixed_positions() -> None:
    # Discretely fine (a: P12 -> P13, d: P11 -> P12); in continuous time the defender, exiting
    # at full speed, enters P12 while the attacker, starting far from its exit, is still there.
    grid = Grid(1, 3)
    paths = [("a", ((1, 2), (1, 3)), 1.0), ("d1", ((1, 1), (1, 2)), 1.0)]
    starts = [(1.05, 0.5), (0.95, 0.5)]
    late = simulate_paths(grid, paths, ControllerOptions(synchronized=False), starts)
    result = check_run(*checker_input(late, sample(late, 40)))
    assert any("capture" in f for f in result.failures)
    together = simulate_paths(grid, paths, ControllerOptions(), starts)
    assert check_run(*checker_input(together, sample(together, 40))).ok


def test_swap_capture_is_caught_at_the_shared_crossing() -> None:
    grid = Grid(1, 2)
    run = simulate_paths(grid, [("a", ((1, 1), (1, 2)), 1.0), ("d1", ((1, 2), (1, 1)), 1.0)])
    data, columns = checker_input(run, sample(run, 12), capture="swap")
    assert any("swap" in f for f in check_run(data, columns).failures)
    same_cell, cols2 = checker_input(run, sample(run, 12))
    assert check_run(same_cell, cols2).ok
