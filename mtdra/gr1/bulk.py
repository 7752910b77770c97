"""Explicit strategy extraction in bulk, with numpy arrays, for large strategies.

``mtdra.gr1.extraction.walk`` lists a strategy in plain Python, which is the faster way for a
small one (no numpy to import); for a large one, :func:`extract_table` builds the same
strategy in three bulk steps on arrays:

1. the states the strategy reaches, for each goal memory, and the transitions it takes from them
   (``mtdra.gr1.moves.chosen_transitions``, a symbolic breadth-first search);
2. every chosen transition at once: their BDD is copied into arrays, and its satisfying
   assignments are expanded level by level, each carrying the packed codes of its source
   state, its inputs and its target state;
3. the numbering of the file's format (``mtdra.strategy.breadth_first``: breadth first from
   the sorted initial states, the successors of a state by ascending inputs), computed on those
   arrays one layer at a time.

The result is byte for byte the strategy of the walk (the tests compare them). It applies
when a state's values and memory fit in 62 bits; :func:`extract_table` returns None otherwise,
and the walk is used. ``mtdra.gr1.pipeline`` chooses between the two.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from mtdra.gr1.moves import OUTSIDE_THE_GAME, KeyLayout, Moves
from mtdra.output import write_chunks
from mtdra.strategy import (
    ExplicitStrategy,
    StrategyState,
    StrategyTransition,
    item_blocks,
    item_templates,
    json_chunks,
)
from mtdra.symbolic import Manager, Node, node_lists

Ints = npt.NDArray[np.int64]

KEY_BITS = 62
"""A state's packed values and memory must fit in this many bits (int64, kept non-negative)."""


@dataclass(frozen=True)
class StrategyTable:
    """An explicit strategy as arrays: ``values[k]`` the values of state k in spec order
    (booleans as 0/1), ``memory[k]`` its memory; transition t goes from ``source[t]`` on the
    inputs ``inputs[t]`` (environment variables in spec order) to ``target[t]``. ``header`` is
    the strategy without states and transitions (its initial states included)."""

    header: ExplicitStrategy
    values: Ints
    memory: Ints
    source: Ints
    inputs: Ints
    target: Ints

    @property
    def state_count(self) -> int:
        return len(self.memory)

    @property
    def transition_count(self) -> int:
        return len(self.source)

    @property
    def env_columns(self) -> list[int]:
        """The positions of the environment's variables among all variables."""
        return [k for k, v in enumerate(self.header.variables) if v.owner == "env"]

    def to_explicit(self) -> ExplicitStrategy:
        """The same strategy as an ``ExplicitStrategy`` (one object per state and transition)."""
        variables = self.header.variables
        env = self.env_columns
        flags = [v.is_bool for v in variables]
        states = tuple(
            StrategyState(k, _typed(row, flags), memory)
            for k, (row, memory) in enumerate(zip(self.values.tolist(), self.memory.tolist(),
                                                  strict=True)))
        env_flags = [flags[k] for k in env]
        transitions = tuple(
            StrategyTransition(source, _typed(row, env_flags), target)
            for source, row, target in zip(self.source.tolist(), self.inputs.tolist(),
                                           self.target.tolist(), strict=True))
        h = self.header
        return ExplicitStrategy(h.spec_name, h.spec_filename, h.spec_text, h.semantics, h.init,
                                h.variables, h.goals, h.initial, states, transitions)

    def json_chunks(self) -> Iterator[str]:
        """``strategy.json`` in pieces, byte for byte ``self.to_explicit().to_json()``."""
        head = self.header.head()
        state_item, move_item = item_templates(self.header.variables)
        flags = [v.is_bool for v in self.header.variables]
        env_flags = [flags[k] for k in self.env_columns]
        ids = np.arange(self.state_count, dtype=np.int64)
        states = item_blocks(state_item, self.state_count,
                             _rows([ids, *self.values.T, self.memory], [False, *flags, False]))
        moves = item_blocks(move_item, self.transition_count,
                            _rows([self.source, *self.inputs.T, self.target],
                                  [False, *env_flags, False]))
        return json_chunks(head, states, moves)

    def write(self, path: str | os.PathLike[str],
              progress: Callable[[int], None] | None = None) -> None:
        """Write the strategy file to ``path`` atomically, a piece at a time.
        ``progress`` is called with the bytes written so far."""
        write_chunks(path, self.json_chunks(), progress)


