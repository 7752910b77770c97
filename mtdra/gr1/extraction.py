"""The explicit strategy listed in plain Python, from the moves of ``mtdra.gr1.moves``.

This is the listing for small strategies and the reference of the bulk listing on arrays
(``mtdra.gr1.bulk``), which gives the same file; it needs no numpy.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

from mtdra.gr1.moves import OUTSIDE_THE_GAME, Decoded, KeyLayout, Moves, chosen_moves
from mtdra.gr1.solver import Solution
from mtdra.strategy import ExplicitStrategy, StrategyState, StrategyTransition, breadth_first
from mtdra.symbolic import Manager, Node, node_lists


def extract(solution: Solution) -> ExplicitStrategy:
    """The explicit strategy of a realizable, complete Solution (see :func:`walk`). Raises
    ``ValueError`` if the solution is not realizable or was stopped early."""
    return walk(chosen_moves(solution))


def walk(moves: Moves) -> ExplicitStrategy:
    """The explicit strategy of ``moves``, listed in plain Python.

    How: each transition is one satisfying assignment of the BDDs of ``moves.parts``, listed
    at once by :func:`minterms` as packed keys (:class:`KeyLayout`). The states are then
    numbered in the file's order (:func:`mtdra.strategy.breadth_first`): breadth first from
    the initial states, the successors of a state by ascending inputs.
    """
    layout = moves.layout
    decode = decoder(layout)
    split = layout.memory_offset
    low = (1 << split) - 1
    # What a target key (without memory) decodes to, once per key.
    targets: dict[int, Decoded] = {}
    # The moves of each state (its key with its memory): (packed inputs, target key with
    # memory, the inputs).
    listed: dict[int, list[tuple[int, int, tuple[bool | int, ...]]]] = {}
    for j, part, memory in moves.parts:
        for code in minterms(moves.manager, part, layout.weights):
            target = code & low
            decoded = targets.get(target)
            if decoded is None:
                decoded = targets[target] = decode(target)
            listed.setdefault((code >> split) | (j << split), []).append(
                (decoded[0], target | (memory << split), decoded[2]))
    for outgoing in listed.values():
        outgoing.sort()  # by packed inputs: the file's order of a state's transitions
    ids = breadth_first(moves.start_keys,
                        lambda key: [target for _, target, _ in listed.get(key, ())])
    initial = tuple(dict.fromkeys(ids[key] for key in moves.start_keys))
    transitions = tuple(StrategyTransition(number, inputs, ids[target])
                        for source, number in ids.items()
                        for _, target, inputs in listed.get(source, ()))
    # Every state but the initial ones was met as a target, and decoded then.
    states = tuple(
        StrategyState(k, (targets.get(key & low) or decode(key & low))[1], key >> split)
        for key, k in ids.items())
    return replace(moves.header, initial=initial, states=states, transitions=transitions)


def decoder(layout: KeyLayout) -> Callable[[int], Decoded]:
    """A function of a state key: its packed environment values, its values in spec order
    and the environment's among them (the inputs of a transition into the state)."""
    fields = [(offset, (1 << v.bits) - 1, v.lo, v.is_bool)
              for v, offset in zip(layout.variables, layout.offsets, strict=True)]
    env = list(layout.input_offsets)
    moves = [(layout.offsets[k], (1 << layout.variables[k].bits) - 1, at)
             for k, at in layout.input_offsets.items()]

    def decode(key: int) -> Decoded:
        values = tuple(bool(key >> offset & mask) if is_bool else lo + (key >> offset & mask)
                       for offset, mask, lo, is_bool in fields)
        packed = 0
        for offset, mask, at in moves:
            packed |= (key >> offset & mask) << at
        return packed, values, tuple(values[k] for k in env)

    return decode


def minterms(m: Manager, root: Node, weights: Mapping[str, int]) -> list[int]:
    """Every satisfying assignment of ``root`` over the BDD variables of ``weights``, each as
    the sum of the weights of its variables at 1, in no particular order.

    The list of a node is made once for each digit it is reached at (its BDD is copied into
    lists first, as ``mtdra.gr1.bulk`` does), so the work is about the size of the answer
    times the few nodes that share each of its suffixes. Raises ``RuntimeError`` if ``root``
    depends on a variable outside ``weights``."""
    if root == m.false:
        return []
    levels, lows, highs, start = node_lists(m, root)
    digits = sorted(weights, key=m.level_of_var)
    position = {m.level_of_var(d): k for k, d in enumerate(digits)}
    weight = [weights[d] for d in digits]
    last = len(digits)
    done: dict[tuple[int, int], list[int]] = {}
    # An edge is 2 * node + c (see node_lists); edge 0 is true, edge 1 false.
    todo = [(start, 0)]
    while todo:
        edge, k = todo[-1]
        if (edge, k) in done:
            todo.pop()
            continue
        node = edge >> 1
        if edge == 1:
            done[(edge, k)] = []
        elif k == last:
            if edge != 0:
                raise RuntimeError(OUTSIDE_THE_GAME)
            done[(edge, k)] = [0]
        else:
            at = position.get(levels[node], -1) if node != 0 else None
            if at == -1:
                raise RuntimeError(OUTSIDE_THE_GAME)
            tested = at == k
            zero, one = ((lows[node] ^ (edge & 1), highs[node] ^ (edge & 1)) if tested
                         else (edge, edge))
            missing = [(e, k + 1) for e in {zero, one} if (e, k + 1) not in done]
            if missing:
                todo.extend(missing)
                continue
            w = weight[k]
            done[(edge, k)] = done[(zero, k + 1)] + [code + w for code in done[(one, k + 1)]]
        todo.pop()
    return done[(start, 0)]
