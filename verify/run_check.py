"""Independent check of a simulated run (``run.json`` + ``trajectory.csv``), from samples only.

It does not import ``mtdra.hybrid``: it reads the grid, the discrete paths and the schedule's
promises from ``run.json`` and judges the sampled continuous states on its own. Per vehicle:

1. every sample lies in the grid, off the obstacles, and farther than ``corner_tol`` from every
   cell corner; so does every crossing point (interpolated between samples);
2. the cells the trajectory is strictly inside, repeats collapsed, equal the discrete path with
   its stays collapsed; consecutive cells are edge-adjacent (no third cell on the way);
3. every visit reaches depth ``min_depth`` into its cell (no sliding along a facet, no
   zero-length visit), the last one included;
4. ``|u| ≤ Vm`` at every sample, and the displacement between samples is at most ``Vm·Δt``;
5. the crossing of the discrete move of step k happens in ``[kτ, kτ + Tx]``.

Across vehicles (at each sample, a vehicle's cell is the last cell it was strictly inside):
no capture under the scenario's rule (same cell; swap = also exchanging cells across one edge;
adjacent = also neighbouring cells). If the discrete run ends in a capture at step k, a capture
from the crossings into step k on is expected and allowed.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

Cell = tuple[int, int]
Point = tuple[float, float]


@dataclass(frozen=True)
class RunCheck:
    """``failures`` is empty when the run passes; ``crossings`` counts the crossings found."""

    failures: tuple[str, ...]
    samples: int
    crossings: int
    min_corner_distance: float
    min_visit_depth: float

    @property
    def ok(self) -> bool:
        return not self.failures

    def report(self) -> str:
        head = (f"run check: {'ok' if self.ok else 'FAILED'} ({self.samples} samples, "
                f"{self.crossings} crossings, min corner distance "
                f"{self.min_corner_distance:.4g}, min visit depth {self.min_visit_depth:.4g})")
        return "\n".join([head, *(f"  {f}" for f in self.failures)])


@dataclass(frozen=True)
class _Geometry:
    rows: int
    cols: int
    w: float
    h: float
    obstacles: frozenset[Cell]
    eps: float

    def locate(self, p: Point) -> Cell | None:
        """The cell ``p`` is strictly inside, or None on a grid line or outside."""
        gx, gy = p[0] / self.w, p[1] / self.h
        if not (0 < gx < self.cols and 0 < gy < self.rows):
            return None
        near_x = abs(gx - round(gx)) * self.w <= self.eps
        near_y = abs(gy - round(gy)) * self.h <= self.eps
        if near_x or near_y:
            return None
        return (math.floor(gy) + 1, math.floor(gx) + 1)

    def outside(self, p: Point) -> bool:
        return not (-self.eps <= p[0] <= self.cols * self.w + self.eps
                    and -self.eps <= p[1] <= self.rows * self.h + self.eps)

    def corner_distance(self, p: Point) -> float:
        cx = min(max(round(p[0] / self.w), 0), self.cols) * self.w
        cy = min(max(round(p[1] / self.h), 0), self.rows) * self.h
        return math.hypot(p[0] - cx, p[1] - cy)

    def depth(self, p: Point, cell: Cell) -> float:
        i, j = cell
        return min(p[0] - (j - 1) * self.w, j * self.w - p[0],
                   p[1] - (i - 1) * self.h, i * self.h - p[1])


def _collapse(cells: Sequence[Cell]) -> list[Cell]:
    out: list[Cell] = []
    for c in cells:
        if not out or out[-1] != c:
            out.append(c)
    return out


def _adjacent(a: Cell, b: Cell) -> bool:
    return abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1


def _label(c: Cell) -> str:
    return f"P{c[0]}{c[1]}" if c[0] < 10 and c[1] < 10 else f"[{c[0]}, {c[1]}]"


def check_run(run: Mapping[str, Any], columns: Mapping[str, Sequence[float]], *,
              corner_tol: float | None = None, min_depth: float | None = None) -> RunCheck:
    """Check one run. ``columns`` maps CSV column names (``t``, ``{v}_x``, ``{v}_y``,
    ``{v}_ux``, ``{v}_uy`` per vehicle v) to values. Tolerances default to 2 % (corner) and
    5 % (depth) of the smaller cell side. Malformed input raises ValueError or KeyError."""
    sc = run["scenario"]
    w, h = float(sc["cell_width"]), float(sc["cell_height"])
    scale = min(w, h)
    geo = _Geometry(int(sc["rows"]), int(sc["cols"]), w, h,
                    frozenset((int(c[0]), int(c[1])) for c in sc["obstacles"]), 1e-9 * scale)
    corner_tol = 0.02 * scale if corner_tol is None else corner_tol
    min_depth = 0.05 * scale if min_depth is None else min_depth
    period = float(run["schedule"]["period"])
    exit_time = float(run["schedule"]["exit_time"])
    slack = 1e-7 * period
    times = [float(t) for t in columns["t"]]
    failures: list[str] = []
    if any(b <= a for a, b in itertools.pairwise(times)):
        failures.append("sample times are not strictly increasing")
    carried: dict[str, list[Cell | None]] = {}
    stats = {"corner": math.inf, "depth": math.inf, "crossings": 0}
    for vehicle in run["vehicles"]:
        name = str(vehicle["name"])
        vm = float(vehicle["vmax"])
        path = [(int(c[0]), int(c[1])) for c in vehicle["path"]]
        points = list(zip(map(float, columns[f"{name}_x"]), map(float, columns[f"{name}_y"]),
                          strict=True))
        controls = list(zip(map(float, columns[f"{name}_ux"]),
                            map(float, columns[f"{name}_uy"]), strict=True))
        problems, cells, crossings = _check_vehicle(name, vm, path, times, points, controls, geo,
                                                    corner_tol, min_depth, stats)
        failures += problems
        # Crossing times against the schedule: move k crosses in [kτ, kτ + Tx].
        moves = [(k, path[k], path[k + 1]) for k in range(len(path) - 1) if path[k] != path[k + 1]]
        found = [(c[1], c[2]) for c in crossings]
        if found != [(m[1], m[2]) for m in moves]:
            seen = " ".join(_label(c) for c in _collapse(cells_of(cells)))
            wanted = " ".join(_label(c) for c in _collapse(path))
            failures.append(f"{name}: visited cells {seen} differ from the discrete path {wanted}")
        else:
            for (k, a, b), (t_c, _, _) in zip(moves, crossings, strict=True):
                if not (k * period - slack <= t_c <= k * period + exit_time + slack):
                    failures.append(f"{name}: step {k} crossing {_label(a)} -> {_label(b)} at "
                                    f"t = {t_c:.6g}, outside [{k * period:.6g}, "
                                    f"{k * period + exit_time:.6g}]")
        carried[name] = cells
    failures += _check_capture(run, times, carried, geo, period, exit_time, slack)
    return RunCheck(tuple(failures), len(times), int(stats["crossings"]), float(stats["corner"]),
                    float(stats["depth"]))


def cells_of(cells: Sequence[Cell | None]) -> list[Cell]:
    return [c for c in cells if c is not None]


def _check_vehicle(name: str, vm: float, path: Sequence[Cell], times: Sequence[float],
                   points: Sequence[Point], controls: Sequence[Point], geo: _Geometry,
                   corner_tol: float, min_depth: float, stats: dict[str, float],
                   ) -> tuple[list[str], list[Cell | None], list[tuple[float, Cell, Cell]]]:
    problems: list[str] = []
    carried: list[Cell | None] = []
    crossings: list[tuple[float, Cell, Cell]] = []
    current: Cell | None = None
    last_inside: int | None = None
    visit_depth = 0.0
    for n, (t, p) in enumerate(zip(times, points, strict=True)):
        if geo.outside(p):
            problems.append(f"{name}: t = {t:.6g}: {p} is outside the grid")
            carried.append(current)
            continue
        dist = geo.corner_distance(p)
        stats["corner"] = min(stats["corner"], dist)
        if dist < corner_tol:
            problems.append(f"{name}: t = {t:.6g}: {p} is {dist:.3g} from a cell corner")
        cell = geo.locate(p)
        if cell is not None:
            if cell in geo.obstacles:
                problems.append(f"{name}: t = {t:.6g}: inside the obstacle {_label(cell)}")
            if current is None:
                if cell != path[0]:
                    problems.append(f"{name}: starts in {_label(cell)}, not {_label(path[0])}")
            elif cell != current:
                if not _adjacent(current, cell):
                    problems.append(f"{name}: t = {t:.6g}: jumps from {_label(current)} to "
                                    f"{_label(cell)} (a third cell or a corner)")
                assert last_inside is not None
                t_c, q = _crossing(times, points, last_inside, n, current, cell, geo)
                stats["crossings"] += 1
                qd = geo.corner_distance(q)
                stats["corner"] = min(stats["corner"], qd)
                if qd < corner_tol:
                    problems.append(f"{name}: crossing {_label(current)} -> {_label(cell)} at "
                                    f"{q} is {qd:.3g} from a cell corner")
                crossings.append((t_c, current, cell))
                problems += _visit_depth(name, current, visit_depth, min_depth, stats)
                visit_depth = 0.0
            current = cell
            last_inside = n
            visit_depth = max(visit_depth, geo.depth(p, cell))
        carried.append(current)
        u = controls[n]
        if math.hypot(*u) > vm * (1 + 1e-9):
            problems.append(f"{name}: t = {t:.6g}: |u| = {math.hypot(*u):.9g} > Vm = {vm}")
        if n > 0:
            step = math.dist(points[n - 1], p)
            if step > vm * (t - times[n - 1]) * (1 + 1e-9) + geo.eps:
                problems.append(f"{name}: t = {t:.6g}: moved {step:.9g} in "
                                f"{t - times[n - 1]:.6g}, faster than Vm = {vm}")
    if current is None:
        problems.append(f"{name}: the trajectory is never strictly inside a cell")
    else:
        problems += _visit_depth(name, current, visit_depth, min_depth, stats)
        if current != path[-1]:
            problems.append(f"{name}: ends in {_label(current)}, not {_label(path[-1])}")
    # One line per kind of failure and vehicle is enough to read a report.
    seen: set[str] = set()
    short = []
    for p_text in problems:
        key = p_text.split(":")[0] + p_text.split(":")[-1][:12]
        if key not in seen:
            seen.add(key)
            short.append(p_text)
    return short[:20], carried, crossings


def _visit_depth(name: str, cell: Cell, depth: float, min_depth: float,
                 stats: dict[str, float]) -> list[str]:
    stats["depth"] = min(stats["depth"], depth)
    if depth < min_depth:
        return [f"{name}: the visit of {_label(cell)} reaches depth {depth:.3g} < {min_depth:.3g}"]
    return []


def _crossing(times: Sequence[float], points: Sequence[Point], before: int, after: int,
              source: Cell, target: Cell, geo: _Geometry) -> tuple[float, Point]:
    """Where the straight line between the last sample in ``source`` and the first in
    ``target`` meets their shared facet (the facet's own sample when there is one)."""
    axis = 0 if source[0] == target[0] else 1
    line = (max(source[1], target[1]) - 1) * geo.w if axis == 0 else \
        (max(source[0], target[0]) - 1) * geo.h
    for n in range(before + 1, after):
        if abs(points[n][axis] - line) <= geo.eps:
            return times[n], points[n]
    p, q = points[before], points[after]
    if q[axis] == p[axis]:
        return times[after], q
    s = min(max((line - p[axis]) / (q[axis] - p[axis]), 0.0), 1.0)
    point = (p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]))
    return times[before] + s * (times[after] - times[before]), point


