"""Scenario → GR(1) specification text (the paper's Eqs. 9–17, with its defects fixed).

The game is described in ``docs/scenarios.md``. Two encodings write the same game:

* ``int``: each vehicle has a row and a column variable, the attacker a phase counter
  ``phase : 0..N`` (targets visited so far, in order): far smaller BDDs;
* ``onehot``: the paper's propositions ``a[i][j]``, ``d[i][j]``, cumulative target flags ``t[s]``
  (target s is the current one or an earlier one) and ``Accomplished``.

The defects of the printed formulas (``LITERAL_DEFECTS`` lists them) are handled in both:

1. frame conditions: the phase (the flags) changes only when the attacker stands, uncaught, on
   the current target;
2. movement is guarded by "game not over", so it does not contradict termination;
3. the current target is named exactly (``phase = s``, or ``t[s] & !t[s+1]``);
4. one-step delay: intermediate targets advance the phase on the next step, as the printed
   flags do; the last target ends the game at once (``arrived``), so an attacker that reaches it
   uncaught cannot be caught a step later;
5. capture beats progress: on a captured state the phase does not advance and the game is over;
   the objective (``G F phase = N``, ``G F Accomplished``) is then lost.

With ``capture: swap`` the environment keeps the previous cells of both vehicles (``pa``,
``pd``: a copy made each step from current values, so it is valid under Moore semantics too);
crossing one edge in opposite directions is then a capture on the state it leads to.
``generate_literal`` writes the formulas as printed, defects included, for study.
"""

from __future__ import annotations

import itertools

from mtdra.errors import InputError
from mtdra.scenario.model import Capture, Cell, Scenario, cell_label


def _steps(scenario: Scenario, stay: bool) -> list[tuple[int, int]]:
    if scenario.rules.neighbourhood == 4:
        steps = [(-1, 0), (1, 0), (0, -1), (0, 1)]
    else:
        steps = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]
    return ([(0, 0)] if stay else []) + steps


def _offset(var: str, delta: int) -> str:
    if delta == 0:
        return var
    return f"{var} + {delta}" if delta > 0 else f"{var} - {-delta}"


class _Int:
    """Integer positions: vehicle v has ``{v}r`` and ``{v}c``."""

    def __init__(self, scenario: Scenario) -> None:
        self.s = scenario
        k = len(scenario.defenders)
        self.defenders = [f"d{n + 1}" for n in range(k)]
        self.prev_defenders = [f"pd{n + 1}" for n in range(k)]

    def declare(self, owner: str, vehicle: str) -> list[str]:
        return [f"{owner} {vehicle}r : 1..{self.s.rows}", f"{owner} {vehicle}c : 1..{self.s.cols}"]

    def at(self, vehicle: str, cell: Cell, prime: str = "") -> str:
        return f"{vehicle}r{prime} = {cell[0]} & {vehicle}c{prime} = {cell[1]}"

    def same(self, v: str, w: str) -> str:
        return f"({v}r = {w}r & {v}c = {w}c)"

    def copy(self, target: str, source: str) -> str:
        """``target`` takes the current cell of ``source`` in the next step."""
        return f"{target}r' = {source}r & {target}c' = {source}c"

    def stay(self, vehicle: str) -> str:
        return self.copy(vehicle, vehicle)

    def near(self, v: str, w: str) -> str:
        terms = [f"({v}r = {_offset(w + 'r', di)} & {v}c = {_offset(w + 'c', dj)})"
                 for di, dj in _steps(self.s, stay=True)]
        return "(" + " | ".join(terms) + ")"

    def swapped(self, v: str, w: str, pv: str, pw: str) -> str:
        return (f"({v}r = {pw}r & {v}c = {pw}c & {w}r = {pv}r & {w}c = {pv}c"
                f" & !({v}r = {pv}r & {v}c = {pv}c))")

    def move(self, vehicle: str, stay: bool) -> str:
        r, c = vehicle + "r", vehicle + "c"
        moves = [f"({r}' = {_offset(r, di)} & {c}' = {_offset(c, dj)})"
                 for di, dj in _steps(self.s, stay)]
        text = " | ".join(moves)
        blocked = [f"!({self.at(vehicle, cell, chr(39))})" for cell in sorted(self.s.obstacles)]
        if blocked:
            text = f"({text}) & " + " & ".join(blocked)
        return text


