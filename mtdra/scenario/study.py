"""Computations behind ``docs/reproduction.md``: the paper's Fig. 3 runs against our strategies
and against the min-max rule of Eq. 18, and the realizability of Example 1 under each
modelling option, with the reason for each verdict.

Everything here is computed; the only data typed in are the paper's printed runs (Fig. 3,
quoted in ``FIG3``).
"""

from __future__ import annotations

import dataclasses
import functools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from mtdra.errors import InputError
from mtdra.gr1.options import SolverOptions
from mtdra.gr1.pipeline import Products, synthesize
from mtdra.scenario.generate import generate_int
from mtdra.scenario.insights import camping_facts, parity_facts
from mtdra.scenario.matrix import caught_on, cost_matrix, game_key, minmax
from mtdra.scenario.model import Capture, Cell, OptimalRules, Rules, Scenario, cell_label
from mtdra.spec import parse_spec
from mtdra.spec.gr1spec import Semantics


def _cells(text: str) -> tuple[Cell, ...]:
    return tuple((int(c[1]), int(c[2])) for c in text.split())


# The paper's Fig. 3 (Section IV): the defender's cells and the attacker's cells, step by step.
FIG3: Mapping[str, tuple[tuple[Cell, ...], tuple[Cell, ...]]] = {
    "a": (_cells("d41 d31 d21 d22 d32 d33 d34 d44 d45 d46 d47"),
          _cells("a11 a12 a13 a23 a24 a25 a35 a36 a37 a47 a57")),
    "b": (_cells("d41 d31 d21 d22 d23 d24 d25 d35 d36 d46 d47"),
          _cells("a11 a12 a13 a23 a24 a25 a35 a45 a46 a56 a57")),
}


def _phase_after(scenario: Scenario, phase: int, attacker: Cell,
                 defenders: Sequence[Cell]) -> int:
    n = len(scenario.targets)
    if phase < n and attacker == scenario.targets[phase] and not caught_on(
            scenario, attacker, defenders):
        return phase + 1
    return phase


def play_strategy(data: Mapping[str, Any], defender: Sequence[Cell]) -> list[Cell]:
    """The attacker's cells when the strategy in ``data`` (strategy.json of an integer-encoded
    scenario with one defender) meets the given defender cells, one per step. The run stops
    early if the defender's sequence leaves the strategy (a move it does not allow)."""
    states = {s["id"]: s for s in data["states"]}
    moves: dict[int, dict[tuple[int, int], int]] = {}
    for t in data["transitions"]:
        moves.setdefault(t["from"], {})[(t["inputs"]["d1r"], t["inputs"]["d1c"])] = t["to"]
    start = [i for i in data["initial"]
             if (states[i]["values"]["d1r"], states[i]["values"]["d1c"]) == defender[0]]
    if not start:
        raise InputError(f"the strategy has no initial state with the defender on "
                         f"{cell_label(defender[0])}")
    current = start[0]
    path = [(states[current]["values"]["ar"], states[current]["values"]["ac"])]
    for cell in defender[1:]:
        nxt = moves.get(current, {}).get(cell)
        if nxt is None:
            break
        current = nxt
        path.append((states[current]["values"]["ar"], states[current]["values"]["ac"]))
    return path


@dataclass(frozen=True, slots=True)
class MinmaxStep:
    step: int
    attacker: Cell
    defender: Cell
    target: Cell
    argmin: tuple[Cell, ...]
    chosen: Cell
    consistent: bool


def minmax_steps(scenario: Scenario, attacker: Sequence[Cell], defender: Sequence[Cell],
                 alpha: float, beta: float) -> list[MinmaxStep]:
    """For each step of a run that is not over, the min-max moves of its matrix game (Eq. 18)
    and whether the run's next attacker cell is one of them."""
    steps: list[MinmaxStep] = []
    phase = 0
    for k in range(min(len(attacker), len(defender)) - 1):
        key = game_key(scenario, attacker[k], (defender[k],), phase)
        if key is None:
            break
        _, _, s = key
        matrix = cost_matrix(scenario, attacker[k], defender[k], s, alpha=alpha, beta=beta)
        _, columns = minmax(matrix.cost)
        argmin = tuple(matrix.attacker_moves[c] for c in columns)
        steps.append(MinmaxStep(k, attacker[k], defender[k], scenario.targets[s - 1], argmin,
                                attacker[k + 1], attacker[k + 1] in argmin))
        phase = _phase_after(scenario, phase, attacker[k], (defender[k],))
    return steps


