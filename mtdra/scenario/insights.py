"""Facts about a scenario that explain verdicts, stated only where they follow for certain.

* Parity: on a 4-neighbour grid the colour ``(i + j) mod 2`` of a vehicle flips on every move.
  If both vehicles must move every step, their colours keep their initial relation: starting
  on different colours they never share a cell (same-cell capture impossible, the avoid part
  is vacuous), starting on the same colour they are never on adjacent cells (so a swap, which
  needs adjacent cells, cannot happen).
* Camping: when the defender may stay, it can walk to a target and wait there. If it reaches
  target s no later than the earliest step at which the attacker can stand on it (visiting the
  earlier targets in order first), the attacker can never visit it uncaught: the scenario is
  unrealizable whatever the semantics.
* The number of position tuples reachable from the starts under the movement rules.
"""

from __future__ import annotations

from collections import deque

from mtdra.scenario.model import Capture, Cell, Scenario, cell_label


def distances(scenario: Scenario, start: Cell) -> dict[Cell, int]:
    """Shortest number of moves from ``start`` to every free cell it can reach."""
    dist = {start: 0}
    queue = deque([start])
    while queue:
        cell = queue.popleft()
        for nxt in scenario.neighbours(cell, stay=False):
            if nxt not in dist:
                dist[nxt] = dist[cell] + 1
                queue.append(nxt)
    return dist


def _colour(cell: Cell) -> int:
    return (cell[0] + cell[1]) % 2


def parity_facts(scenario: Scenario) -> list[str]:
    rules = scenario.rules
    if rules.neighbourhood != 4 or rules.defender_may_stay or rules.attacker_may_stay:
        return []
    facts: list[str] = []
    for k, d in enumerate(scenario.defenders):
        who = "the defender" if len(scenario.defenders) == 1 else f"defender {k + 1}"
        if _colour(d) != _colour(scenario.attacker):
            text = (f"parity: both vehicles must move on a 4-neighbour grid and start on cells of "
                    f"different colour ({cell_label(scenario.attacker)}, {cell_label(d)}), so "
                    f"{who} can never stand on the attacker's cell")
            if rules.capture is Capture.SAME_CELL:
                text += "; with same-cell capture the avoid part is vacuous"
            facts.append(text)
        else:
            text = (f"parity: both vehicles must move on a 4-neighbour grid and start on cells of "
                    f"the same colour, so {who} is never on a cell next to the attacker")
            if rules.capture is Capture.SWAP:
                text += "; a swap cannot happen and swap capture is same-cell capture"
            facts.append(text)
    return facts


def camping_facts(scenario: Scenario) -> list[str]:
    if not scenario.rules.defender_may_stay:
        return []
    facts: list[str] = []
    arrival = 0
    here = scenario.attacker
    for s, target in enumerate(scenario.targets, start=1):
        leg = distances(scenario, here).get(target)
        if leg is None:
            facts.append(f"the attacker cannot reach target {s} ({cell_label(target)}) at all")
            return facts
        arrival += leg
        here = target
        for k, d in enumerate(scenario.defenders):
            reach = distances(scenario, d).get(target)
            if reach is not None and reach <= arrival:
                who = "the defender" if len(scenario.defenders) == 1 else f"defender {k + 1}"
                facts.append(
                    f"camping: {who} may stay and reaches target {s} ({cell_label(target)}) in "
                    f"{reach} moves; the attacker needs at least {arrival} moves to stand there "
                    f"after the earlier targets, so {who} can wait on it: unrealizable")
                return facts
    return facts


def reachable_positions(scenario: Scenario, limit: int = 2_000_000) -> int | None:
    """Position tuples (attacker, defenders) reachable from the starts; None beyond ``limit``."""
    start = (scenario.attacker, *scenario.defenders)
    seen = {start}
    queue = deque([start])
    rules = scenario.rules
    while queue:
        a, *ds = queue.popleft()
        options = [scenario.neighbours(a, stay=rules.attacker_may_stay)]
        options += [scenario.neighbours(d, stay=rules.defender_may_stay) for d in ds]
        combos: list[tuple[Cell, ...]] = [()]
        for choice in options:
            combos = [(*c, x) for c in combos for x in choice]
        for combo in combos:
            if combo not in seen:
                seen.add(combo)
                if len(seen) > limit:
                    return None
                queue.append(combo)
    return len(seen)


def explain(scenario: Scenario) -> list[str]:
    facts = parity_facts(scenario) + camping_facts(scenario)
    count = reachable_positions(scenario)
    total = len(scenario.cells()) ** (1 + len(scenario.defenders))
    if count is None:
        facts.append("reachable position tuples: more than 2,000,000")
    else:
        facts.append(f"reachable position tuples (attacker, defenders) under the movement rules: "
                     f"{count} of {total}")
    return facts