class _OneHot:
    """The paper's propositions: vehicle v is at (i, j) iff ``v[i][j]``."""

    def __init__(self, scenario: Scenario) -> None:
        self.s = scenario
        k = len(scenario.defenders)
        self.defenders = ["d"] if k == 1 else [f"d{n + 1}" for n in range(k)]
        self.prev_defenders = ["pd"] if k == 1 else [f"pd{n + 1}" for n in range(k)]
        self.grid = f"i in 1..{scenario.rows}, j in 1..{scenario.cols}"
        self.other = f"k in 1..{scenario.rows}, l in 1..{scenario.cols}"

    def declare(self, owner: str, vehicle: str) -> list[str]:
        return [f"{owner} {vehicle}[1..{self.s.rows}][1..{self.s.cols}]"]

    def at(self, vehicle: str, cell: Cell, prime: str = "") -> str:
        return f"{vehicle}[{cell[0]}][{cell[1]}]{prime}"

    def one(self, vehicle: str, prime: str) -> str:
        """Exactly one cell of ``vehicle`` (Eqs. 11, 12), obstacles never."""
        free = self._free_guard("i", "j")
        body = (f"exists {self.grid}{free}: {vehicle}[i][j]{prime} & "
                f"(forall {self.other} if (k, l) != (i, j): !{vehicle}[k][l]{prime})")
        return body

    def _free_guard(self, i: str, j: str, extra: str = "") -> str:
        conds = [f"({i}, {j}) != ({o[0]}, {o[1]})" for o in sorted(self.s.obstacles)]
        if extra:
            conds.insert(0, extra)
        return (" if " + " & ".join(conds)) if conds else ""

    def same(self, v: str, w: str) -> str:
        return f"(exists {self.grid}: {v}[i][j] & {w}[i][j])"

    def copy(self, target: str, source: str) -> str:
        return f"(forall {self.grid}: {target}[i][j]' <-> {source}[i][j])"

    def stay(self, vehicle: str) -> str:
        return self.copy(vehicle, vehicle)

    def _neighbour_guard(self, stay: bool) -> str:
        if self.s.rules.neighbourhood == 4:
            options = ["(k, l) = (i - 1, j)", "(k, l) = (i + 1, j)", "(k, l) = (i, j - 1)",
                       "(k, l) = (i, j + 1)"]
            if stay:
                options.insert(0, "(k, l) = (i, j)")
            text = "(" + " | ".join(options) + ")"
        else:
            text = "(k >= i - 1 & k <= i + 1 & l >= j - 1 & l <= j + 1"
            text += ")" if stay else " & (k, l) != (i, j))"
        return text

    def near(self, v: str, w: str) -> str:
        guard = self._neighbour_guard(stay=True)
        return f"(exists {self.grid}: {v}[i][j] & (exists {self.other} if {guard}: {w}[k][l]))"

    def swapped(self, v: str, w: str, pv: str, pw: str) -> str:
        guard = self._neighbour_guard(stay=False)
        return (f"(exists {self.grid}: {v}[i][j] & {pw}[i][j] & "
                f"(exists {self.other} if {guard}: {w}[k][l] & {pv}[k][l]))")

    def move(self, vehicle: str, stay: bool) -> str:
        guard = self._neighbour_guard(stay)
        targets = self._free_guard("k", "l", guard)
        return (f"forall {self.grid}: {vehicle}[i][j] -> "
                f"(exists {self.other}{targets}: {vehicle}[k][l]')")


def _header(scenario: Scenario, encoding: str) -> list[str]:
    rules = scenario.rules
    plural = "s" if len(scenario.defenders) > 1 else ""
    lines = [
        f"# Generated by mtdra from scenario '{scenario.name}' ({encoding} encoding).",
        f"# Grid {scenario.rows} x {scenario.cols}, targets "
        + ", ".join(cell_label(t) for t in scenario.targets)
        + f"; attacker starts in {cell_label(scenario.attacker)}, defender{plural} in "
        + ", ".join(cell_label(d) for d in scenario.defenders) + ".",
        f"# Rules: defender_may_stay={str(rules.defender_may_stay).lower()}, "
        f"attacker_may_stay={str(rules.attacker_may_stay).lower()}, "
        f"capture={rules.capture.value}, neighbourhood={rules.neighbourhood}; "
        f"semantics {scenario.semantics.value}.",
    ]
    if scenario.obstacles:
        lines.append("# Obstacles: " + ", ".join(cell_label(c) for c in sorted(scenario.obstacles))
                     + ".")
    return lines


