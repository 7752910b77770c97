"""``mtdra game SCENARIO``: print the matrix game of Eq. 18 at one state and its min-max.

Rows are the defenders' next cells (joint moves when there are several defenders, written
``P52+P41``), columns the attacker's next cells, as the paper prints its matrix. The attacker
commits first and keeps every move of the min-max (see ``mtdra.scenario.matrix``).
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from typing import Any

from mtdra.errors import InputError
from mtdra.readers import short
from mtdra.scenario.matrix import caught_on, cost_matrix, minmax
from mtdra.scenario.model import Cell, Scenario, cell_label, load_scenario

_CELL = re.compile(r"^\s*(?:P(\d)(\d)|\[?\s*(\d+)\s*,\s*(\d+)\s*\]?)\s*$")
_TARGET = re.compile(r"^\s*T(\d+)\s*$")


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "game", help="print the matrix game (Eq. 18) of one state",
        description="Print the cost matrix of Eq. 18 at one state of a scenario (rows: the "
                    "defender's next cells, columns: the attacker's), its min-max value and the "
                    "set of attacker moves that attain it. Exit 0, or 2 on bad input.")
    parser.add_argument("scenario", help="scenario file (.yaml)")
    parser.add_argument("--attacker", metavar="CELL",
                        help="the attacker's cell, P23 or 2,3 (default: its start)")
    parser.add_argument("--defender", metavar="CELL", action="append",
                        help="a defender's cell; repeat once per defender (default: the starts)")
    parser.add_argument("--target", metavar="CELL",
                        help="the current target: one of the scenario's targets, as a cell or "
                             "as T1, T2, ... (default: T1)")
    parser.add_argument("--alpha", type=float, help="weight of the target distance "
                                                    "(default: the scenario's optimal_rules)")
    parser.add_argument("--beta", type=float, help="weight of the defender repulsion "
                                                   "(default: the scenario's optimal_rules)")
    parser.set_defaults(func=run)


def parse_cell(text: str, what: str, scenario: Scenario) -> Cell:
    """A cell written ``P23``, ``2,3`` or ``[2, 3]``, inside the grid and not an obstacle."""
    match = _CELL.match(text)
    if not match:
        raise InputError(f"{what}: {short(text)} is not a cell: write P23 (row 2, column 3) or 2,3")
    groups = match.groups()
    cell = (int(groups[0]), int(groups[1])) if groups[0] else (int(groups[2]), int(groups[3]))
    if not scenario.inside(cell):
        raise InputError(f"{what}: {cell_label(cell)} is outside the {scenario.rows} x "
                         f"{scenario.cols} grid")
    if cell in scenario.obstacles:
        raise InputError(f"{what}: {cell_label(cell)} is an obstacle")
    return cell


def parse_target(text: str, scenario: Scenario) -> int:
    """The 1-based index of a scenario target given as ``T2`` or as its cell."""
    labels = ", ".join(f"T{s} = {cell_label(t)}" for s, t in enumerate(scenario.targets, 1))
    match = _TARGET.match(text)
    if match:
        index = int(match.group(1))
        if not 1 <= index <= len(scenario.targets):
            raise InputError(f"--target: {text.strip()} is not a target of the scenario "
                             f"({labels})")
        return index
    cell = parse_cell(text, "--target", scenario)
    if cell not in scenario.targets:
        raise InputError(f"--target: {cell_label(cell)} is not a target of the scenario "
                         f"({labels})")
    return scenario.targets.index(cell) + 1


def _number(value: float) -> str:
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return f"{value:.3f}"


def render(scenario: Scenario, attacker: Cell, defenders: tuple[Cell, ...], target_index: int,
           alpha: float, beta: float) -> str:
    """The text ``mtdra game`` prints."""
    game = cost_matrix(scenario, attacker, defenders, target_index, alpha=alpha, beta=beta)
    value, argmin = minmax(game.cost)
    rules = scenario.rules
    target = scenario.targets[target_index - 1]
    who = ", ".join(cell_label(d) for d in defenders)
    lines = [
        f"scenario {scenario.name}: attacker {cell_label(attacker)}, "
        f"defender{'s' if len(defenders) > 1 else ''} {who}, "
        f"target T{target_index} = {cell_label(target)}, alpha {alpha:g}, beta {beta:g}",
        f"rules: capture {rules.capture.value}, {rules.neighbourhood}-neighbourhood, defender "
        f"{'may' if rules.defender_may_stay else 'may not'} stay, attacker "
        f"{'may' if rules.attacker_may_stay else 'may not'} stay",
        "L (Eq. 18): rows = defender's next cell, columns = attacker's next cell",
        "",
    ]
    row_labels = ["+".join(cell_label(c) for c in joint) for joint in game.defender_moves]
    head = "defender \\ attacker"
    first = max([len(head), len("column max"), *map(len, row_labels)])
    col_labels = [cell_label(c) for c in game.attacker_moves]
    colmax = [max(game.cost[:, c], default=-math.inf) for c in range(len(col_labels))]
    texts = [[_number(float(v)) for v in row] for row in game.cost]
    width = max([6, *map(len, col_labels), *(len(t) for row in texts for t in row)])

    def line(label: str, cells: list[str]) -> str:
        return (label.ljust(first) + "".join(" " + c.rjust(width) for c in cells)).rstrip()

    lines.append(line(head, col_labels))
    lines.extend(line(label, row) for label, row in zip(row_labels, texts, strict=True))
    lines.append(line("column max", [_number(float(v)) for v in colmax]))
    lines.append("")
    lines.append(f"min-max value: {_number(value)}")
    chosen = " ".join(col_labels[c] for c in argmin) or "(none: the attacker has no move)"
    lines.append(f"argmin (attacker moves kept by Eq. 20): {chosen}")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    try:
        return _run(args)
    except InputError as error:
        # Errors in the command-line values are reported as coming from the command.
        raise error.located("mtdra game", None) from None


def _run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    attacker = (parse_cell(args.attacker, "--attacker", scenario) if args.attacker
                else scenario.attacker)
    if args.defender:
        defenders = tuple(parse_cell(d, "--defender", scenario) for d in args.defender)
    else:
        defenders = scenario.defenders
    if len(defenders) != len(scenario.defenders):
        raise InputError(f"--defender: the scenario has {len(scenario.defenders)} defender(s); "
                         f"give --defender once for each ({len(defenders)} given)")
    target_index = parse_target(args.target, scenario) if args.target else 1
    if caught_on(scenario, attacker, defenders):
        raise InputError(f"the attacker on {cell_label(attacker)} is already caught "
                         f"(capture rule {scenario.rules.capture.value}); there is no game")
    target = scenario.targets[target_index - 1]
    if attacker == target:
        raise InputError(f"the attacker already stands on the target {cell_label(target)}; "
                         "the move from here is chosen in the game of the next target")
    alpha = scenario.optimal.alpha if args.alpha is None else args.alpha
    beta = scenario.optimal.beta if args.beta is None else args.beta
    for name, value in (("--alpha", alpha), ("--beta", beta)):
        if not math.isfinite(value):
            raise InputError(f"{name}: expected a finite number, found {value}")
    sys.stdout.write(render(scenario, attacker, defenders, target_index, alpha, beta))
    return 0
