"""The semantic objective check: does a strategy.json play the scenario's game and win it?

This check knows the scenario, not the spec's formulas. Each strategy state is decoded to
positions (attacker cell, defender cells, phase) by the variable-name contract of the scenario
description (integer or one-hot encoding; InputError if the variables do not fit the scenario).
The product of the strategy with every defender behaviour the scenario's rules allow is then
explored breadth first, so that each counterexample is a shortest trace:

1. every initial state holds the starts and phase 0;
2. from each reached state, every legal defender move (``mtdra.verify.scenario_game``: only staying
   once the game is over) has a transition (else a dead end); the attacker's answer is a legal
   move (or a stay once over); the attacker is never captured (the capture rule of the
   scenario; for swap with the previous cells taken from the path, not from the strategy's
   memory variables); the phase recorded in the answer is the one the targets visited in order
   give; under Moore all answers from one state agree;
3. every infinite play reaches ``p = N``: no reachable cycle with ``p < N``. A state whose
   defenders have no legal move ends the play, won by the attacker (GR(1) convention).
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from mtdra.errors import InputError
from mtdra.formats.strategy_file import json_array, json_object, read_spec_source
from mtdra.formats.values import Value
from mtdra.scenario.model import Capture, Cell, Scenario, cell_label
from mtdra.spec.gr1spec import Semantics
from mtdra.verify.graph import shortest_path, strongly_connected_components
from mtdra.verify.scenario_game import (
    GameState,
    attacker_moves,
    caught,
    check_supported,
    defender_moves,
    initial_state,
    next_phase,
    over,
)


@dataclass(frozen=True)
class ObjectiveStep:
    """One row of a trace: a strategy state and its decoded positions."""

    state: int
    attacker: Cell
    defenders: tuple[Cell, ...]
    phase: int

    def to_json(self, step: int) -> dict[str, object]:
        return {"step": step, "state": self.state, "attacker": cell_label(self.attacker),
                "defenders": [cell_label(d) for d in self.defenders], "phase": self.phase}


@dataclass(frozen=True)
class ObjectiveViolation:
    """``kind`` is one of init, decode, dead-end, capture, movement, phase, moore, reach.
    ``stem`` starts at an initial state; a ``cycle`` (kind reach) continues it and returns to
    the stem's last state. ``move`` is the defenders' move left unanswered (dead end)."""

    kind: str
    step: int | None
    message: str
    stem: tuple[ObjectiveStep, ...]
    cycle: tuple[ObjectiveStep, ...] = ()
    move: tuple[Cell, ...] | None = None

    def table(self) -> str:
        rows = [["step", "state", "attacker", "defenders", "phase"]]
        marks: dict[int, str] = {}
        for number, s in enumerate((*self.stem, *self.cycle)):
            if number == len(self.stem) and self.cycle:
                marks[len(rows)] = (f"-- cycle: the steps below return to step "
                                    f"{len(self.stem) - 1}, forever --")
            rows.append([str(number), str(s.state), cell_label(s.attacker),
                         " ".join(cell_label(d) for d in s.defenders), str(s.phase)])
        if self.move is not None:
            marks[len(rows)] = "-- the defenders move (below); the strategy has no answer --"
            rows.append([str(len(self.stem)), "-", "", " ".join(map(cell_label, self.move)), ""])
        widths = [max(len(r[c]) for r in rows) for c in range(len(rows[0]))]
        out = []
        for k, row in enumerate(rows):
            if k in marks:
                out.append(marks[k])
            out.append("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
        return "\n".join(out)

    def to_json(self) -> dict[str, object]:
        return {
            "verdict": "violated", "kind": self.kind, "step": self.step, "message": self.message,
            "stem": [s.to_json(k) for k, s in enumerate(self.stem)],
            "cycle": [s.to_json(k) for k, s in enumerate(self.cycle, start=len(self.stem))],
            "move": None if self.move is None else [cell_label(d) for d in self.move],
        }


@dataclass(frozen=True)
class ObjectiveResult:
    """``ok`` when the strategy wins the scenario's game against every defender."""

    violation: ObjectiveViolation | None
    scenario: str
    semantics: str
    states: int
    """Product states examined (strategy state and previous cells)."""
    transitions: int

    @property
    def ok(self) -> bool:
        return self.violation is None

    def report(self) -> str:
        if self.violation is None:
            return (f"objective met: scenario {self.scenario}, {self.states} states, "
                    f"{self.transitions} transitions ({self.semantics})")
        return f"objective violated: {self.violation.message}\n{self.violation.table()}"

    def to_json(self) -> dict[str, object]:
        base: dict[str, object] = {"scenario": self.scenario, "semantics": self.semantics,
                                   "states": self.states, "transitions": self.transitions}
        if self.violation is None:
            return {"verdict": "verified", **base}
        return {**self.violation.to_json(), **base}