def _check_capture(run: Mapping[str, Any], times: Sequence[float],
                   carried: Mapping[str, Sequence[Cell | None]], geo: _Geometry, period: float,
                   exit_time: float, slack: float) -> list[str]:
    sc = run["scenario"]
    rule = str(sc.get("capture", "same_cell"))
    eight = int(sc.get("neighbourhood", 4)) == 8
    roles = {str(v["name"]): str(v["role"]) for v in run["vehicles"]}
    attackers = [n for n, r in roles.items() if r == "attacker"]
    defenders = [n for n, r in roles.items() if r == "defender"]
    step = run.get("captured_at_step")
    allowed_from = math.inf if step is None else (int(step) - 1) * period + exit_time - slack
    for a in attackers:
        for d in defenders:
            for n, t in enumerate(times):
                ca, cd = carried[a][n], carried[d][n]
                if ca is None or cd is None or t >= allowed_from:
                    continue
                caught = ca == cd
                if rule == "adjacent":
                    di, dj = abs(ca[0] - cd[0]), abs(ca[1] - cd[1])
                    caught = caught or (di + dj == 1) or (eight and max(di, dj) == 1)
                if rule == "swap" and n > 0:
                    pa, pd = carried[a][n - 1], carried[d][n - 1]
                    caught = caught or (ca == pd and cd == pa and ca != pa)
                if caught:
                    return [f"capture ({rule}) in continuous time at t = {t:.6g}: {a} in "
                            f"{_label(ca)}, {d} in {_label(cd)}"]
    return []


def read_columns(path: Path) -> dict[str, list[float]]:
    """A CSV file with a header row, every other cell a number."""
    with path.open(encoding="utf-8", newline="") as stream:
        rows = list(csv.reader(stream))
    if not rows:
        raise ValueError(f"{path}: empty CSV")
    header, body = rows[0], rows[1:]
    return {name: [float(r[k]) for r in body] for k, name in enumerate(header)}


def check_run_dir(directory: Path, **tolerances: float) -> RunCheck:
    """Check ``directory/run.json`` with ``directory/trajectory.csv``."""
    run = json.loads((directory / "run.json").read_text(encoding="utf-8"))
    columns = read_columns(directory / str(run.get("samples", {}).get("file", "trajectory.csv")))
    return check_run(run, columns, **tolerances)
