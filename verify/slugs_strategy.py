"""Read an explicit strategy written by Slugs (``slugs --explicitStrategy --jsonOutput``) as a
strategy.json of ours, so that the same checks judge a peer tool's answer.

Slugs' file (``extensionExtractExplicitStrategy.hpp``) looks like::

    {"version": 0, "slugs": "0.0.1",
     "variables": ["d1r@0.1.6", "d1r@1", ..., "phase@1"],
     "nodes": {"0": {"rank": 0, "state": [1, 1, 0, ...], "trans": [1, 2, 3]}, ...}}

``variables`` names the bits of the spec's variables (inputs, then outputs) as our slugsin
export and Slugs' ``compiler.py`` name them: a Boolean is one bit, an integer ``x : lo..hi`` is
stored in the bits of ``x - lo``, least significant first, named ``x@0.lo.hi``, ``x@1``, ...
(ceil(log2(hi - lo + 1)) of them, so a one-value range has none in a strategy for a spec that
Slugs' compiler wrote; our slugsin export gives it one, ``x@0.lo.lo``, which may be listed or not)
``state`` gives each bit's value in that order, ``rank`` is the goal the node works towards and
``trans`` lists the successor nodes, one per environment move. Slugs does not mark its initial
nodes: it numbers them first, one for each winning joint valuation that satisfies both init
parts, all with rank 0. A node with rank 0 whose valuation satisfies both init parts is therefore
an initial node, and taking every such node as initial checks at least what Slugs claims.

The strategy is read under Slugs' default semantics: Mealy, and initial states "for every
environment start there is a system start" (forall-exists); ``--init forall-forall`` is for a
strategy made with ``--sysInitRoboticsSemantics``.

Errors are ``InputError`` with the key path in Slugs' file, e.g. ``nodes["4"].state: 13 bits,
the spec has 14``.
"""

from __future__ import annotations

from collections.abc import Sequence

from mtdra.errors import InputError
from mtdra.formats.slugs_names import bit_names, slugs_bit_count, to_slugs
from mtdra.formats.strategy_file import json_array, json_object, show_json, variable_record
from mtdra.formats.values import Value
from mtdra.spec.ast import Side
from mtdra.spec.gr1spec import GR1Spec, InitMode, Kind, Semantics, Variable
from mtdra.verify.evaluate import holds


def is_slugs_strategy(data: object) -> bool:
    """Whether parsed JSON looks like Slugs' explicit strategy rather than our strategy.json."""
    return isinstance(data, dict) and "format" not in data and "nodes" in data


def from_slugs(
    data: object,
    spec: GR1Spec,
    spec_text: str,
    spec_filename: str | None,
    init: InitMode = InitMode.FORALL_EXISTS,
) -> dict[str, object]:
    """The Slugs strategy ``data`` as parsed strategy.json (version 1) for ``spec``.

    ``spec_text`` is embedded as the strategy's spec. InputError (with the key path in the
    Slugs file) if ``data`` does not fit Slugs' format or ``spec``'s variables.
    """
    top = json_object(data, "<top>")
    for key in ("variables", "nodes"):
        if key not in top:
            raise InputError(f"{key}: missing (not a Slugs explicit strategy?)")
    layout = _layout(json_array(top["variables"], "variables"), spec)
    nodes = json_object(top["nodes"], "nodes")
    goal_count = max(1, len(spec.parts_of(Side.GUARANTEE, Kind.LIVENESS)))
    states: dict[int, dict[str, Value]] = {}
    ranks: dict[int, int] = {}
    successors: dict[int, list[int]] = {}
    for key, entry in nodes.items():
        path = f'nodes["{key}"]'
        if not key.isdigit() or (key != "0" and key.startswith("0")):
            raise InputError(f"{path}: a node name must be a number")
        node = json_object(entry, path)
        for field in ("rank", "state", "trans"):
            if field not in node:
                raise InputError(f"{path}.{field}: missing")
        rank = node["rank"]
        if type(rank) is not int or not 0 <= rank < goal_count:
            raise InputError(
                f"{path}.rank: expected a goal index 0..{goal_count - 1}, got {show_json(rank)}")
        states[int(key)] = _decode(json_array(node["state"], f"{path}.state"), layout, spec,
                                   f"{path}.state")
        ranks[int(key)] = rank
        successors[int(key)] = [
            _node_id(t, f"{path}.trans[{k}]")
            for k, t in enumerate(json_array(node["trans"], f"{path}.trans"))
        ]
    env_names = [v.name for v in spec.env_vars]
    transitions: list[dict[str, object]] = []
    for source in sorted(states):
        seen: dict[tuple[Value, ...], int] = {}
        for k, target in enumerate(successors[source]):
            path = f'nodes["{source}"].trans[{k}]'
            if target not in states:
                raise InputError(f"{path}: no node {target}")
            inputs = {n: states[target][n] for n in env_names}
            move = tuple(inputs.values())
            if move in seen:
                raise InputError(
                    f"{path}: node {source} has two successors for the same environment move "
                    f"(nodes {seen[move]} and {target})")
            seen[move] = target
            transitions.append({"from": source, "inputs": inputs, "to": target})
    env_init = spec.formulas(Side.ASSUME, Kind.INIT)
    sys_init = spec.formulas(Side.GUARANTEE, Kind.INIT)
    initial = [
        s for s in sorted(states)
        if ranks[s] == 0 and all(holds(f, states[s]) for f in (*env_init, *sys_init))
    ]
    goals = spec.parts_of(Side.GUARANTEE, Kind.LIVENESS)
    return {
        "format": "mtdra-strategy",
        "version": 1,
        "spec": {"name": spec.name, "filename": spec_filename, "text": spec_text},
        "semantics": Semantics.MEALY.value,
        "init": init.value,
        "variables": [variable_record(v) for v in spec.variables],
        "goals": [{"index": k, "name": p.name} for k, p in enumerate(goals)],
        "initial": initial,
        "states": [{"id": s, "values": states[s], "memory": ranks[s]} for s in sorted(states)],
        "transitions": transitions,
    }


