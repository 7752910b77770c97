"""Multi-affine controllers: vertex conditions, closed forms against the bilinear field's own
flow, the synchronized schedule, and input errors."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples
from scipy.integrate import solve_ivp

from mtdra.cli import main
from mtdra.errors import InputError
from mtdra.hybrid import (
    ControllerOptions,
    Facet,
    FieldKind,
    Grid,
    plan_schedule,
    simulate_paths,
    simulate_vehicle,
)
from mtdra.hybrid.fields import (
    constant_field,
    exit_violations,
    funnel_field,
    hold_field,
    hold_violations,
    target_field,
)
from mtdra.hybrid.geometry import Rect

RECT = Rect(0.0, 0.0, 2.0, 0.5)


@pytest.mark.parametrize("facet", list(Facet))
def test_vertex_conditions(facet: Facet) -> None:
    assert hold_violations(hold_field(RECT, 1.5), 1.5) == []
    assert exit_violations(funnel_field(RECT, facet, 1.5, math.radians(30)), facet, 1.5) == []
    dx, dy = facet.value
    behind = Rect(RECT.x0 + 2 * dx, RECT.y0 + 0.5 * dy, RECT.x1 + 2 * dx, RECT.y1 + 0.5 * dy)
    assert exit_violations(target_field(RECT, facet, behind, 1.5), facet, 1.5) == []
    # The constant field meets E1 only with equality on the side facets: not strict.
    problems = exit_violations(constant_field(RECT, facet, 1.5), facet, 1.5)
    assert problems and all(p.startswith("E1") for p in problems)


def test_hold_field_exits_are_refused_as_exits() -> None:
    assert any(p.startswith("E2") for p in exit_violations(hold_field(RECT, 1.0), Facet.EAST, 1.0))


def _bilinear_flow(field_kind: str, start: tuple[float, float], t_end: float,
                   rect: Rect, vm: float, theta: float) -> tuple[float, float]:
    field = funnel_field(rect, Facet.EAST, vm, theta) if field_kind == "funnel" \
        else hold_field(rect, vm)
    solution = solve_ivp(lambda _t, q: list(field((q[0], q[1]))), (0.0, t_end), list(start),
                         rtol=1e-12, atol=1e-14)
    return float(solution.y[0, -1]), float(solution.y[1, -1])


@settings(max_examples=examples(40), deadline=None)
@given(st.floats(0.3, 4.0), st.floats(0.3, 4.0), st.floats(0.2, 5.0), st.floats(10.0, 80.0),
       st.floats(0.05, 0.95), st.floats(0.05, 0.95), st.booleans())
def test_funnel_exit_time_and_lateral_position_match_closed_forms(
        w: float, h: float, vm: float, theta_deg: float, xi: float, eta: float,
        synchronized: bool) -> None:
    theta = math.radians(theta_deg)
    grid = Grid(1, 2, w, h)
    start = (xi * w, eta * h)
    options = ControllerOptions(FieldKind.FUNNEL, theta, synchronized)
    schedule = plan_schedule(grid, [vm], options)
    run = simulate_vehicle(grid, "a", [(1, 1), (1, 2)], vm, options, schedule, start)
    (crossing,) = run.crossings
    lateral0 = start[1] - h / 2
    # Lateral offset at the exit: ℓ0 exp(-2 tan θ (1 - ξ0) L / W), with either schedule (the
    # synchronized one only rescales time along the same path).
    lateral = lateral0 * math.exp(-2 * math.tan(theta) * (1 - xi) * w / h)
    assert crossing.point == (pytest.approx(w, abs=1e-12), pytest.approx(h / 2 + lateral,
                                                                        abs=1e-9))
    if synchronized:
        assert crossing.time == pytest.approx(schedule.exit_time, abs=1e-9)
    else:
        assert crossing.time == pytest.approx((1 - xi) * w / (vm * math.cos(theta)), abs=1e-9)
    assert schedule.exit_time == pytest.approx(max(w, h) / (vm * math.cos(theta)), abs=1e-9)
    # The closed form is the flow of the bilinear interpolation itself (integrated here).
    if not synchronized:
        x, y = _bilinear_flow("funnel", start, crossing.time, grid.rect((1, 1)), vm, theta)
        assert (x, y) == (pytest.approx(w, abs=1e-9), pytest.approx(h / 2 + lateral, abs=1e-9))


@settings(max_examples=examples(20), deadline=None)
@given(st.floats(0.3, 4.0), st.floats(0.3, 4.0), st.floats(0.2, 5.0), st.floats(0.05, 0.95),
       st.floats(0.05, 0.95), st.floats(0.1, 3.0))
def test_hold_closed_form_is_the_bilinear_flow(w: float, h: float, vm: float, xi: float,
                                                eta: float, t: float) -> None:
    grid = Grid(1, 1, w, h)
    start = (xi * w, eta * h)
    options = ControllerOptions()
    run = simulate_vehicle(grid, "a", [(1, 1), (1, 1)], vm, options,
                           plan_schedule(grid, [vm], options), start)
    t = min(t, run.segments[0].t1)
    position, control = run.state(t)
    expected = _bilinear_flow("hold", start, t, grid.rect((1, 1)), vm, 0.1)
    assert position == (pytest.approx(expected[0], abs=1e-9), pytest.approx(expected[1], abs=1e-9))
    assert math.hypot(*control) <= vm * (1 + 1e-12)


def test_synchronized_vehicles_cross_together_and_respect_vm() -> None:
    grid = Grid(3, 4, 1.3, 0.6)
    paths = [("a", [(1, 1), (1, 2), (2, 2), (2, 2), (2, 1)], 1.0),
             ("d1", [(3, 4), (2, 4), (2, 3), (1, 3), (1, 4)], 1.0)]
    run = simulate_paths(grid, paths, ControllerOptions(FieldKind.TARGET))
    tau, tx = run.schedule.period, run.schedule.exit_time
    for vehicle in run.vehicles:
        for c in vehicle.crossings:
            assert c.time == pytest.approx(c.step * tau + tx, abs=1e-7)
        for seg in vehicle.segments:
            for s in range(11):
                _, u = seg.state(seg.t0 + (seg.t1 - seg.t0) * s / 10)
                assert math.hypot(*u) <= vehicle.vmax * (1 + 1e-9)


@pytest.mark.parametrize("path,message", [
    ([(1, 1), (2, 2)], "not a move to an edge-adjacent cell"),
    ([(1, 1), (1, 3)], "not a move to an edge-adjacent cell"),
    ([(1, 1), (0, 1)], "outside"),
    ([(4, 1)], "outside"),
    ([], "empty"),
])
def test_bad_paths_are_input_errors(path: list[tuple[int, int]], message: str) -> None:
    with pytest.raises(InputError, match=message):
        simulate_paths(Grid(3, 3), [("a", path, 1.0)])


@pytest.mark.parametrize("vm", [0.0, -1.0, math.inf, math.nan])
def test_bad_speeds_are_input_errors(vm: float) -> None:
    with pytest.raises(InputError, match="speed"):
        simulate_paths(Grid(2, 2), [("a", [(1, 1), (1, 2)], vm)])


@pytest.mark.parametrize("rows,cols,w,h", [(2, 2, 0.0, 1.0), (2, 2, 1.0, -2.0),
                                           (2, 2, math.inf, 1.0), (0, 2, 1.0, 1.0)])
def test_degenerate_grids_are_input_errors(rows: int, cols: int, w: float, h: float) -> None:
    with pytest.raises(InputError):
        Grid(rows, cols, w, h)


def test_starting_on_a_facet_is_an_input_error() -> None:
    grid = Grid(1, 2)
    options = ControllerOptions()
    with pytest.raises(InputError, match="strictly inside"):
        simulate_vehicle(grid, "a", [(1, 1), (1, 2)], 1.0, options,
                         plan_schedule(grid, [1.0], options), (1.0, 0.5))


def test_obstacles_are_refused() -> None:
    with pytest.raises(InputError, match="obstacle"):
        simulate_paths(Grid(2, 2, obstacles=frozenset({(1, 2)})), [("a", [(1, 1), (1, 2)], 1.0)])


def _scenario(tmp_path: object, vmax: str = "1.0", width: str = "1.0") -> str:
    from pathlib import Path

    path = Path(str(tmp_path)) / "s.yaml"
    path.write_text(f"name: tiny\ngrid: {{rows: 2, cols: 3, cell_width: {width}}}\n"
                    "targets: [P13]\nattacker: {start: P11}\ndefenders: [{start: P23}]\n"
                    f"vmax: {vmax}\n", encoding="utf-8")
    return str(path)


@pytest.mark.parametrize("vmax,width", [("0", "1.0"), ("1.0", "0")])
def test_cli_zero_speed_or_degenerate_cells_exit_2(tmp_path: object, vmax: str, width: str,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", _scenario(tmp_path, vmax, width), "-o", str(tmp_path)]) == 2
    assert "must be positive" in capsys.readouterr().err


@pytest.mark.parametrize("defender,message", [
    ("sequence:P23,P11", "not a legal move"),
    ("sequence:P23,P93", "not a legal move"),
    ("sequence:P22,P23", "starts in P23"),
    ("teleport", "expected sequence"),
])
def test_cli_bad_defender_moves_exit_2(tmp_path: object, defender: str, message: str,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["simulate", _scenario(tmp_path), "--defender", defender, "--no-gif",
                 "-o", str(tmp_path)])
    assert code == 2
    assert message in capsys.readouterr().err
