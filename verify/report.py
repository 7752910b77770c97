"""The verifier's verdict: ok, or a counterexample printable as a table and as JSON.

A counterexample is a trace of strategy states. ``stem`` starts at an initial state (step 0).
For a liveness violation ``cycle`` continues the stem and ends back at the stem's last state,
so ``stem + cycle`` repeated forever is a play of the strategy against some environment that
meets every assumption and misses a guarantee. ``inputs`` is an environment move that the
trace's last state leaves unanswered (a dead end), or an initial environment valuation no
initial state covers.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from mtdra.formats.values import Value, format_value

Pairs = tuple[tuple[str, Value], ...]


class ViolationKind(Enum):
    INIT = "init"
    DEAD_END = "dead-end"
    SAFETY = "safety"
    MOORE = "moore"
    LIVENESS = "liveness"


@dataclass(frozen=True)
class TraceStep:
    state: int
    memory: int
    values: Pairs

    def to_json(self, step: int) -> dict[str, object]:
        return {
            "step": step,
            "state": self.state,
            "memory": self.memory,
            "values": dict(self.values),
        }


@dataclass(frozen=True)
class Counterexample:
    kind: ViolationKind
    part: str | None
    """The violated part as messages name it (``mutex``, ``guarantee #2 (line 7)``), if any."""
    step: int | None
    """The step at which the violation shows (None for a liveness violation)."""
    message: str
    stem: tuple[TraceStep, ...]
    cycle: tuple[TraceStep, ...] = ()
    inputs: Pairs | None = None

    def table(self) -> str:
        """The trace as an aligned text table, one row per step."""
        names = _column_names(self)
        header = ["step", "state", "memory", *names]
        rows: list[list[str]] = []
        marks: dict[int, str] = {}
        for number, step in enumerate(self.stem):
            rows.append(_row(number, step, names))
        if self.cycle:
            entry = len(self.stem) - 1
            marks[len(rows)] = f"-- cycle: the steps below return to step {entry}, forever --"
            for number, step in enumerate(self.cycle, start=len(self.stem)):
                rows.append(_row(number, step, names))
        if self.inputs is not None:
            inputs = dict(self.inputs)
            label = "env moves" if self.stem else "env starts"
            rows.append(
                [str(len(self.stem)), "-", "-",
                 *(format_value(inputs[n]) if n in inputs else "" for n in names)]
            )
            marks[len(rows) - 1] = f"-- {label} (below); the strategy has no answer --"
        widths = [max(len(r[c]) for r in [header, *rows]) for c in range(len(header))]

        def line(cells: list[str]) -> str:
            return "  ".join(cell.ljust(width) for cell, width in zip(cells, widths, strict=True))

        out = [line(header).rstrip()]
        for k, row in enumerate(rows):
            if k in marks:
                out.append(marks[k])
            out.append(line(row).rstrip())
        return "\n".join(out)

    def to_json(self) -> dict[str, object]:
        return {
            "verdict": "violated",
            "kind": self.kind.value,
            "part": self.part,
            "step": self.step,
            "message": self.message,
            "stem": [s.to_json(k) for k, s in enumerate(self.stem)],
            "cycle": [s.to_json(k) for k, s in enumerate(self.cycle, start=len(self.stem))],
            "inputs": None if self.inputs is None else dict(self.inputs),
        }


@dataclass(frozen=True)
class CheckResult:
    """``ok`` is True when the strategy is verified; otherwise ``counterexample`` says why."""

    counterexample: Counterexample | None
    states: int
    """Reachable strategy states examined."""
    transitions: int
    """Product transitions examined (strategy transitions for legal environment moves)."""
    semantics: str
    init: str

    @property
    def ok(self) -> bool:
        return self.counterexample is None

    def report(self) -> str:
        """``verified: ...`` or ``violated: <message>`` followed by the trace table."""
        if self.counterexample is None:
            return (
                f"verified: {self.states} states, {self.transitions} transitions "
                f"({self.semantics}, init {self.init})"
            )
        cex = self.counterexample
        return f"violated: {cex.message}\n{cex.table()}"

    def to_json(self) -> dict[str, object]:
        base: dict[str, object] = {
            "semantics": self.semantics,
            "init": self.init,
            "states": self.states,
            "transitions": self.transitions,
        }
        if self.counterexample is None:
            return {"verdict": "verified", **base}
        return {**self.counterexample.to_json(), **base}


def _column_names(cex: Counterexample) -> list[str]:
    steps = [*cex.stem, *cex.cycle]
    if steps:
        return [name for name, _ in steps[0].values]
    return [name for name, _ in cex.inputs or ()]


def _row(number: int, step: TraceStep, names: list[str]) -> list[str]:
    values = dict(step.values)
    return [str(number), str(step.state), str(step.memory),
            *(format_value(values[n]) for n in names)]