def _typed(row: list[int], flags: list[bool]) -> tuple[bool | int, ...]:
    return tuple(bool(value) if flag else value for value, flag in zip(row, flags, strict=True))


def _rows(columns: list[Ints], flags: list[bool]) -> Callable[[int, int], list[object]]:
    """The values of items start..stop-1 from ``columns`` (booleans as true/false), item after
    item, for ``item_blocks``: laid out row after row in an object array, where numpy makes
    Python ints of the integers."""

    def values(start: int, stop: int) -> list[object]:
        table = np.empty((stop - start, len(columns)), dtype=object)
        for k, (column, flag) in enumerate(zip(columns, flags, strict=True)):
            part = column[start:stop]
            table[:, k] = np.where(part != 0, "true", "false") if flag else part
        flat: list[object] = table.ravel().tolist()
        return flat

    return values


def _inputs(layout: KeyLayout, targets: Ints) -> Ints:
    """The packed inputs of transitions from their target keys (as ``KeyLayout.decoder`` packs
    them for one key)."""
    packed = np.zeros(len(targets), np.int64)
    for k, at in layout.input_offsets.items():
        mask = (1 << layout.variables[k].bits) - 1
        packed |= ((targets >> layout.offsets[k]) & mask) << at
    return packed


def _decode(layout: KeyLayout, keys: Ints) -> tuple[Ints, Ints]:
    """The values (one column per variable) and memories of packed state keys."""
    columns = []
    for variable, offset in zip(layout.variables, layout.offsets, strict=True):
        mask = (1 << variable.bits) - 1
        columns.append(((keys >> offset) & mask) + variable.lo)
    values = np.stack(columns, axis=1) if columns else np.zeros((len(keys), 0), np.int64)
    return values, keys >> layout.memory_offset


def extract_table(moves: Moves) -> StrategyTable | None:
    """The explicit strategy of ``moves`` as arrays (see the module docstring), or None where
    a state's key does not fit in KEY_BITS."""
    layout = moves.layout
    if layout.bits > KEY_BITS:
        return None
    split = layout.memory_offset
    low = (1 << split) - 1
    weights = {digit: (w >> split, w & low) for digit, w in layout.weights.items()}
    pieces = []
    for j, part, memory in moves.parts:
        source, target = _assignments(moves.manager, part, weights)
        pieces.append((source | (j << split), _inputs(layout, target),
                       target | (memory << split)))
    source = np.concatenate([p[0] for p in pieces])
    inputs = np.concatenate([p[1] for p in pieces])
    target = np.concatenate([p[2] for p in pieces])
    state_keys, initial, source_ids, target_ids = _number(
        source, inputs, target, list(moves.start_keys))
    state_values, state_memory = _decode(layout, state_keys)
    return StrategyTable(replace(moves.header, initial=initial), state_values, state_memory,
                         source_ids, state_values[target_ids][:, sorted(layout.input_offsets)],
                         target_ids)


def _assignments(m: Manager, relation: Node, weights: dict[str, tuple[int, int]]
                 ) -> tuple[Ints, Ints]:
    """Every satisfying assignment of ``relation`` over the digits of ``weights``, as two
    packed codes each (source key, target key), in no particular order."""
    empty = np.zeros(0, np.int64)
    if relation == m.false:
        return empty, empty
    level, low, high, root = _arrays(m, relation)
    edges = np.array([root], np.int64)
    source, target = np.zeros(1, np.int64), np.zeros(1, np.int64)
    for digit, (w_source, w_target) in sorted(
            weights.items(), key=lambda item: m.level_of_var(item[0])):
        at = m.level_of_var(digit)
        nodes = edges >> 1
        parity = edges & 1
        tested = level[nodes] == at
        zero = np.where(tested, low[nodes] ^ parity, edges)
        one = np.where(tested, high[nodes] ^ parity, edges)
        keep0, keep1 = zero != 1, one != 1  # edge 1 is the false constant
        edges = np.concatenate([zero[keep0], one[keep1]])
        source = np.concatenate([source[keep0], source[keep1] + w_source])
        target = np.concatenate([target[keep0], target[keep1] + w_target])
    if np.any(edges != 0):
        raise RuntimeError(OUTSIDE_THE_GAME)
    return source, target


