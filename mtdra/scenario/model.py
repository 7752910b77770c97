"""Grid scenarios: the YAML description of an MTDRA game, loaded and validated.

A scenario names the grid (rows, columns, cell size), the ordered targets, the attacker's start,
one or more defenders' starts, obstacle cells and the rules of the game. Cells are written as the
paper writes them (``P23`` = row 2, column 3, when both fit in one digit) or as ``[2, 3]``.
Every error names the key path (``targets[1]: P93 is outside the 6 x 8 grid``) and exits 2.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any, TypeVar

from mtdra.errors import InputError
from mtdra.readers import parse_yaml, short
from mtdra.spec.gr1spec import Semantics

Cell = tuple[int, int]


class Capture(Enum):
    SAME_CELL = "same_cell"
    SWAP = "swap"
    ADJACENT = "adjacent"


@dataclass(frozen=True, slots=True)
class Rules:
    defender_may_stay: bool = False
    attacker_may_stay: bool = False
    capture: Capture = Capture.SAME_CELL
    neighbourhood: int = 4


@dataclass(frozen=True, slots=True)
class OptimalRules:
    enabled: bool = False
    alpha: float = 1.0
    beta: float = 5.0


@dataclass(frozen=True, slots=True)
class Scenario:
    name: str
    rows: int
    cols: int
    targets: tuple[Cell, ...]
    attacker: Cell
    defenders: tuple[Cell, ...]
    obstacles: frozenset[Cell] = frozenset()
    rules: Rules = field(default_factory=Rules)
    optimal: OptimalRules = field(default_factory=OptimalRules)
    semantics: Semantics = Semantics.MEALY
    cell_width: float = 1.0
    cell_height: float = 1.0
    vmax: float = 1.0

    def cells(self) -> list[Cell]:
        """Free cells, row by row."""
        return [(i, j) for i in range(1, self.rows + 1) for j in range(1, self.cols + 1)
                if (i, j) not in self.obstacles]

    def inside(self, cell: Cell) -> bool:
        return 1 <= cell[0] <= self.rows and 1 <= cell[1] <= self.cols

    def neighbours(self, cell: Cell, *, stay: bool) -> list[Cell]:
        """Cells reachable in one move from ``cell`` (itself first when staying is allowed)."""
        i, j = cell
        if self.rules.neighbourhood == 4:
            steps = [(-1, 0), (1, 0), (0, -1), (0, 1)]
        else:
            steps = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]
        result = [cell] if stay else []
        for di, dj in steps:
            c = (i + di, j + dj)
            if self.inside(c) and c not in self.obstacles:
                result.append(c)
        return result


_TOP_KEYS = {"name", "grid", "targets", "attacker", "defenders", "obstacles", "rules",
             "optimal_rules", "semantics", "vmax"}
MAX_CELLS = 2**18
"""Cells a grid may have (262,144, a 512 x 512 grid), sixteen times the largest benchmark grid
(128 x 128); the generator lists every cell, and the game's size grows with the cells."""

_GRID_KEYS = {"rows", "cols", "cell_width", "cell_height"}
_RULE_KEYS = {"defender_may_stay", "attacker_may_stay", "capture", "neighbourhood"}
_OPT_KEYS = {"enabled", "alpha", "beta"}
_CELL_TEXT = re.compile(r"^P(\d)(\d)$")


def cell_label(cell: Cell) -> str:
    i, j = cell
    return f"P{i}{j}" if i < 10 and j < 10 else f"[{i}, {j}]"


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (YAML, safe loader only)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(f"cannot read {path}: {error}") from None
    return parse_scenario(text, str(path))


def parse_scenario(text: str, filename: str = "<scenario>") -> Scenario:
    data = parse_yaml(text, filename)
    return _Reader(filename).scenario(data)


_Choice = TypeVar("_Choice", bound=Enum)


