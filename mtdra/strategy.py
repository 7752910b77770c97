"""An explicit finite-state strategy and its JSON form, ``strategy.json`` version 1.

The model knows nothing of BDDs. A state is a full valuation of the specification's variables
plus the index of the system goal being pursued (``memory``); from each state there is one
transition per legal next valuation of the environment variables, leading to the state that
holds the system's answer. Under Moore semantics all transitions leaving one state agree on the
system variables' values.

The JSON form is fixed by the project and validated by
``mtdra/schema/strategy.schema.json``: keys in the documented order, ``indent=1``, a trailing
newline, ids in breadth-first order from the sorted initial states, transitions sorted by
(from, inputs). :meth:`ExplicitStrategy.to_json` is deterministic: equal strategies give
byte-identical text.
"""

from __future__ import annotations

import json
import os
from collections import deque
from collections.abc import Callable, Hashable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from itertools import chain
from typing import Any, TypeVar

from mtdra.output import write_chunks
from mtdra.spec.gr1spec import Variable

FORMAT = "mtdra-strategy"
VERSION = 1

Value = bool | int


@dataclass(frozen=True, slots=True)
class StrategyVariable:
    """A variable as recorded in a strategy: ``owner`` is "env" or "sys"."""

    name: str
    owner: str
    is_bool: bool
    lo: int = 0
    hi: int = 1
    auxiliary: bool = False

    @staticmethod
    def of(variable: Variable) -> StrategyVariable:
        """The record of a specification variable."""
        return StrategyVariable(name=variable.name, owner=variable.owner.value,
                                is_bool=variable.is_bool, lo=variable.lo, hi=variable.hi,
                                auxiliary=variable.auxiliary)

    def to_dict(self) -> dict[str, Any]:
        if self.is_bool:
            return {"name": self.name, "owner": self.owner, "type": "bool",
                    "auxiliary": self.auxiliary}
        return {"name": self.name, "owner": self.owner, "type": "int", "lo": self.lo,
                "hi": self.hi, "auxiliary": self.auxiliary}


Key = TypeVar("Key", bound=Hashable)


def breadth_first(starts: Iterable[Key], successors: Callable[[Key], Iterable[Key]]
                  ) -> dict[Key, int]:
    """The numbering of ``strategy.json``: the states reachable from ``starts``, numbered in
    the order a breadth-first search meets them, ``starts`` first in their order (each once),
    then the successors of each state in the order ``successors`` gives them. The dict lists
    the states in number order. Every writer of an explicit strategy or counterstrategy numbers
    its states so (the bulk extraction on arrays, in the same order), which makes equal
    strategies give byte-identical files."""
    numbering: dict[Key, int] = {}
    queue: deque[Key] = deque()
    for start in starts:
        if start not in numbering:
            numbering[start] = len(numbering)
            queue.append(start)
    while queue:
        for target in successors(queue.popleft()):
            if target not in numbering:
                numbering[target] = len(numbering)
                queue.append(target)
    return numbering


@dataclass(frozen=True, slots=True)
class StrategyState:
    """``values`` lists every variable's value in variable order."""

    id: int
    values: tuple[Value, ...]
    memory: int


@dataclass(frozen=True, slots=True)
class StrategyTransition:
    """``inputs`` lists the environment variables' next values in variable order."""

    source: int
    inputs: tuple[Value, ...]
    target: int


