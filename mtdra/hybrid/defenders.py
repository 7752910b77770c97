"""Defender behaviours for closed-loop simulation.

A behaviour sees the current position and the defenders' legal next cells (the strategy's
transitions out of the current state: one option per legal environment move) and picks one.
Every behaviour is a pure function of what it sees (the random one seeds a generator with
``(seed, step)``), so runs are reproducible.

* ``sequence:P41,P31,...``: the given cells from step 0 (the first is the start); for several
  defenders one list per defender separated by ``;``. The run ends when the list does.
* ``random[:SEED]``: uniformly among the options (seed 0 by default).
* ``greedy``: toward the attacker's current cell (grid distance around obstacles).
* ``camp``: toward the attacker's next target, and stay on it when allowed.
* ``counter:FILE``: the environment's winning strategy (``mtdra synth --counterstrategy``) of an
  unrealizable scenario; see :class:`CounterDefender`.
"""

from __future__ import annotations

import random
import re
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from mtdra.errors import InputError
from mtdra.hybrid.decode import Position
from mtdra.readers import parse_json
from mtdra.scenario.model import Cell, Scenario, cell_label

_CELL = re.compile(r"^P(\d)(\d)$|^\[?(\d+),(\d+)\]?$")


@dataclass(frozen=True)
class DefenderView:
    """What a defender sees before it moves; ``options`` are sorted and non-empty."""

    step: int
    position: Position
    options: tuple[tuple[Cell, ...], ...]
    scenario: Scenario


class Defender(Protocol):
    @property
    def description(self) -> str: ...

    def choose(self, view: DefenderView) -> tuple[Cell, ...] | None:
        """The defenders' next cells (one of ``view.options``), or None to end the run."""


def parse_cell(text: str) -> Cell:
    match = _CELL.match(text.strip().replace(" ", ""))
    if not match:
        raise InputError(f"{text!r} is not a cell: write P23 or [2,3]")
    if match.group(1):
        return (int(match.group(1)), int(match.group(2)))
    return (int(match.group(3)), int(match.group(4)))


def distances(scenario: Scenario, goal: Cell) -> dict[Cell, int]:
    """Grid distance (moves, around obstacles) from every reachable free cell to ``goal``."""
    result = {goal: 0}
    queue = deque([goal])
    while queue:
        cell = queue.popleft()
        for nxt in scenario.neighbours(cell, stay=False):
            if nxt not in result:
                result[nxt] = result[cell] + 1
                queue.append(nxt)
    return result


def _closest(view: DefenderView, goal: Cell) -> tuple[Cell, ...]:
    far = distances(view.scenario, goal)
    unreachable = len(far) + 1
    return min(view.options, key=lambda cells: sum(far.get(c, unreachable) for c in cells))


@dataclass(frozen=True)
class SequenceDefender:
    cells: tuple[tuple[Cell, ...], ...]
    """cells[k] = the defenders' cells at step k (cells[0] the starts)."""

    @property
    def description(self) -> str:
        per = list(zip(*self.cells, strict=True))
        return "sequence:" + ";".join(",".join(cell_label(c) for c in d) for d in per)

    def choose(self, view: DefenderView) -> tuple[Cell, ...] | None:
        k = view.step + 1
        if k >= len(self.cells):
            return None
        if self.cells[k] not in view.options:
            legal = ", ".join(" ".join(cell_label(c) for c in o) for o in view.options)
            raise InputError(f"defender sequence: step {k} moves to "
                             f"{' '.join(cell_label(c) for c in self.cells[k])}, which is not "
                             f"a legal move here (legal: {legal})")
        return self.cells[k]


@dataclass(frozen=True)
class RandomDefender:
    seed: int = 0

    @property
    def description(self) -> str:
        return f"random:{self.seed}"

    def choose(self, view: DefenderView) -> tuple[Cell, ...] | None:
        return random.Random(f"{self.seed}:{view.step}").choice(view.options)


@dataclass(frozen=True)
class GreedyDefender:
    @property
    def description(self) -> str:
        return "greedy"

    def choose(self, view: DefenderView) -> tuple[Cell, ...] | None:
        return _closest(view, view.position.attacker)


@dataclass(frozen=True)
class CampDefender:
    @property
    def description(self) -> str:
        return "camp"

    def choose(self, view: DefenderView) -> tuple[Cell, ...] | None:
        targets = view.scenario.targets
        return _closest(view, targets[min(view.position.phase, len(targets) - 1)])