class _Reader:
    def __init__(self, filename: str) -> None:
        self.filename = filename

    def fail(self, path: str, message: str) -> InputError:
        return InputError(f"{path}: {message}", filename=self.filename)

    def choice(self, value: Any, kind: type[_Choice], path: str) -> _Choice:
        """The member of the enum ``kind`` whose value is the text ``value``. (The enum's own
        lookup is not used on bad input: its message holds the value's full repr.)"""
        names = [member.value for member in kind]
        if not isinstance(value, str) or value not in names:
            raise self.fail(path, f"{short(value)} is not one of {', '.join(names)}")
        return kind(value)

    def mapping(self, value: Any, path: str, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(path, f"expected a mapping, found {_kind(value)}")
        for key in value:
            if key not in allowed:
                raise self.fail(f"{path}.{key}" if path else str(key),
                                "unknown key (allowed: " + ", ".join(sorted(allowed)) + ")")
        return value

    def integer(self, value: Any, path: str, lo: int = 1) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(path, f"expected an integer, found {_kind(value)}")
        if value < lo:
            raise self.fail(path, f"must be at least {lo}")
        return value

    def number(self, value: Any, path: str, positive: bool = True) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(path, f"expected a number, found {_kind(value)}")
        if positive and value <= 0:
            raise self.fail(path, "must be positive")
        return float(value)

    def boolean(self, value: Any, path: str) -> bool:
        if not isinstance(value, bool):
            raise self.fail(path, f"expected true or false, found {_kind(value)}")
        return value

    def cell(self, value: Any, path: str, rows: int, cols: int) -> Cell:
        cell: Cell
        if isinstance(value, str):
            match = _CELL_TEXT.match(value.strip())
            if not match:
                raise self.fail(path, f"{short(value)} is not a cell: write P23 (row 2, column 3) "
                                      "or [2, 3]")
            cell = (int(match.group(1)), int(match.group(2)))
        elif isinstance(value, list) and len(value) == 2 and all(
                isinstance(v, int) and not isinstance(v, bool) for v in value):
            cell = (value[0], value[1])
        else:
            raise self.fail(path, f"expected a cell such as P23 or [2, 3], found {_kind(value)}")
        if not (1 <= cell[0] <= rows and 1 <= cell[1] <= cols):
            raise self.fail(path, f"{cell_label(cell)} is outside the {rows} x {cols} grid")
        return cell

    def scenario(self, data: Any) -> Scenario:
        top = self.mapping(data, "", _TOP_KEYS)
        for key in ("grid", "targets", "attacker", "defenders"):
            if key not in top:
                raise self.fail(key, "missing")
        grid = self.mapping(top["grid"], "grid", _GRID_KEYS)
        for key in ("rows", "cols"):
            if key not in grid:
                raise self.fail(f"grid.{key}", "missing")
        rows = self.integer(grid["rows"], "grid.rows")
        cols = self.integer(grid["cols"], "grid.cols")
        if rows * cols > MAX_CELLS:
            raise self.fail("grid", f"{rows} x {cols} is {rows * cols:,} cells (at most "
                                    f"{MAX_CELLS:,}: the game's state space grows with the "
                                    "cells to the power of the vehicles)")
        width = self.number(grid.get("cell_width", 1.0), "grid.cell_width")
        height = self.number(grid.get("cell_height", 1.0), "grid.cell_height")
        name = top.get("name", "scenario")
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise self.fail("name", "expected a name of letters, digits and underscores")

        obstacles_raw = top.get("obstacles", []) or []
        if not isinstance(obstacles_raw, list):
            raise self.fail("obstacles", f"expected a list of cells, found {_kind(obstacles_raw)}")
        obstacles = frozenset(self.cell(v, f"obstacles[{k}]", rows, cols)
                              for k, v in enumerate(obstacles_raw))

        targets_raw = top["targets"]
        if not isinstance(targets_raw, list) or not targets_raw:
            raise self.fail("targets", "expected a non-empty list of cells")
        targets: list[Cell] = []
        for k, v in enumerate(targets_raw):
            cell = self.cell(v, f"targets[{k}]", rows, cols)
            if cell in targets:
                raise self.fail(f"targets[{k}]", f"duplicate target {cell_label(cell)}")
            if cell in obstacles:
                raise self.fail(f"targets[{k}]", f"target {cell_label(cell)} is an obstacle")
            targets.append(cell)

        attacker_raw = self.mapping(top["attacker"], "attacker", {"start"})
        if "start" not in attacker_raw:
            raise self.fail("attacker.start", "missing")
        attacker = self.cell(attacker_raw["start"], "attacker.start", rows, cols)
        if attacker in obstacles:
            raise self.fail("attacker.start", f"start {cell_label(attacker)} is an obstacle")

        defenders_raw = top["defenders"]
        if not isinstance(defenders_raw, list) or not defenders_raw:
            raise self.fail("defenders", "expected a non-empty list of {start: CELL}")
        defenders: list[Cell] = []
        for k, d in enumerate(defenders_raw):
            entry = self.mapping(d, f"defenders[{k}]", {"start"})
            if "start" not in entry:
                raise self.fail(f"defenders[{k}].start", "missing")
            cell = self.cell(entry["start"], f"defenders[{k}].start", rows, cols)
            if cell in obstacles:
                raise self.fail(f"defenders[{k}].start", f"start {cell_label(cell)} is an obstacle")
            defenders.append(cell)

        rules_raw = self.mapping(top.get("rules", {}) or {}, "rules", _RULE_KEYS)
        capture = self.choice(rules_raw.get("capture", "same_cell"), Capture, "rules.capture")
        neighbourhood = rules_raw.get("neighbourhood", 4)
        if neighbourhood not in (4, 8) or isinstance(neighbourhood, bool):
            raise self.fail("rules.neighbourhood",
                            f"expected 4 or 8, found {short(neighbourhood)}")
        rules = Rules(
            self.boolean(rules_raw.get("defender_may_stay", False), "rules.defender_may_stay"),
            self.boolean(rules_raw.get("attacker_may_stay", False), "rules.attacker_may_stay"),
            capture, neighbourhood)

        opt_raw = top.get("optimal_rules", False)
        if isinstance(opt_raw, bool):
            optimal = OptimalRules(enabled=opt_raw)
        else:
            opt = self.mapping(opt_raw, "optimal_rules", _OPT_KEYS)
            optimal = OptimalRules(
                self.boolean(opt.get("enabled", True), "optimal_rules.enabled"),
                self.number(opt.get("alpha", 1.0), "optimal_rules.alpha", positive=False),
                self.number(opt.get("beta", 5.0), "optimal_rules.beta", positive=False))

        semantics = self.choice(top.get("semantics", "mealy"), Semantics, "semantics")
        vmax = self.number(top.get("vmax", 1.0), "vmax")
        return Scenario(name, rows, cols, tuple(targets), attacker, tuple(defenders), obstacles,
                        rules, optimal, semantics, width, height, vmax)


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, int | float):
        return f"the number {short(value)}"
    if isinstance(value, str):
        return f"the text {short(value)}"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__
