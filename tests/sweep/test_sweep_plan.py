"""The sweep file: axes, ranges and key paths, checked before any point is solved; the points
of a spec with a define, against the explicit solver."""

from __future__ import annotations

from pathlib import Path

import pytest
import sweep_files
from sweep_files import GRID, SPEC, write

from mtdra.cli import main
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import InitMode
from mtdra.sweep.engines import Serial
from mtdra.sweep.plan import load_sweep, points
from mtdra.sweep.run import run_sweep
from mtdra.verify.explicit_solver import explicit_solve


@pytest.mark.parametrize(("axes", "named"), [
    ("  rules.capture: [same_cell, swop]", "rules.capture: 'swop' is not one of"),
    ("  rules.capture: []", "axes.rules.capture: an axis needs at least one value"),
    ("  optimal_rules.beta: {from: 2, to: 1, count: 3}", "axes.optimal_rules.beta.to:"),
    ("  optimal_rules.beta: {from: 1, to: 2, count: 0}", "axes.optimal_rules.beta.count:"),
    ("  optimal_rules.beta: {from: 1, to: 2}", "axes.optimal_rules.beta: a range needs one"),
    ("  optimal_rules.beta: {from: 1, to: 2, steps: 1}", "axes.optimal_rules.beta.steps:"),
    ("  optimal_rules.beta: 3", "axes.optimal_rules.beta: expected a list"),
    ("  defenders[2].start: [P11]", "axes.defenders[2].start: defenders has 1 item(s)"),
    ("  grid..rows: [3]", "axes.grid..rows: not a key path"),
    ("  colour: [red]", "axes.colour: the base scenario has no key colour"),
    ("  options.speed: [1]", "axes.options.speed: not a solver option"),
    ("  options.semantics: [mealy, sloppy]", "unknown semantics 'sloppy'"),
    ("  grid.rows: [4, 0]", "grid.rows: must be at least 1"),
])
def test_a_malformed_axis_exits_2_naming_it_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], axes: str, named: str) -> None:
    path = write(tmp_path, f"base: small.yaml\naxes:\n{axes}\n")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--serial"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}: error: ")
    assert named in err
    assert not out.exists()


def test_zipped_axes_must_have_one_length(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "base: small.yaml\nmode: zip\naxes:\n  grid.rows: [3, 4]\n"
                           "  grid.cols: [3, 4, 5]\n")
    assert main(["sweep", str(path), "-o", str(tmp_path / "out")]) == 2
    assert "axes: zip needs axes of one length (grid.rows has 2, grid.cols has 3)" in (
        capsys.readouterr().err)


@pytest.mark.parametrize("cols", [[4], [4, 4]])
def test_zipped_axes_have_one_length_once_the_free_cells_are_counted(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], cols: list[int]) -> None:
    # The 4 x 4 base has 16 free cells.
    path = write(tmp_path, "base: small.yaml\nmode: zip\naxes:\n"
                           f"  defenders[0].start: all_free_cells\n  grid.cols: {cols}\n")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out)]) == 2
    assert f"{path}: error: axes: zip needs axes of one length (defenders[0].start has 16, " \
           f"grid.cols has {len(cols)})" in capsys.readouterr().err
    assert not out.exists()


def test_zipped_free_cells_go_with_an_axis_of_as_many_values(tmp_path: Path) -> None:
    path = write(tmp_path, "base: small.yaml\nmode: zip\naxes:\n"
                           "  defenders[0].start: all_free_cells\n"
                           "  rules.defender_may_stay: " + str([True, False] * 8) + "\n")
    built = points(load_sweep(str(path)))
    assert len(built) == 16
    assert [dict(p.params)["rules.defender_may_stay"] for p in built[:3]] == [True, False, True]