@dataclass(frozen=True, slots=True)
class ExplicitStrategy:
    """A complete explicit strategy; see the module docstring for the meaning of each part."""

    spec_name: str | None
    spec_filename: str | None
    spec_text: str
    semantics: str
    init: str
    variables: tuple[StrategyVariable, ...]
    goals: tuple[str | None, ...]
    initial: tuple[int, ...]
    states: tuple[StrategyState, ...]
    transitions: tuple[StrategyTransition, ...]

    def to_explicit(self) -> ExplicitStrategy:
        """The strategy itself (a ``StrategyTable`` of the bulk listing converts to one)."""
        return self

    @property
    def env_variables(self) -> tuple[StrategyVariable, ...]:
        return tuple(v for v in self.variables if v.owner == "env")

    @property
    def state_count(self) -> int:
        return len(self.states)

    @property
    def transition_count(self) -> int:
        return len(self.transitions)

    def to_dict(self) -> dict[str, Any]:
        """The JSON object, keys in the documented order."""
        names = [v.name for v in self.variables]
        env_names = [v.name for v in self.env_variables]
        return self.head() | {
            "states": [
                {"id": s.id, "values": dict(zip(names, s.values, strict=True)),
                 "memory": s.memory}
                for s in self.states
            ],
            "transitions": [
                {"from": t.source, "inputs": dict(zip(env_names, t.inputs, strict=True)),
                 "to": t.target}
                for t in self.transitions
            ],
        }

    def head(self) -> dict[str, Any]:
        """The JSON object without its last two keys, the states and the transitions."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "spec": {"name": self.spec_name, "filename": self.spec_filename,
                     "text": self.spec_text},
            "semantics": self.semantics,
            "init": self.init,
            "variables": [v.to_dict() for v in self.variables],
            "goals": [{"index": k, "name": name} for k, name in enumerate(self.goals)],
            "initial": list(self.initial),
        }

    def to_json(self) -> str:
        """``strategy.json`` text: ``indent=1``, keys in order, trailing newline.

        Byte for byte what ``json.dumps(self.to_dict(), indent=1)`` writes, but the states and
        transitions (most of a large file) are laid out here: with ``indent`` set, the json
        module falls back to its pure Python encoder, which is several times slower on a large
        strategy.
        """
        return "".join(self.json_chunks())

    def json_chunks(self) -> Iterator[str]:
        """:meth:`to_json` in pieces, so that a large file need not be held in memory whole."""
        state_item, move_item = item_templates(self.variables)
        flags = [False, *(v.is_bool for v in self.variables), False]
        env_flags = [False, *(v.is_bool for v in self.env_variables), False]

        def states(start: int, stop: int) -> list[Value | str]:
            part = self.states[start:stop]
            return _item_values([s.id for s in part], [s.values for s in part],
                                [s.memory for s in part], flags)

        def moves(start: int, stop: int) -> list[Value | str]:
            part = self.transitions[start:stop]
            return _item_values([t.source for t in part], [t.inputs for t in part],
                                [t.target for t in part], env_flags)

        return json_chunks(self.head(), item_blocks(state_item, len(self.states), states),
                           item_blocks(move_item, len(self.transitions), moves))

    def write(self, path: str | os.PathLike[str],
              progress: Callable[[int], None] | None = None) -> None:
        """Write :meth:`to_json` to ``path`` atomically (a temporary file, then a rename).
        ``progress`` is called with the bytes written so far."""
        write_chunks(path, self.json_chunks(), progress)


def json_chunks(head: dict[str, Any], states: Iterable[str],
                transitions: Iterable[str]) -> Iterator[str]:
    """The text of a strategy file in pieces: ``head`` is its object without the states and
    transitions, which come as blocks of items already laid out (at two spaces, joined by
    ``",\n"``, no block empty), in order. Byte for byte ``json.dumps(indent=1)``."""
    fields = [f" {json.dumps(key)}: " + json.dumps(value, indent=1).replace("\n", "\n ")
              for key, value in head.items()]
    yield "{\n" + ",\n".join(fields)
    for name, blocks in (("states", states), ("transitions", transitions)):
        opened = False
        for block in blocks:
            yield (",\n" if opened else f',\n "{name}": [\n') + block
            opened = True
        yield "\n ]" if opened else f',\n "{name}": []'
    yield "\n}\n"


def item_templates(variables: Sequence[StrategyVariable]) -> tuple[str, str]:
    """The ``%`` templates of a state item (id, the values, memory) and of a transition item
    (from, the inputs, to) of a strategy of ``variables``, as the file lays them out:
    integers go in with ``%d``, booleans as the words true and false with ``%s``."""
    names = [json.dumps(v.name) for v in variables]
    marks = ["%s" if v.is_bool else "%d" for v in variables]
    env = [k for k, v in enumerate(variables) if v.owner == "env"]
    state_item = ('  {\n   "id": %d,\n   "values": ' + _object_template(names, marks)
                  + ',\n   "memory": %d\n  }')
    move_item = ('  {\n   "from": %d,\n   "inputs": '
                 + _object_template([names[k] for k in env], [marks[k] for k in env])
                 + ',\n   "to": %d\n  }')
    return state_item, move_item


CHUNK = 50_000
"""Items laid out per piece of a written strategy file."""


def item_blocks(template: str, count: int,
                values: Callable[[int, int], Sequence[Any]]) -> Iterator[str]:
    """The ``count`` items of ``template`` joined by ``",\n"``, in blocks of at most CHUNK;
    ``values(start, stop)`` gives the values of items start..stop-1, item after item.

    Each block is one ``%`` of the template repeated, which is faster than one ``%`` per item:
    formatting the items is most of the time spent writing a large strategy file."""
    repeated: dict[int, str] = {}
    for start in range(0, count, CHUNK):
        size = min(CHUNK, count - start)
        if size not in repeated:
            repeated[size] = ",\n".join([template] * size)
        yield repeated[size] % tuple(values(start, start + size))


def _item_values(first: list[int], values: list[tuple[Value, ...]], last: list[int],
                 flags: list[bool]) -> list[Value | str]:
    """The values of items (a number, the values, a number) one item after another, for
    ``item_blocks``; the booleans (``flags``) as the words true and false. Made column by
    column, which is several times faster than item by item."""
    columns: list[Sequence[Value | str]] = [first, *zip(*values, strict=True), last]
    for k, flag in enumerate(flags):
        if flag:
            columns[k] = ["true" if v else "false" for v in columns[k]]
    return list(chain.from_iterable(zip(*columns, strict=True)))


def _object_template(keys: list[str], placeholders: list[str]) -> str:
    """A JSON object of (already quoted) keys, with the ``%`` placeholders in place of the
    values (and any ``%`` of a key doubled), as ``json.dumps(indent=1)`` lays it out at four
    spaces of indentation."""
    if not keys:
        return "{}"
    items = ",\n".join(f"    {key.replace('%', '%%')}: {mark}"
                        for key, mark in zip(keys, placeholders, strict=True))
    return "{\n" + items + "\n   }"
