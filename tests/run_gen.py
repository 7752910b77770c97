"""Hypothesis strategies for random grids and discrete paths, and the plain-data form of an
in-memory hybrid run that ``mtdra.verify.run_check.check_run`` reads (what run.json and
trajectory.csv hold, without files)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from hypothesis import strategies as st

from mtdra.hybrid import Grid, HybridRun, Samples
from mtdra.scenario.model import Cell

_MOVES = ((0, 0), (-1, 0), (1, 0), (0, -1), (0, 1))


@dataclass(frozen=True)
class PathCase:
    grid: Grid
    vmax: float
    path: tuple[Cell, ...]


@st.composite
def path_cases(draw: Any, max_len: int = 9) -> PathCase:
    """A grid with random (non-square) cells, a speed, and a random walk with stays, turns and
    reversals (every step chosen among the legal ones)."""
    rows = draw(st.integers(2, 4))
    cols = draw(st.integers(2, 4))
    width = draw(st.floats(0.2, 5.0))
    height = draw(st.floats(0.2, 5.0))
    vmax = draw(st.floats(0.1, 10.0))
    cell = (draw(st.integers(1, rows)), draw(st.integers(1, cols)))
    path = [cell]
    for _ in range(draw(st.integers(1, max_len - 1))):
        legal = [(cell[0] + di, cell[1] + dj) for di, dj in _MOVES
                 if 1 <= cell[0] + di <= rows and 1 <= cell[1] + dj <= cols]
        cell = legal[draw(st.integers(0, len(legal) - 1))]
        path.append(cell)
    return PathCase(Grid(rows, cols, width, height), vmax, tuple(path))


def checker_input(run: HybridRun, samples: Samples, *, capture: str = "same_cell",
                  captured_at_step: int | None = None
                  ) -> tuple[dict[str, Any], dict[str, list[float]]]:
    """(run.json-like data, CSV columns) for ``check_run``; vehicle 0 is the attacker."""
    grid = run.grid
    data = {
        "scenario": {"rows": grid.rows, "cols": grid.cols, "cell_width": grid.width,
                     "cell_height": grid.height, "obstacles": [list(c) for c in grid.obstacles],
                     "capture": capture, "neighbourhood": 4},
        "schedule": {"exit_time": run.schedule.exit_time, "period": run.schedule.period},
        "vehicles": [{"name": v.name, "role": "attacker" if k == 0 else "defender",
                      "vmax": v.vmax, "path": [list(c) for c in v.path]}
                     for k, v in enumerate(run.vehicles)],
        "captured_at_step": captured_at_step,
    }
    columns: dict[str, list[float]] = {"t": list(samples.times)}
    for v, name in enumerate(samples.names):
        columns[f"{name}_x"] = [p[0] for p in samples.positions[v]]
        columns[f"{name}_y"] = [p[1] for p in samples.positions[v]]
        columns[f"{name}_ux"] = [u[0] for u in samples.controls[v]]
        columns[f"{name}_uy"] = [u[1] for u in samples.controls[v]]
    return data, columns


def one_vehicle(case: PathCase) -> Sequence[tuple[str, Sequence[Cell], float]]:
    return [("a", case.path, case.vmax)]