@dataclass(frozen=True, slots=True)
class OptionRow:
    rules: Rules
    optimal: OptimalRules
    semantics: Semantics
    realizable: bool
    reason: str


def _reason(scenario: Scenario, realizable: bool, losing: str | None) -> str:
    facts = [f.split(":", 1)[0] for f in parity_facts(scenario) if "can never stand" in f]
    if realizable:
        if scenario.optimal.enabled:
            return "the solver finds a winning strategy among the min-max moves of Eq. 20"
        if facts and scenario.rules.capture is Capture.SAME_CELL:
            return "parity: the defender can never stand on the attacker's cell"
        return "the solver finds a winning strategy"
    camping = camping_facts(scenario)
    if camping:
        return camping[0].split(": ", 1)[1]
    return losing or "the environment wins (no simpler reason found)"


def _losing_play(scenario: Scenario, semantics: Semantics) -> str | None:
    """A description of the losing play of the system that the counterstrategy exhibits."""
    result = synthesize(parse_spec(generate_int(scenario)), SolverOptions(semantics=semantics),
                        Products(counterstrategy=True))
    counter = result.counterstrategy
    if counter is None:
        raise ValueError("the scenario is realizable: the environment has no winning play")
    names = [v.name for v in counter.variables]
    if not counter.play:
        return "the attacker has no legal first move"
    last = dict(zip(names, counter.steps[counter.play[-1]].values, strict=True))
    attacker = (int(last["ar"]), int(last["ac"]))
    defenders = [(int(last[f"d{k + 1}r"]), int(last[f"d{k + 1}c"]))
                 for k in range(len(scenario.defenders))]
    if "par" in last:
        previous = (int(last["par"]), int(last["pac"]))
        for k, d in enumerate(defenders):
            before = (int(last[f"pd{k + 1}r"]), int(last[f"pd{k + 1}c"]))
            if attacker == before and d == previous and attacker != previous:
                return (f"a losing play: the attacker and the defender swap cells "
                        f"({cell_label(previous)}, {cell_label(before)}): a swap capture "
                        f"at step {len(counter.play) - 1}")
    if caught_on(scenario, attacker, defenders):
        return (f"a losing play: the defender catches the attacker on {cell_label(attacker)} "
                f"at step {len(counter.play) - 1}")
    if counter.loop_start is not None:
        return (f"a losing play: the defender forces a cycle of "
                f"{len(counter.play) - counter.loop_start} steps with {last['phase']} "
                f"target(s) visited")
    return f"a losing play: the attacker has no legal move at step {len(counter.play) - 1}"


@functools.cache
def strategy_data(scenario: Scenario) -> dict[str, Any] | None:
    """The strategy.json data synthesized for ``scenario`` (integer encoding, its own
    semantics), or None when it is unrealizable. Cached: several sections use the same games."""
    spec = parse_spec(generate_int(scenario), f"<{scenario.name}>")
    strategy = synthesize(spec, SolverOptions(semantics=scenario.semantics),
                          Products(strategy=True)).explicit()
    return None if strategy is None else dict(json.loads(strategy.to_json()))


def divergence(run: Sequence[Cell], paper: Sequence[Cell]) -> int | None:
    """The first step at which ``run`` differs from ``paper``, or None if they agree."""
    for k, cell in enumerate(paper):
        if k >= len(run) or run[k] != cell:
            return k
    return None


def option_table(base: Scenario, optimal_betas: Sequence[float]) -> list[OptionRow]:
    """Realizability of ``base`` under each modelling option: defender may stay or not, each
    capture rule, each semantics, without optimal rules; then with the optimal rules (paper's
    other rules, alpha = 1) for each beta in ``optimal_betas``."""
    settings: list[tuple[Rules, OptimalRules]] = []
    for stay in (False, True):
        for capture in Capture:
            settings.append((dataclasses.replace(base.rules, defender_may_stay=stay,
                                                 capture=capture), OptimalRules()))
    for beta in optimal_betas:
        settings.append((base.rules, OptimalRules(enabled=True, alpha=1.0, beta=beta)))
    rows: list[OptionRow] = []
    for rules, optimal in settings:
        for semantics in Semantics:
            scenario = dataclasses.replace(base, rules=rules, optimal=optimal,
                                           semantics=semantics)
            realizable = strategy_data(scenario) is not None
            losing = None if realizable else _losing_play(scenario, semantics)
            rows.append(OptionRow(rules, optimal, semantics, realizable,
                                  _reason(scenario, realizable, losing)))
    return rows