def check_objective(data: object, scenario: Scenario) -> ObjectiveResult:
    """Check the strategy ``data`` (parsed strategy.json) against ``scenario``'s game.

    Raises InputError if the file is malformed, its variables do not fit the scenario, or
    the scenario has optimal rules (not modelled); returns a verdict otherwise.
    """
    check_supported(scenario)
    strategy = _read(data)
    decoder = _Decoder(scenario, strategy.variables)
    return _Search(scenario, strategy, decoder).run()


# --- reading the file ------------------------------------------------------------------


@dataclass(frozen=True)
class _Variable:
    name: str
    owner: str
    lo: int
    hi: int
    is_bool: bool


@dataclass(frozen=True)
class _Strategy:
    semantics: Semantics
    variables: tuple[_Variable, ...]
    initial: tuple[int, ...]
    values: Mapping[int, Mapping[str, Value]]
    transitions: Mapping[tuple[int, tuple[Value, ...]], int]
    """(from, env next values in variable order) -> to."""


def _read(data: object) -> _Strategy:
    read_spec_source(data)  # the header: format and version
    top = json_object(data, "")
    semantics_text = top.get("semantics")
    if semantics_text not in {s.value for s in Semantics}:
        raise InputError(f"semantics: expected mealy or moore, got {json.dumps(semantics_text)}")
    variables: list[_Variable] = []
    auxiliary: set[str] = set()
    for k, entry in enumerate(json_array(top.get("variables"), "variables")):
        item = json_object(entry, f"variables[{k}]")
        name, owner = item.get("name"), item.get("owner")
        if not isinstance(name, str) or owner not in ("env", "sys"):
            raise InputError(f"variables[{k}]: expected a name and owner env or sys")
        if item.get("auxiliary") is True:
            # Memory the spec checker added (a rewritten nested reachability): not part of the
            # scenario's encoding, and not needed to read positions and phase.
            auxiliary.add(name)
            continue
        is_bool = item.get("type") == "bool"
        lo, hi = (0, 1) if is_bool else (item.get("lo"), item.get("hi"))
        if type(lo) is not int or type(hi) is not int:
            raise InputError(f"variables[{k}]: expected integer bounds lo and hi")
        variables.append(_Variable(name, owner, lo, hi, is_bool))
    names = [v.name for v in variables]
    values: dict[int, dict[str, Value]] = {}
    for k, entry in enumerate(json_array(top.get("states"), "states")):
        item = json_object(entry, f"states[{k}]")
        state_id = item.get("id")
        given = {key: value for key, value in
                 json_object(item.get("values"), f"states[{k}].values").items()
                 if key not in auxiliary}
        if type(state_id) is not int or sorted(given) != sorted(names):
            raise InputError(f"states[{k}]: expected an integer id and a value for every variable")
        values[state_id] = {n: _value(given[n], f"states[{k}].values.{n}") for n in names}
    initial: list[int] = []
    for k, state_id in enumerate(json_array(top.get("initial"), "initial")):
        if type(state_id) is not int or state_id not in values:
            raise InputError(f"initial[{k}]: no state with id {json.dumps(state_id)}")
        initial.append(state_id)
    env = [v.name for v in variables if v.owner == "env"]
    transitions: dict[tuple[int, tuple[Value, ...]], int] = {}
    for k, entry in enumerate(json_array(top.get("transitions"), "transitions")):
        item = json_object(entry, f"transitions[{k}]")
        source, target = item.get("from"), item.get("to")
        inputs = json_object(item.get("inputs"), f"transitions[{k}].inputs")
        if source not in values or target not in values or sorted(inputs) != sorted(env):
            raise InputError(f"transitions[{k}]: expected known state ids and a value for every "
                             "environment variable")
        assert type(source) is int and type(target) is int
        key = (source, tuple(_value(inputs[n], f"transitions[{k}].inputs.{n}") for n in env))
        transitions[key] = target
    return _Strategy(Semantics(semantics_text), tuple(variables),
                     tuple(initial), values, transitions)