def _layout(names: Sequence[object], spec: GR1Spec) -> list[tuple[Variable, int]]:
    """For each position of Slugs' bit list: the spec variable and the bit's weight index."""
    expected: dict[str, tuple[Variable, int]] = {}
    optional: set[str] = set()
    for variable in spec.variables:
        bits = [to_slugs(variable.name)] if variable.is_bool else bit_names(variable)
        for k, bit in enumerate(bits):
            expected[bit] = (variable, k)
        if not variable.is_bool:
            # Slugs gives a one-value range no bit; our export gives it one: either will do.
            optional.update(bits[slugs_bit_count(variable.lo, variable.hi):])
    layout: list[tuple[Variable, int]] = []
    for k, name in enumerate(names):
        if not isinstance(name, str):
            raise InputError(f"variables[{k}]: expected a bit name, got {show_json(name)}")
        if name not in expected:
            raise InputError(f"variables[{k}]: the spec has no bit {name!r}")
        if expected[name] in layout:
            raise InputError(f"variables[{k}]: bit {name!r} is listed twice")
        layout.append(expected[name])
    missing = [bit for bit, where in expected.items()
               if where not in layout and bit not in optional]
    if missing:
        raise InputError(f"variables: missing the spec's bit {missing[0]!r}"
                         + (f" and {len(missing) - 1} more" if len(missing) > 1 else ""))
    return layout


def _decode(
    bits: Sequence[object], layout: Sequence[tuple[Variable, int]], spec: GR1Spec, path: str
) -> dict[str, Value]:
    if len(bits) != len(layout):
        raise InputError(f"{path}: {len(bits)} bits, the spec has {len(layout)}")
    raw: dict[str, int] = {v.name: 0 for v in spec.variables}
    for k, (bit, (variable, weight)) in enumerate(zip(bits, layout, strict=True)):
        if type(bit) is not int or bit not in (0, 1):
            raise InputError(f"{path}[{k}]: expected 0 or 1, got {show_json(bit)}")
        raw[variable.name] |= bit << weight
    values: dict[str, Value] = {}
    for variable in spec.variables:
        if variable.is_bool:
            values[variable.name] = raw[variable.name] == 1
            continue
        value = variable.lo + raw[variable.name]
        if value > variable.hi:
            raise InputError(
                f"{path}: {variable.name} = {value} outside {variable.lo}..{variable.hi}")
        values[variable.name] = value
    return values


def _node_id(data: object, path: str) -> int:
    if type(data) is not int or data < 0:
        raise InputError(f"{path}: expected a node number, got {show_json(data)}")
    return data