@pytest.mark.parametrize(("body", "named"), [
    ("axes:\n  optimal_rules.alpha: [1, 2]\n  optimal_rules: [{enabled: true}]\n",
     "axes.optimal_rules: overlaps axes.optimal_rules.alpha"),
    ("axes:\n  grid.rows: [3, 4]\nset: {grid.rows: 5}\n", "set.grid.rows: overlaps axes.grid.rows"),
    ("axes:\n  defenders[0]: [{start: P11}]\nset:\n  defenders[0].start: P12\n",
     "set.defenders[0].start: overlaps axes.defenders[0]"),
])
def test_a_key_path_given_twice_exits_2_naming_both(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str, named: str) -> None:
    path = write(tmp_path, "base: small.yaml\n" + body)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--serial"]) == 2
    assert f"{path}: error: {named}" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(("body", "where", "named"), [
    ("axes:\n  grid.rows: [3, 4]\n  grid.rows: [5]\n", "4:3", "axes.grid.rows: given twice"),
    ("axes:\n  grid.rows: [3]\nset: {rules.capture: swap, rules.capture: same_cell}\n",
     "4:28", "set.rules.capture: given twice"),
])
def test_a_key_given_twice_exits_2_at_the_second(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str, where: str,
        named: str) -> None:
    path = write(tmp_path, "base: small.yaml\n" + body)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--serial"]) == 2
    assert f"{path}:{where}: error: {named}" in capsys.readouterr().err
    assert not out.exists()


def test_paths_that_share_only_a_parent_do_not_overlap(tmp_path: Path) -> None:
    sweep = load_sweep(str(write(tmp_path, "base: small.yaml\naxes:\n  grid.rows: [3, 4]\n"
                                           "  grid.cols: [4]\nset: {grid.rowsx: 1}\n")))
    assert [a.path for a in sweep.axes] == ["grid.rows", "grid.cols"]


def test_ranges_product_and_zip(tmp_path: Path) -> None:
    sweep = load_sweep(str(write(tmp_path, (
        "base: small.yaml\naxes:\n  optimal_rules.beta: {from: 0.1, to: 0.5, count: 5}\n"
        "  grid.cols: {from: 3, to: 7, step: 2}\nset: {optimal_rules.enabled: true}\n"))))
    assert [a.values for a in sweep.axes] == [(0.1, 0.2, 0.3, 0.4, 0.5), (3, 5, 7)]
    built = points(sweep)
    assert len(built) == 15
    assert built[4].params == (("optimal_rules.beta", 0.2), ("grid.cols", 5))
    zipped = load_sweep(str(write(tmp_path, (
        "base: small.yaml\nmode: zip\naxes:\n  grid.rows: [4, 5]\n  grid.cols: [5, 4]\n"))))
    assert [p.params for p in points(zipped)] == [
        (("grid.rows", 4), ("grid.cols", 5)), (("grid.rows", 5), ("grid.cols", 4))]


def test_all_free_cells_lists_the_grid_without_its_obstacles(tmp_path: Path) -> None:
    base = sweep_files.SCENARIO + "obstacles: [P22, P32]\n"
    sweep = load_sweep(str(write(tmp_path, "base: small.yaml\naxes:\n"
                                           "  defenders[0].start: all_free_cells\n", base)))
    starts = [dict(p.params)["defenders[0].start"] for p in points(sweep)]
    assert len(starts) == 14
    assert [2, 2] not in starts and [3, 2] not in starts
    assert starts[0] == [1, 1]


def test_every_point_of_the_grid_differs(tmp_path: Path) -> None:
    built = points(load_sweep(str(write(tmp_path, GRID))))
    assert len(built) == 12
    assert len({p.spec_text for p in built}) == 12


@pytest.mark.parametrize("solve", ["complete", "early"])
def test_defines_of_a_spec_and_the_fraction_won_against_the_explicit_solver(
        tmp_path: Path, solve: str) -> None:
    sweep = load_sweep(str(write(
        tmp_path, f"base: t.gr1\naxes:\n  define.K: {{from: 0, to: 4, step: 1}}\n"
                  f"solve: {solve}\nverify: true\n", SPEC, "t.gr1")))
    out = tmp_path / "out"
    out.mkdir()
    built = points(sweep)
    report = run_sweep(sweep, built, out, Serial())
    assert [r["params"] for r in report.rows] == [{"define.K": k} for k in range(5)]
    for point, row in zip(built, report.rows, strict=True):
        reference = explicit_solve(parse_spec(point.spec_text))
        game = reference.game
        initial = range(len(game.env_valuations))
        won = [x for x in initial if any(game.state(x, y) in reference.winning
                                         for y, v in enumerate(game.sys_valuations)
                                         if v["s"] == 0)]
        realizable = reference.realizable(InitMode.FORALL_EXISTS)
        assert row["verdict"] == ("realizable" if realizable else "unrealizable")
        if solve == "complete" or realizable:
            assert row["won_initial"] == len(won) / len(initial)
        else:
            assert row["won_initial"] is None
        assert row["verified"] is (True if realizable else None)
    assert [r["won_initial"] for r in report.rows][:1] == [1.0]