def _optimal_rules(enc: _Int | _OneHot, scenario: Scenario) -> list[str]:
    """phi_a_opt (Eq. 20): in every state that is not over, the attacker's next cell is one of
    the min-max moves of the state's matrix game (``mtdra.scenario.matrix.game_key``: on an
    intermediate target that is already the next target's game). States with the same phase,
    the same attacker cell and the same set of moves are written as one rule."""
    if not scenario.optimal.enabled:
        return []
    # Here only: the matrix game needs numpy, which a spec without optimal rules does not.
    from mtdra.scenario.matrix import game_key, optimal_moves

    optimal = optimal_moves(scenario)
    cells = scenario.cells()
    groups: dict[tuple[int, Cell, tuple[Cell, ...]], list[tuple[Cell, ...]]] = {}
    for phase in range(len(scenario.targets)):
        for a in cells:
            for ds in itertools.product(cells, repeat=len(scenario.defenders)):
                key = game_key(scenario, a, ds, phase)
                if key is not None:
                    groups.setdefault((phase, a, optimal.moves[key]), []).append(ds)
    n = len(scenario.targets)
    rules: list[str] = []
    for (phase, a, moves), positions in sorted(groups.items()):
        if isinstance(enc, _Int):
            current = f"phase = {phase}"
        else:
            s = phase + 1
            current = f"t[{s}] & !t[{s + 1}]" if s < n else f"t[{n}] & !Accomplished"
        where = _positions(enc, sorted(positions))
        then = " | ".join(f"({enc.at('a', m, chr(39))})" for m in moves)
        rules.append(f"G (({current} & {enc.at('a', a)} & !caught & ({where})) -> ({then}))")
    return rules


def _positions(enc: _Int | _OneHot, positions: list[tuple[Cell, ...]]) -> str:
    """The disjunction "the defenders stand on one of ``positions``". With one defender in the
    integer encoding, cells of one row are written as column ranges, which keeps phi_a_opt
    short."""
    if isinstance(enc, _Int) and len(enc.defenders) == 1:
        (d,) = enc.defenders
        by_row: dict[int, list[int]] = {}
        for (cell,) in positions:
            by_row.setdefault(cell[0], []).append(cell[1])
        terms: list[str] = []
        for row, cols in sorted(by_row.items()):
            start = prev = cols[0]
            for col in [*cols[1:], None]:
                if col is not None and col == prev + 1:
                    prev = col
                    continue
                if start == prev:
                    terms.append(f"({d}r = {row} & {d}c = {start})")
                else:
                    terms.append(f"({d}r = {row} & {d}c >= {start} & {d}c <= {prev})")
                if col is not None:
                    start = prev = col
        return " | ".join(terms)
    return " | ".join(
        "(" + " & ".join(enc.at(d, cell) for d, cell in zip(enc.defenders, ds, strict=True))
        + ")" for ds in positions)


def _write_optimal(out: list[str], enc: _Int | _OneHot, scenario: Scenario) -> None:
    rules = _optimal_rules(enc, scenario)
    if not rules:
        return
    opt = scenario.optimal
    out.append(f"# phi_a_opt (Eq. 20): min-max moves of the matrix game of Eq. 18, alpha = "
               f"{opt.alpha:g}, beta = {opt.beta:g}; {len(rules)} rules")
    out.extend(f"guarantee phi_a_opt: {rule}" for rule in rules)


def generate(scenario: Scenario, encoding: str = "int") -> str:
    """The specification of ``scenario`` as DSL text, in the ``int`` or ``onehot`` encoding."""
    if encoding == "int":
        return generate_int(scenario)
    if encoding == "onehot":
        return generate_onehot(scenario)
    raise InputError(f"unknown encoding {encoding!r}", hint="choose int or onehot")


def _caught(enc: _Int | _OneHot, scenario: Scenario) -> str:
    terms: list[str] = []
    for d, pd in zip(enc.defenders, enc.prev_defenders, strict=True):
        match scenario.rules.capture:
            case Capture.SAME_CELL:
                terms.append(enc.same("a", d))
            case Capture.ADJACENT:
                terms.append(enc.near("a", d))
            case Capture.SWAP:
                terms.append(enc.same("a", d))
                terms.append(enc.swapped("a", d, "pa", pd))
    return " | ".join(terms)


