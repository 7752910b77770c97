"""Positions from strategy valuations, by the variable names of the scenario encodings
(``docs/scenarios.md``, ``mtdra.scenario.generate``).

* integer encoding: env ``d{k}r``, ``d{k}c`` (k = 1..), sys ``ar``, ``ac``, ``phase``;
* one-hot encoding: env ``d[i][j]`` (one defender) or ``d{k}[i][j]``; sys ``a[i][j]``, cumulative
  target flags ``t[s]`` and ``Accomplished`` (phase = number of ``t[2..N]`` true + Accomplished).

The swap memory variables (``par``, ``pd{k}r``, ``pa[i][j]``, ...) are not positions and are
ignored. A valuation that does not name exactly one cell per vehicle is an InputError.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from mtdra.errors import InputError
from mtdra.scenario.model import Cell, Scenario

Value = bool | int

_ARRAY = re.compile(r"^([A-Za-z_]\w*)\[(\d+)\]\[(\d+)\]$")


@dataclass(frozen=True, slots=True)
class Position:
    """Where the vehicles are and how many targets the attacker has visited."""

    attacker: Cell
    defenders: tuple[Cell, ...]
    phase: int


@dataclass(frozen=True)
class Decoder:
    """Decodes valuations of one strategy's variables for one scenario."""

    onehot: bool
    defenders: int
    targets: int

    @staticmethod
    def for_variables(names: Sequence[str], scenario: Scenario) -> Decoder:
        k = len(scenario.defenders)
        if "ar" in names and "ac" in names:
            needed = ["phase"] + [f"d{n}{x}" for n in range(1, k + 1) for x in "rc"]
            missing = [n for n in needed if n not in names]
            if missing:
                raise InputError("the strategy does not match the scenario: no variable "
                                 + ", ".join(missing))
            return Decoder(False, k, len(scenario.targets))
        if any(_ARRAY.match(n) and n.startswith("a[") for n in names):
            return Decoder(True, k, len(scenario.targets))
        raise InputError("the strategy's variables follow neither the integer encoding "
                         "(ar, ac, d1r, ...) nor the one-hot encoding (a[i][j], d[i][j])")

    def _defender_prefix(self, n: int) -> str:
        return "d" if self.defenders == 1 else f"d{n}"

    def defenders_of(self, values: Mapping[str, Value]) -> tuple[Cell, ...]:
        cells = []
        for n in range(1, self.defenders + 1):
            if self.onehot:
                cells.append(_one_cell(values, self._defender_prefix(n)))
            else:
                cells.append((_int(values, f"d{n}r"), _int(values, f"d{n}c")))
        return tuple(cells)

    def position(self, values: Mapping[str, Value]) -> Position:
        if self.onehot:
            attacker = _one_cell(values, "a")
            phase = sum(1 for s in range(2, self.targets + 1) if values.get(f"t[{s}]") is True)
            phase += 1 if values.get("Accomplished") is True else 0
        else:
            attacker = (_int(values, "ar"), _int(values, "ac"))
            phase = _int(values, "phase")
        return Position(attacker, self.defenders_of(values), phase)


def _int(values: Mapping[str, Value], name: str) -> int:
    value = values.get(name)
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"the valuation has no integer {name}")
    return value


def _one_cell(values: Mapping[str, Value], prefix: str) -> Cell:
    cells = []
    for name, value in values.items():
        match = _ARRAY.match(name)
        if match and match.group(1) == prefix and value is True:
            cells.append((int(match.group(2)), int(match.group(3))))
    if len(cells) != 1:
        raise InputError(f"the valuation names {len(cells)} cells for {prefix}, not one")
    return cells[0]