def test_a_define_the_spec_lacks_is_named(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "base: t.gr1\naxes:\n  define.M: [1, 2]\n", SPEC, "t.gr1")
    assert main(["sweep", str(path), "-o", str(tmp_path / "out")]) == 2
    assert "axes.define.M: the base spec has no define M" in capsys.readouterr().err


def test_a_define_value_that_breaks_the_spec_exits_2_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # K bounds a declaration: 0..K - 1 is empty for K = 0.
    spec = "define K := 2\nenv e : 0..K - 1\nsys s : bool\nguarantee G F s\n"
    path = write(tmp_path, "base: t.gr1\naxes:\n  define.K: [2, 0]\n", spec, "t.gr1")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}: error: point 1 (define.K = 0): the spec does not check: ")
    assert not out.exists()


INIT_SPEC = """\
env e : 0..3
sys s : 0..3
define K := 1
assume G (e' = e)
guarantee s <= 1
guarantee G (s' = s)
guarantee G F (s = e & e >= K)
"""


def test_the_fraction_won_under_every_init_mode_against_the_explicit_solver(
        tmp_path: Path) -> None:
    modes = [m.value for m in InitMode]
    sweep = load_sweep(str(write(
        tmp_path, f"base: t.gr1\naxes:\n  options.init: [{', '.join(modes)}]\n"
                  "solve: complete\n", INIT_SPEC, "t.gr1")))
    out = tmp_path / "out"
    out.mkdir()
    built = points(sweep)
    report = run_sweep(sweep, built, out, Serial())
    reference = explicit_solve(parse_spec(built[0].spec_text))
    game = reference.game
    xs = range(len(game.env_valuations))
    ys = range(len(game.sys_valuations))

    def allowed(y: int) -> bool:
        return int(game.sys_valuations[y]["s"]) <= 1

    def wins(x: int, y: int) -> bool:
        return game.state(x, y) in reference.winning

    expected = {
        "forall-exists": sum(any(allowed(y) and wins(x, y) for y in ys) for x in xs) / len(xs),
        "forall-forall": sum(all(wins(x, y) for y in ys if allowed(y)) for x in xs) / len(xs),
        "exists-forall": sum(all(wins(x, y) for x in xs) for y in ys if allowed(y))
        / sum(allowed(y) for y in ys),
        "exists-exists": sum(wins(x, y) for x in xs for y in ys if allowed(y))
        / sum(allowed(y) for x in xs for y in ys),
    }
    assert {row["params"]["options.init"]: row["won_initial"] for row in report.rows} == (
        expected)
    assert expected == {"forall-exists": 0.25, "forall-forall": 0.0, "exists-forall": 0.0,
                        "exists-exists": 0.125}


@pytest.mark.parametrize(("option", "value"), [
    ("--time-limit", "nan"), ("--time-limit", "inf"), ("--time-limit", "0"),
    ("--time-limit", "-1"), ("--memory-limit", "0")])
def test_a_limit_that_is_not_a_positive_number_exits_2_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], option: str, value: str) -> None:
    path = write(tmp_path, GRID)
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--serial", option, value]) == 2
    assert f"error: {option} must be" in capsys.readouterr().err
    assert not out.exists()


def test_a_point_that_does_not_build_is_named_by_all_its_values(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "base: small.yaml\naxes:\n  grid.rows: [4, 3]\n"
                           "  rules.capture: [swap]\n")
    assert main(["sweep", str(path), "-o", str(tmp_path / "out"), "--serial"]) == 2
    assert capsys.readouterr().err.startswith(
        f"{path}: error: point 1 (grid.rows = 3, rules.capture = 'swap'): defenders[0].start:")