def _arrays(m: Manager, root: Node) -> tuple[Ints, Ints, Ints, int]:
    """The BDD of ``root`` as arrays (see ``mtdra.symbolic.node_lists``)."""
    levels, lows, highs, edge = node_lists(m, root)
    return (np.array(levels, np.int64), np.array(lows, np.int64), np.array(highs, np.int64),
            edge)


def _number(source: Ints, inputs: Ints, target: Ints, starts: list[int]
            ) -> tuple[Ints, tuple[int, ...], Ints, Ints]:
    """The file's numbering of the transitions ``source -> target`` on ``inputs`` (packed
    codes): breadth first from ``starts`` in their order, the transitions of a state by
    ascending inputs, a new state numbered when first met. Returns the state keys by number,
    the numbers of ``starts`` (each once), and the sources and targets of the transitions in
    file order (by source, then inputs)."""
    # Sort the transitions by (source, inputs): one sort of a combined code where it fits.
    span = int(inputs.max()) + 1 if len(inputs) else 1
    if len(source) and int(source.max()) < (1 << 62) // span:
        order = np.argsort(source * span + inputs)
    else:
        order = np.lexsort((inputs, source))
    source, target = source[order], target[order]
    # The states are the sources, plus the targets without transitions (dead ends) and the
    # starts; all sorted, so that a key's index is found by bisection.
    firsts = np.flatnonzero(np.diff(source, prepend=-1)) if len(source) else source
    keys = source[firsts]
    others = np.concatenate([target, np.array(starts, np.int64)])
    missing = others[~_members(others, keys)]
    if len(missing):
        keys = np.unique(np.concatenate([keys, missing]))
    s_index = np.searchsorted(keys, source)
    t_index = np.searchsorted(keys, target)
    bounds = np.searchsorted(s_index, np.arange(len(keys) + 1))
    ids = np.full(len(keys), -1, np.int64)
    frontier = _first_seen(np.searchsorted(keys, np.array(starts, np.int64)))
    ids[frontier] = np.arange(len(frontier))
    initial = tuple(range(len(frontier)))
    count = len(frontier)
    layers = []
    while len(frontier):
        begin, counts = bounds[frontier], bounds[frontier + 1] - bounds[frontier]
        # The transitions of the frontier's states, state after state.
        offsets = np.repeat(begin - np.cumsum(counts) + counts, counts) + np.arange(counts.sum())
        layers.append(offsets)
        successors = t_index[offsets]
        fresh = _first_seen(successors[ids[successors] < 0])
        ids[fresh] = np.arange(count, count + len(fresh))
        count += len(fresh)
        frontier = fresh
    if count != len(keys):
        raise RuntimeError("internal error: a reached state is not reached from the start")
    edges = np.concatenate(layers) if layers else np.zeros(0, np.int64)
    by_id = np.empty_like(ids)
    by_id[ids] = np.arange(len(ids))
    return keys[by_id], initial, ids[s_index[edges]], ids[t_index[edges]]


def _members(items: Ints, sorted_keys: Ints) -> npt.NDArray[np.bool_]:
    """Which of ``items`` are in ``sorted_keys``."""
    if not len(sorted_keys):
        return np.zeros(len(items), bool)
    at = np.minimum(np.searchsorted(sorted_keys, items), len(sorted_keys) - 1)
    found: npt.NDArray[np.bool_] = sorted_keys[at] == items
    return found


def _first_seen(items: Ints) -> Ints:
    """The distinct elements of ``items`` in the order of their first occurrence."""
    distinct, first = np.unique(items, return_index=True)
    return distinct[np.argsort(first)]