def generate_int(scenario: Scenario) -> str:
    """The specification of ``scenario`` in the integer encoding."""
    enc = _Int(scenario)
    n = len(scenario.targets)
    swap = scenario.rules.capture is Capture.SWAP
    out = _header(scenario, "integer")
    w = out.append
    w(f"spec {scenario.name}")
    w("")
    for d in enc.defenders:
        out.extend(enc.declare("env", d))
    if swap:
        out.extend(enc.declare("env", "pa") + [x for pd in enc.prev_defenders
                                                for x in enc.declare("env", pd)])
    out.extend(enc.declare("sys", "a"))
    w(f"sys phase : 0..{n}               # targets visited so far, in order")
    w("")
    w(f"define caught := {_caught(enc, scenario)}")
    w(f"define arrived := phase = {n - 1} & {enc.at('a', scenario.targets[-1])} & !caught")
    w(f"define over := phase = {n} | arrived | caught")
    w("")
    _environment(out, enc, scenario)
    w(f"guarantee phi_a_init: {enc.at('a', scenario.attacker)} & phase = 0")
    w(f"guarantee phi_a_term: G (over -> {enc.stay('a')})")
    w(f"guarantee phi_a_rul: G (!over -> ({enc.move('a', scenario.rules.attacker_may_stay)}))")
    progress = " | ".join(f"(phase = {s} & {enc.at('a', target)} & !caught)"
                          for s, target in enumerate(scenario.targets))
    w(f"    & G (({progress}) -> phase' = phase + 1)")
    w(f"    & G (!({progress}) -> phase' = phase)")
    w(f"guarantee phi_a_obj: G F phase = {n}")
    _write_optimal(out, enc, scenario)
    return "\n".join(out) + "\n"


def _environment(out: list[str], enc: _Int | _OneHot, scenario: Scenario) -> None:
    """The assumptions (Eqs. 9, 11, 13, 15 and φd_obj), shared by both encodings."""
    w = out.append
    swap = scenario.rules.capture is Capture.SWAP
    init = [_init_cell(enc, d, start) for d, start in
            zip(enc.defenders, scenario.defenders, strict=True)]
    if swap:
        init.append(_init_cell(enc, "pa", scenario.attacker))
        init.extend(_init_cell(enc, pd, start) for pd, start in
                    zip(enc.prev_defenders, scenario.defenders, strict=True))
    w("assume phi_d_init: " + " & ".join(init))
    if isinstance(enc, _OneHot):
        w("assume phi_d_sing: G (" + ") & G (".join(enc.one(d, "'") for d in enc.defenders)
          + ")")
    w("assume phi_d_term: G (over -> " + " & ".join(enc.stay(d) for d in enc.defenders) + ")")
    for k, d in enumerate(enc.defenders):
        label = "phi_d_rul" if len(enc.defenders) == 1 else f"phi_d_rul{k + 1}"
        w(f"assume {label}: G (!over -> ({enc.move(d, scenario.rules.defender_may_stay)}))")
    if swap:
        copies = [enc.copy("pa", "a")] + [enc.copy(pd, d) for pd, d in
                                          zip(enc.prev_defenders, enc.defenders, strict=True)]
        holds = [enc.stay(v) for v in ["pa", *enc.prev_defenders]]
        # Previous cells, for swap capture; frozen once the game is over, so that a capture
        # stays a capture.
        w("assume phi_d_mem: G (!over -> (" + " & ".join(copies) + "))")
        w("    & G (over -> (" + " & ".join(holds) + "))")
    w("assume phi_d_obj: G F true")
    w("")


def _init_cell(enc: _Int | _OneHot, vehicle: str, cell: Cell) -> str:
    if isinstance(enc, _Int):
        return enc.at(vehicle, cell)
    return (f"{enc.at(vehicle, cell)} & (forall {enc.grid} if (i, j) != ({cell[0]}, {cell[1]}): "
            f"!{vehicle}[i][j])")


def generate_onehot(scenario: Scenario) -> str:
    """The specification of ``scenario`` with the paper's propositions."""
    enc = _OneHot(scenario)
    n = len(scenario.targets)
    targets = scenario.targets
    out = _header(scenario, "one-hot")
    w = out.append
    w(f"spec {scenario.name}")
    w("")
    for d in enc.defenders:
        out.extend(enc.declare("env", d))
    if scenario.rules.capture is Capture.SWAP:
        for v in ["pa", *enc.prev_defenders]:
            out.extend(enc.declare("env", v))
    out.extend(enc.declare("sys", "a"))
    w(f"sys t[1..{n}]                      # t[s]: target s is the current one or an earlier one")
    w("sys Accomplished")
    w("")
    w(f"define caught := {_caught(enc, scenario)}")
    last = enc.at("a", targets[-1])
    w(f"define arrived := t[{n}] & !Accomplished & {last} & !caught")
    w("define over := Accomplished | arrived | caught")
    w("")
    _environment(out, enc, scenario)
    flags = " & ".join(["t[1]"] + [f"!t[{s}]" for s in range(2, n + 1)])
    w(f"guarantee phi_a_init: {_init_cell(enc, 'a', scenario.attacker)}")
    w(f"    & {flags} & !Accomplished")
    w(f"guarantee phi_a_sing: G ({enc.one('a', chr(39))})")
    w(f"guarantee phi_a_term: G (over -> {enc.stay('a')})")
    w(f"guarantee phi_a_rul: G (!over -> ({enc.move('a', scenario.rules.attacker_may_stay)}))")
    w("    & G (t[1]' <-> t[1])")
    for s in range(2, n + 1):
        on_target = enc.at("a", targets[s - 2])
        w(f"    & G (t[{s}]' <-> (t[{s}] | (t[{s - 1}] & {on_target} & !caught)))")
    w(f"    & G (Accomplished' <-> (Accomplished | (t[{n}] & {last} & !caught)))")
    w("guarantee phi_a_obj: G F Accomplished")
    _write_optimal(out, enc, scenario)
    return "\n".join(out) + "\n"