def _value(data: object, path: str) -> Value:
    if type(data) is bool or type(data) is int:
        return data
    raise InputError(f"{path}: expected true, false or an integer")


# --- decoding positions ----------------------------------------------------------------


class _Decoder:
    """Positions from valuations and defender moves to env inputs, per the naming contract.

    Integer encoding: env ``d{k}r``, ``d{k}c``; sys ``ar``, ``ac``, ``phase``; with swap env
    ``pa_r``, ``pa_c`` (``par``, ``pac`` are accepted too: ``mtdra generate`` writes those),
    ``pd{k}r``, ``pd{k}c``. One-hot: env ``d[i][j]`` (one defender) or ``d{k}[i][j]``; sys
    ``a[i][j]``, ``t[1..N]``, ``Accomplished``; with swap env ``pa[i][j]``, ``pd[i][j]`` /
    ``pd{k}[i][j]``; cells of obstacles may be present or not.
    """

    def __init__(self, scenario: Scenario, variables: Sequence[_Variable]) -> None:
        self.scenario = scenario
        self.env = [v.name for v in variables if v.owner == "env"]
        owners = {v.name: v.owner for v in variables}
        k = len(scenario.defenders)
        swap = scenario.rules.capture is Capture.SWAP
        self.onehot = "ar" not in owners
        if self.onehot:
            self.vehicles = ["d"] if k == 1 else [f"d{n + 1}" for n in range(k)]
            memory = (["pa", "pd"] if k == 1 else ["pa", *(f"pd{n + 1}" for n in range(k))])
            grid = [(i, j) for i in range(1, scenario.rows + 1)
                    for j in range(1, scenario.cols + 1)]
            required: dict[str, str] = {}
            optional: set[str] = set()
            for vehicle, owner in [*((d, "env") for d in self.vehicles), ("a", "sys"),
                                   *((m, "env") for m in (memory if swap else []))]:
                for cell in grid:
                    name = f"{vehicle}[{cell[0]}][{cell[1]}]"
                    if cell in scenario.obstacles:
                        optional.add(name)
                    required[name] = owner
            for s in range(1, len(scenario.targets) + 1):
                required[f"t[{s}]"] = "sys"
            required["Accomplished"] = "sys"
            self.memory = memory if swap else []
        else:
            self.vehicles = [f"d{n + 1}" for n in range(k)]
            pa = "pa_" if "pa_r" in owners else "pa"
            self.memory = [pa, *(f"pd{n + 1}" for n in range(k))] if swap else []
            required = {"ar": "sys", "ac": "sys", "phase": "sys"}
            for name in [*self.vehicles, *self.memory]:
                required[name + "r"] = required[name + "c"] = "env"
            optional = set()
        missing = sorted(n for n in required if n not in owners and n not in optional)
        extra = sorted(n for n in owners if n not in required)
        wrong = sorted(n for n in required if n in owners and owners[n] != required[n])
        if missing or extra or wrong:
            details = [f"missing {', '.join(missing)}" if missing else "",
                       f"unexpected {', '.join(extra)}" if extra else "",
                       f"wrong owner for {', '.join(wrong)}" if wrong else ""]
            raise InputError("variables: they do not fit the scenario's "
                             f"{'one-hot' if self.onehot else 'integer'} encoding ("
                             + "; ".join(d for d in details if d) + ")")
        self.names = set(owners)

    def _cell(self, values: Mapping[str, Value], vehicle: str) -> Cell | str:
        if not self.onehot:
            r, c = (vehicle + "r", vehicle + "c") if vehicle != "a" else ("ar", "ac")
            return (int(values[r]), int(values[c]))
        on = [(i, j) for i in range(1, self.scenario.rows + 1)
              for j in range(1, self.scenario.cols + 1)
              if values.get(f"{vehicle}[{i}][{j}]") is True]
        if len(on) != 1:
            return f"{len(on)} cells of {vehicle} are true"
        return on[0]

    def position(self, values: Mapping[str, Value]) -> tuple[Cell, tuple[Cell, ...], int] | str:
        """(attacker, defenders, phase), or why the valuation names no position."""
        cells = [self._cell(values, v) for v in ["a", *self.vehicles]]
        for cell in cells:
            if isinstance(cell, str):
                return cell
        if self.onehot:
            n = len(self.scenario.targets)
            flags = [values[f"t[{s}]"] is True for s in range(1, n + 1)]
            if not flags[0] or any(b and not a for a, b in itertools.pairwise(flags)):
                return "the target flags t[1..N] are not t[1] followed by a cumulative prefix"
            phase = sum(flags[1:]) + (values["Accomplished"] is True)
            if values["Accomplished"] is True and not all(flags):
                return "Accomplished holds before every target flag"
        else:
            phase = int(values["phase"])
        attacker, *defenders = cells
        assert not isinstance(attacker, str)
        return attacker, tuple(c for c in defenders if not isinstance(c, str)), phase

    def inputs(self, moves: tuple[Cell, ...], now: GameState) -> tuple[Value, ...]:
        """The env next values for the defenders moving to ``moves`` from ``now``."""
        cells: dict[str, Cell] = dict(zip(self.vehicles, moves, strict=True))
        if self.memory:
            # The previous cells are copied while the game goes on and frozen once it is over
            # (so that a swap capture stays a capture).
            kept = now.previous if now.previous is not None and over(self.scenario, now) \
                else (now.attacker, *now.defenders)
            cells.update(zip(self.memory, kept, strict=True))
        out: dict[str, Value] = {}
        for vehicle, cell in cells.items():
            if self.onehot:
                for i, j in itertools.product(range(1, self.scenario.rows + 1),
                                              range(1, self.scenario.cols + 1)):
                    name = f"{vehicle}[{i}][{j}]"
                    if name in self.names:
                        out[name] = (i, j) == cell
            else:
                out[vehicle + "r"], out[vehicle + "c"] = cell
        return tuple(out[n] for n in self.env)