@dataclass(frozen=True)
class CounterDefender:
    """An environment strategy read from ``mtdra-counterstrategy`` JSON (version 1).

    Its states carry the full valuation, the environment's chosen move (``inputs``, the
    defenders' next values) and ``dead_end`` (the system has no legal answer); transitions go
    from a state, for that move, one per legal system answer (``outputs``), to the next state.
    """

    path: str
    data: Mapping[str, Any] = field(repr=False)

    @property
    def description(self) -> str:
        return f"counter:{self.path}"

    @staticmethod
    def load(path: str | Path) -> CounterDefender:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise InputError(f"cannot read the counterstrategy {path}: {error}") from None
        data = parse_json(text, str(path))
        return CounterDefender.from_data(str(path), data)

    @staticmethod
    def from_data(path: str, data: Any) -> CounterDefender:
        if not isinstance(data, dict) or data.get("format") != "mtdra-counterstrategy":
            raise InputError(f"{path}: not an mtdra-counterstrategy file")
        if data.get("version") != 1:
            raise InputError(f"{path}: unsupported counterstrategy version {data.get('version')}")
        return CounterDefender(path, data)

    def choose(self, view: DefenderView) -> tuple[Cell, ...] | None:
        raise InputError("a counterstrategy defender plays the counterstrategy's own game; "
                         "it cannot be run against a strategy")

    @property
    def variable_names(self) -> list[str]:
        return [str(v["name"]) for v in self.data["variables"]]

    def state(self, ident: int) -> Mapping[str, Any]:
        state = self.data["states"][ident]
        if state["id"] != ident:
            raise InputError(f"{self.path}: state ids are not in order")
        return dict(state)

    def initial(self) -> int:
        initial = self.data["initial"]
        if not initial:
            raise InputError(f"{self.path}: the counterstrategy has no initial state")
        return int(initial[0])

    def answers(self, ident: int) -> list[tuple[Mapping[str, Any], int]]:
        """The legal system answers (outputs, next state) at state ``ident``."""
        return [(t["outputs"], int(t["to"])) for t in self.data["transitions"]
                if t["from"] == ident]


def parse_defender(text: str, scenario: Scenario) -> Defender | CounterDefender:
    """A behaviour from its command-line text (see the module docstring)."""
    kind, _, argument = text.partition(":")
    if kind == "sequence":
        lists = [d for d in argument.split(";")]
        if len(lists) != len(scenario.defenders):
            raise InputError(f"--defender sequence: {len(lists)} lists for "
                             f"{len(scenario.defenders)} defenders")
        per = [[parse_cell(c) for c in d.split(",") if c.strip()] for d in lists]
        if len({len(p) for p in per}) != 1 or not per[0]:
            raise InputError("--defender sequence: every list needs the same, positive length")
        for k, (cells, start) in enumerate(zip(per, scenario.defenders, strict=True)):
            if cells[0] != start:
                raise InputError(f"--defender sequence: defender {k + 1} starts in "
                                 f"{cell_label(start)}, the list begins with "
                                 f"{cell_label(cells[0])}")
        return SequenceDefender(tuple(zip(*per, strict=True)))
    if kind == "random":
        try:
            return RandomDefender(int(argument) if argument else 0)
        except ValueError:
            raise InputError(f"--defender random:{argument}: the seed must be an integer") \
                from None
    if kind == "greedy" and not argument:
        return GreedyDefender()
    if kind == "camp" and not argument:
        return CampDefender()
    if kind == "counter" and argument:
        return CounterDefender.load(argument)
    raise InputError(f"--defender {text!r}: expected sequence:P41,P31,..., random[:SEED], "
                     "greedy, camp or counter:FILE")


def nearest_answer(scenario: Scenario, options: Sequence[tuple[Cell, Any]],
                   goal: Cell, danger: Sequence[Cell]) -> tuple[Cell, Any]:
    """The attacker's heuristic answer when no strategy drives it: avoid the defenders'
    next cells, then get closest to ``goal``; ties go to the first option."""
    far = distances(scenario, goal)
    unreachable = len(far) + 1
    return min(options, key=lambda o: (o[0] in danger, far.get(o[0], unreachable)))