LITERAL_DEFECTS = (
    "no frame conditions on t_s and Accomplished: the attacker may clear t1 at once, so the "
    "target rules never apply, or raise Accomplished early",
    "termination contradicts movement: once the game is over Eqs. 13/14 demand a stay and "
    "Eqs. 15/16 a move; when the defender is on the attacker's cell it has no legal move, so "
    "the assumptions fail and the attacker 'wins' by being caught",
    "Eq. 14 as printed forces every a_ij once Accomplished holds, contradicting Eq. 12",
    "the flags are cumulative, so t_s alone does not name the current target (Eq. 20)",
    "phi_d_obj is printed as F true; it is written here as G F true, which means the same "
    "(both are simply true)",
)


def generate_literal(scenario: Scenario) -> str:
    """The formulas as the paper prints them (Eqs. 9–17), defects included, for study.

    Only defined for the paper's own rules: one defender, both vehicles must move, same-cell
    capture, 4-neighbourhood, no obstacles.
    """
    rules = scenario.rules
    if (len(scenario.defenders) != 1 or rules.defender_may_stay or rules.attacker_may_stay
            or rules.capture is not Capture.SAME_CELL or rules.neighbourhood != 4
            or scenario.obstacles or scenario.optimal.enabled):
        raise InputError("--literal writes the paper's printed formulas, which exist only for "
                         "its rules: one defender, no staying, same-cell capture, "
                         "4-neighbourhood, no obstacles, no optimal rules")
    enc = _OneHot(scenario)
    n = len(scenario.targets)
    targets = scenario.targets
    out = _header(scenario, "literal one-hot")
    out.append("# LITERAL: the formulas exactly as printed in the paper. What is wrong with them:")
    out.extend(f"#  - {defect}" for defect in LITERAL_DEFECTS)
    out.append("# Do not use this spec to control a vehicle; `mtdra generate` writes the fixed "
               "one.")
    w = out.append
    w(f"spec {scenario.name}_literal")
    w("")
    w(f"env d[1..{scenario.rows}][1..{scenario.cols}]")
    w(f"sys a[1..{scenario.rows}][1..{scenario.cols}]")
    w(f"sys t[1..{n}]")
    w("sys Accomplished")
    w("")
    w(f"assume phi_d_init: {_init_cell(enc, 'd', scenario.defenders[0])}")
    w(f"assume phi_d_sing: G ({enc.one('d', chr(39))})")
    w(f"assume phi_d_term: G (forall {enc.grid}: ((Accomplished | a[i][j]) & d[i][j]) -> d[i][j]')")
    w(f"assume phi_d_rul: G ({enc.move('d', stay=False)})")
    w("assume phi_d_obj: G F true")
    w("")
    flags = " & ".join(["t[1]"] + [f"!t[{s}]" for s in range(2, n + 1)])
    w(f"guarantee phi_a_init: {_init_cell(enc, 'a', scenario.attacker)}")
    w(f"    & {flags} & !Accomplished")
    w(f"guarantee phi_a_sing: G ({enc.one('a', chr(39))})")
    w(f"guarantee phi_a_term: G (forall {enc.grid}: (Accomplished | (d[i][j] & a[i][j])) -> "
      "a[i][j]')")
    w(f"guarantee phi_a_rul: G ({enc.move('a', stay=False)})")
    for s in range(1, n + 1):
        now = " & ".join([f"t[{q}]" for q in range(1, s + 1)]
                         + [f"!t[{q}]" for q in range(s + 1, n + 1)])
        then = f"t[{s + 1}]'" if s < n else "Accomplished'"
        w(f"    & G (({enc.at('a', targets[s - 1])} & {now}) -> {then})")
    reach = enc.at("a", targets[-1])
    for target in reversed(targets[:-1]):
        reach = f"{enc.at('a', target)} & F ({reach})"
    w(f"guarantee phi_a_obj: F ({reach})")
    return "\n".join(out) + "\n"