# --- the product search ----------------------------------------------------------------

_Node = tuple[int, tuple[Cell, ...] | None]
"""(strategy state id, previous cells under swap capture)."""


class _Search:
    def __init__(self, scenario: Scenario, strategy: _Strategy, decoder: _Decoder) -> None:
        self.scenario = scenario
        self.strategy = strategy
        self.decoder = decoder
        self.ids: dict[_Node, int] = {}
        self.nodes: list[_Node] = []
        self.games: list[GameState] = []
        self.parent: list[int | None] = []
        self.depth: list[int] = []
        self.successors: list[list[int]] = []
        self.edges = 0

    def step(self, node: int) -> ObjectiveStep:
        game = self.games[node]
        return ObjectiveStep(self.nodes[node][0], game.attacker, game.defenders, game.phase)

    def trace(self, node: int | None) -> tuple[ObjectiveStep, ...]:
        path: list[int] = []
        while node is not None:
            path.append(node)
            node = self.parent[node]
        return tuple(self.step(n) for n in reversed(path))

    def result(self, violation: ObjectiveViolation | None) -> ObjectiveResult:
        return ObjectiveResult(violation, self.scenario.name, self.strategy.semantics.value,
                               len(self.nodes), self.edges)

    def run(self) -> ObjectiveResult:
        scenario = self.scenario
        start = initial_state(scenario)
        if not self.strategy.initial:
            return self.result(ObjectiveViolation(
                "init", 0, "no initial state, though the scenario has a start", ()))
        for state_id in self.strategy.initial:
            decoded = self.decoder.position(self.strategy.values[state_id])
            if isinstance(decoded, str):
                return self.result(ObjectiveViolation(
                    "decode", 0, f"initial state {state_id} names no position: {decoded}", ()))
            if decoded != (start.attacker, start.defenders, 0):
                a, ds, p = decoded
                return self.result(ObjectiveViolation(
                    "init", 0,
                    f"initial state {state_id} is not the start: attacker {cell_label(a)}, "
                    f"defenders {' '.join(map(cell_label, ds))}, phase {p}; the scenario "
                    f"starts in {cell_label(start.attacker)}, "
                    f"{' '.join(map(cell_label, start.defenders))}, phase 0", ()))
            self.visit((state_id, start.previous), start, None)
        for node in itertools.count():
            if node == len(self.nodes):
                break
            violation = self.expand(node)
            if violation is not None:
                return self.result(violation)
        return self.result(self.unfinished_cycle())

    def visit(self, key: _Node, game: GameState, parent: int | None) -> int:
        if key not in self.ids:
            self.ids[key] = len(self.nodes)
            self.nodes.append(key)
            self.games.append(game)
            self.parent.append(parent)
            self.depth.append(0 if parent is None else self.depth[parent] + 1)
            self.successors.append([])
        return self.ids[key]

    def expand(self, node: int) -> ObjectiveViolation | None:
        """Check every defender move from ``node`` and its answer; add the targets."""
        scenario, game, k = self.scenario, self.games[node], self.depth[node]
        if caught(scenario, game):
            return ObjectiveViolation("capture", k, f"captured at step {k} (attacker "
                                      f"{cell_label(game.attacker)}, {scenario.rules.capture.value}"
                                      " capture)", self.trace(node))
        ended = over(scenario, game)
        legal = attacker_moves(scenario, game)
        answers: set[tuple[Cell, int]] = set()
        for moves in defender_moves(scenario, game):
            self.edges += 1
            key = (self.nodes[node][0], self.decoder.inputs(moves, game))
            target = self.strategy.transitions.get(key)
            where = f"at step {k + 1}"
            if target is None:
                return ObjectiveViolation(
                    "dead-end", k + 1, f"dead end {where}: no answer when the defenders move to "
                    + " ".join(map(cell_label, moves)), self.trace(node), move=moves)
            decoded = self.decoder.position(self.strategy.values[target])
            if isinstance(decoded, str):
                return ObjectiveViolation("decode", k + 1, f"state {target} {where} names no "
                                          f"position: {decoded}", self.trace(node))
            attacker, defenders, phase = decoded
            if game.previous is None:
                previous = None
            else:
                previous = game.previous if ended else (game.attacker, *game.defenders)
            then = GameState(attacker, defenders, phase, previous)
            child = self.visit((target, previous), then, node)
            trace = (*self.trace(node), self.step(child))
            if attacker not in legal:
                why = "after the game is over" if ended else "to a cell it cannot reach"
                return ObjectiveViolation(
                    "movement", k + 1, f"illegal attacker move {where}: "
                    f"{cell_label(game.attacker)} -> {cell_label(attacker)} ({why})", trace)
            expected = next_phase(scenario, game)
            if phase != expected:
                return ObjectiveViolation("phase", k + 1, self.phase_message(
                    phase, expected, where), trace)
            answers.add((attacker, phase))
            if self.strategy.semantics is Semantics.MOORE and len(answers) > 1:
                return ObjectiveViolation(
                    "moore", k + 1, f"{where} the attacker's move depends on the defenders' "
                    "(moore): " + " and ".join(sorted(cell_label(a) for a, _ in answers)),
                    self.trace(node))
            self.successors[node].append(child)
        return None

    def phase_message(self, phase: int, expected: int, where: str) -> str:
        targets = self.scenario.targets
        if phase > expected:
            skipped = cell_label(targets[expected]) if expected < len(targets) else "none"
            return (f"target {skipped} skipped {where}: the phase becomes {phase}, but the "
                    f"targets visited in order give {expected}")
        return (f"the phase falls behind {where}: it is {phase}, but the targets visited in "
                f"order give {expected}")

    def unfinished_cycle(self) -> ObjectiveViolation | None:
        n = len(self.scenario.targets)
        open_nodes = [v for v in range(len(self.nodes)) if self.games[v].phase < n]
        inside = set(open_nodes)
        successors = {v: [w for w in self.successors[v] if w in inside] for v in open_nodes}
        for component in strongly_connected_components(open_nodes, successors):
            entry = min(component)
            if len(component) == 1 and entry not in successors[entry]:
                continue
            within = {v: [w for w in successors[v] if w in component] for v in component}
            loop = shortest_path(within[entry], within, entry.__eq__)
            assert loop is not None, "the component is strongly connected"
            stem = self.trace(entry)
            game = self.games[entry]
            return ObjectiveViolation(
                "reach", None,
                f"never reaches the last target: from step {len(stem) - 1} the play repeats a "
                f"cycle in phase {game.phase} (current target "
                f"{cell_label(self.scenario.targets[game.phase])})",
                stem, tuple(self.step(v) for v in loop))
        return None
