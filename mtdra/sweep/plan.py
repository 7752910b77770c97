"""The sweep file: a base scenario or spec, the axes of values, and the points they span.

A sweep file is YAML::

    base: ../paper_example1.yaml     # a scenario (.yaml) or a spec (.gr1), beside this file
    mode: product                    # every combination of the axes' values; zip: the i-th of each
    axes:                            # key path: a list, or a range {from, to, count | step}
      optimal_rules.beta: {from: 0.5, to: 8.0, count: 16}
      rules.capture: [same_cell, swap, adjacent]
      defenders[0].start: all_free_cells
    set: {optimal_rules.enabled: true}   # key paths given the same value at every point
    options: {init: forall-exists}       # solver options of every point (``SolverOptions``)
    verify: true                         # check each strategy with the independent verifier
    solve: early                         # or complete: the whole winning region, for the
                                         # fraction of initial states won by an unrealizable game

A key path names a key of the base scenario (``grid.rows``, ``targets[1]``), a ``define`` of a
base spec (``define.N``; a spec's only key paths), or a solver option (``options.semantics``).
Every point is built and checked by :func:`points` before any is solved (a spec's points
parsed and checked with their defines' values): an error names the key path of the sweep
file, or the point and the scenario's own key path or the spec's located error, and the
command exits 2 with nothing computed.
"""

from __future__ import annotations

import copy
import itertools
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import yaml

from mtdra.errors import InputError, SpecError
from mtdra.gr1.options import SolverOptions
from mtdra.inputs import is_scenario
from mtdra.readers import parse_yaml, short
from mtdra.scenario.generate import generate_int
from mtdra.scenario.model import parse_scenario
from mtdra.spec import ast, parse_spec, parse_text, print_spec, read_source
from mtdra.spec.gr1spec import Semantics

MAX_POINTS = 1_000_000
"""Points a sweep may have; each is solved, so a larger grid is a typing error, not a study."""

ALL_FREE_CELLS = "all_free_cells"
"""An axis value: every cell of the base scenario's grid that is not an obstacle, row by row."""

_TOP_KEYS = {"base", "mode", "axes", "set", "options", "verify", "solve"}
_RANGE_KEYS = {"from", "to", "count", "step"}
_OPTION_KEYS = {"semantics", "init", "backend", "order", "reordering", "exclusive", "warm_start"}
_PATH = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\[\d+\]|\.[A-Za-z_][A-Za-z0-9_]*)*")
_STEP = re.compile(r"\[(\d+)\]|\.?([A-Za-z_][A-Za-z0-9_]*)")

Value = Any
"""A value of an axis: what YAML reads (a number, a text, a boolean, a list, a mapping)."""


@dataclass(frozen=True)
class Axis:
    """One axis: the key path and its values, in order."""

    path: str
    values: tuple[Value, ...]


@dataclass(frozen=True)
class Sweep:
    """A sweep file, read and checked (the points are built by :func:`points`)."""

    filename: str
    base: str
    mode: str
    axes: tuple[Axis, ...]
    fixed: tuple[tuple[str, Value], ...]
    options: Mapping[str, Value]
    verify: bool
    complete: bool


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its number, the value of each axis, the spec text generated for
    it and the options it is solved under."""

    index: int
    params: tuple[tuple[str, Value], ...]
    spec_text: str
    filename: str
    options: SolverOptions


def _fail(filename: str, path: str, message: str) -> InputError:
    return InputError(f"{path}: {message}", filename=filename)


def load_sweep(path: str) -> Sweep:
    """Read and check the sweep file ``path`` (not its points)."""
    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read()
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(f"cannot read {path}: {error}") from None
    return parse_sweep(parse_yaml(text, path), path)


def parse_sweep(data: Any, filename: str) -> Sweep:
    """The sweep of the YAML ``data`` read from ``filename`` (a base path is taken relative to
    the file's folder)."""
    if not isinstance(data, dict):
        raise _fail(filename, "sweep", "expected a mapping with base and axes")
    for key in data:
        if key not in _TOP_KEYS:
            raise _fail(filename, str(key),
                        "unknown key (allowed: " + ", ".join(sorted(_TOP_KEYS)) + ")")
    for key in ("base", "axes"):
        if key not in data:
            raise _fail(filename, key, "missing")
    if not isinstance(data["base"], str) or not data["base"]:
        raise _fail(filename, "base", "expected the path of a scenario (.yaml) or spec (.gr1)")
    base = os.path.join(os.path.dirname(filename), data["base"])
    if not os.path.isfile(base):
        raise _fail(filename, "base", f"no file {base}")
    mode = data.get("mode", "product")
    if mode not in ("product", "zip"):
        raise _fail(filename, "mode", f"{short(mode)} is not one of product, zip")
    axes_raw = data["axes"]
    if not isinstance(axes_raw, dict) or not axes_raw:
        raise _fail(filename, "axes", "expected a mapping of key paths to values")
    axes = tuple(Axis(_key_path(filename, "axes", key),
                      _values(filename, f"axes.{key}", value)) for key, value in axes_raw.items())
    fixed_raw = data.get("set", {}) or {}
    if not isinstance(fixed_raw, dict):
        raise _fail(filename, "set", "expected a mapping of key paths to values")
    fixed = tuple((_key_path(filename, "set", key), value) for key, value in fixed_raw.items())
    _no_overlap(filename, [(f"axes.{a.path}", a.path) for a in axes]
                + [(f"set.{path}", path) for path, _ in fixed])
    options = data.get("options", {}) or {}
    if not isinstance(options, dict):
        raise _fail(filename, "options", "expected a mapping of solver options")
    for key in options:
        if key not in _OPTION_KEYS:
            raise _fail(filename, f"options.{key}",
                        "unknown option (allowed: " + ", ".join(sorted(_OPTION_KEYS)) + ")")
    verify = data.get("verify", False)
    if not isinstance(verify, bool):
        raise _fail(filename, "verify", "expected true or false")
    solve = data.get("solve", "early")
    if solve not in ("early", "complete"):
        raise _fail(filename, "solve", f"{short(solve)} is not one of early, complete")
    if mode == "zip":
        # all_free_cells has its length once the base is read: checked again by points().
        _check_zip(filename, [axis for axis in axes if axis.values != (ALL_FREE_CELLS,)])
    return Sweep(filename, base, mode, axes, fixed, dict(options), verify, solve == "complete")


def _check_zip(filename: str, axes: Sequence[Axis]) -> None:
    if len({len(axis.values) for axis in axes}) > 1:
        lengths = ", ".join(f"{axis.path} has {len(axis.values)}" for axis in axes)
        raise _fail(filename, "axes", f"zip needs axes of one length ({lengths})")


def _no_overlap(filename: str, paths: Sequence[tuple[str, str]]) -> None:
    """Refuse two key paths of which one is the other or lies within it (``optimal_rules`` and
    ``optimal_rules.alpha``): one would overwrite the other at every point."""
    for n, (where, path) in enumerate(paths):
        for other_where, other in paths[:n]:
            mine, theirs = _steps(path), _steps(other)
            shorter = min(len(mine), len(theirs))
            if mine[:shorter] == theirs[:shorter]:
                raise _fail(filename, where, f"overlaps {other_where}: each sets the same key")


def _key_path(filename: str, where: str, key: Any) -> str:
    if not isinstance(key, str) or not _PATH.fullmatch(key):
        raise _fail(filename, f"{where}.{key}",
                    "not a key path (write keys with dots and list items as [0]: "
                    "defenders[0].start)")
    return key


def _values(filename: str, path: str, raw: Any) -> tuple[Value, ...]:
    """The values of one axis: a non-empty list, a range, or ``all_free_cells``."""
    if raw == ALL_FREE_CELLS:
        return (ALL_FREE_CELLS,)
    if isinstance(raw, list):
        if not raw:
            raise _fail(filename, path, "an axis needs at least one value")
        return tuple(raw)
    if isinstance(raw, dict):
        return _range(filename, path, raw)
    raise _fail(filename, path, f"expected a list of values, a range {{from, to, count}} or "
                                f"{{from, to, step}}, or {ALL_FREE_CELLS}; found {short(raw)}")


def _number(filename: str, path: str, value: Any) -> float | int:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _fail(filename, path, f"expected a number, found {short(value)}")
    return value


def _range(filename: str, path: str, raw: Mapping[str, Any]) -> tuple[Value, ...]:
    for key in raw:
        if key not in _RANGE_KEYS:
            raise _fail(filename, f"{path}.{key}",
                        "unknown key of a range (allowed: count, from, step, to)")
    for key in ("from", "to"):
        if key not in raw:
            raise _fail(filename, f"{path}.{key}", "missing")
    if ("count" in raw) == ("step" in raw):
        raise _fail(filename, path, "a range needs one of count and step")
    lo = _number(filename, f"{path}.from", raw["from"])
    hi = _number(filename, f"{path}.to", raw["to"])
    if hi < lo:
        raise _fail(filename, f"{path}.to", f"{short(hi)} is below from ({short(lo)})")
    if "count" in raw:
        count = raw["count"]
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise _fail(filename, f"{path}.count", f"expected a positive integer, found "
                                                   f"{short(count)}")
        if count > MAX_POINTS:
            raise _fail(filename, f"{path}.count", f"more than {MAX_POINTS:,} values")
        if count == 1:
            return (lo,)
        return tuple(_tidy(lo + (hi - lo) * k / (count - 1)) for k in range(count))
    step = _number(filename, f"{path}.step", raw["step"])
    if step <= 0:
        raise _fail(filename, f"{path}.step", "must be positive")
    count = math.floor((hi - lo) / step + 1e-9) + 1
    if count > MAX_POINTS:
        raise _fail(filename, f"{path}.step", f"more than {MAX_POINTS:,} values")
    if all(isinstance(v, int) for v in (lo, hi, step)):
        return tuple(int(lo + k * step) for k in range(count))
    return tuple(_tidy(lo + k * step) for k in range(count))


def _tidy(value: float) -> float:
    """``value`` rounded to 12 significant digits, so that a range's values print as typed
    (0.3, not 0.30000000000000004) and hash the same on every machine."""
    return float(f"{value:.12g}")


def _steps(path: str) -> list[str | int]:
    return [int(index) if index else name for index, name in _STEP.findall(path)]


def points(sweep: Sweep) -> list[Point]:
    """Every point of ``sweep``, built and checked (see the module docstring)."""
    scenario_base = is_scenario(sweep.base)
    if scenario_base:
        try:
            with open(sweep.base, encoding="utf-8") as stream:
                base_text = stream.read()
        except (OSError, UnicodeDecodeError) as error:
            raise InputError(f"cannot read {sweep.base}: {error}") from None
        base: Any = parse_yaml(base_text, sweep.base)
        parse_scenario(base_text, sweep.base)  # the base itself must be a valid scenario
    else:
        base = parse_text(read_source(sweep.base), sweep.base)
    axes = [_expand(sweep, axis, base, scenario_base) for axis in sweep.axes]
    if sweep.mode == "zip":
        _check_zip(sweep.filename, axes)
    count = math.prod(len(a.values) for a in axes) if sweep.mode == "product" else len(
        axes[0].values)
    if count > MAX_POINTS:
        raise _fail(sweep.filename, "axes", f"{count:,} points, more than {MAX_POINTS:,}")
    combos: Any = (itertools.product(*(a.values for a in axes)) if sweep.mode == "product"
                   else zip(*(a.values for a in axes), strict=True))
    built: list[Point] = []
    for index, combo in enumerate(combos):
        params = tuple(zip((a.path for a in axes), combo, strict=True))
        built.append(_point(sweep, index, params, base, scenario_base))
    return built


def _expand(sweep: Sweep, axis: Axis, base: Any, scenario_base: bool) -> Axis:
    if axis.values != (ALL_FREE_CELLS,):
        return axis
    if not scenario_base:
        raise _fail(sweep.filename, f"axes.{axis.path}",
                    f"{ALL_FREE_CELLS} needs a scenario as the base")
    scenario = parse_scenario(yaml.safe_dump(base), sweep.base)
    return Axis(axis.path, tuple([i, j] for i, j in scenario.cells()))


def _point(sweep: Sweep, index: int, params: tuple[tuple[str, Value], ...], base: Any,
           scenario_base: bool) -> Point:
    assignments = [*sweep.fixed, *params]
    option_values = dict(sweep.options)
    data = copy.deepcopy(base) if scenario_base else None
    defines: dict[str, Value] = {}
    for path, value in assignments:
        where = _where(path, params)
        steps = _steps(path)
        if steps[0] == "options":
            if len(steps) != 2 or steps[1] not in _OPTION_KEYS:
                raise _fail(sweep.filename, where, "not a solver option (allowed: options." +
                            ", options.".join(sorted(_OPTION_KEYS)) + ")")
            option_values[str(steps[1])] = value
        elif scenario_base:
            _assign(sweep, where, data, steps, value)
        else:
            if len(steps) != 2 or steps[0] != "define":
                raise _fail(sweep.filename, where,
                            "a spec's key paths are define.NAME and options.NAME")
            defines[str(steps[1])] = _define_value(sweep, where, value)
    label = f"{sweep.filename}: point {index}"
    filename = f"<{os.path.basename(sweep.base)} point {index}>"
    try:
        if scenario_base:
            scenario = parse_scenario(yaml.safe_dump(data, sort_keys=False), label)
            spec_text = generate_int(scenario)
            option_values.setdefault("semantics", scenario.semantics.value)
        else:
            spec_text = _with_defines(sweep, base, defines, params)
            # A define's value can break the spec (a range, a bound): checked here, before
            # any point is solved. (A generated scenario spec is checked by its generator.)
            parse_spec(spec_text, filename)
            option_values.setdefault("semantics", Semantics.MEALY.value)
        for flag in ("exclusive", "warm_start"):
            if not isinstance(option_values.get(flag, True), bool):
                raise InputError(f"options.{flag}: expected true or false")
        options = SolverOptions(**option_values)
    except SpecError as error:
        raise InputError(f"point {index} ({_described(params)}): the spec does not check: "
                         f"{error}",
                         filename=sweep.filename) from None
    except InputError as error:
        raise InputError(f"point {index} ({_described(params)}): {error.message}",
                         filename=sweep.filename, hint=error.hint) from None
    return Point(index, params, spec_text, filename, options)


def _described(params: Sequence[tuple[str, Value]]) -> str:
    """A point's values as its errors name them: ``grid.rows = 4, rules.capture = swap``."""
    return ", ".join(f"{path} = {short(value)}" for path, value in params)


def _where(path: str, params: Sequence[tuple[str, Value]]) -> str:
    return f"axes.{path}" if any(p == path for p, _ in params) else f"set.{path}"


def _assign(sweep: Sweep, where: str, data: Any, steps: Sequence[str | int],
            value: Value) -> None:
    """Set the key path ``steps`` of the scenario ``data`` to ``value``; the parents must
    exist (a missing last mapping key is added, for the scenario reader to judge)."""
    node = data
    for depth, step in enumerate(steps):
        last = depth == len(steps) - 1
        shown = ".".join(str(s) for s in steps[:depth]) or "the base"
        if isinstance(step, int):
            if not isinstance(node, list):
                raise _fail(sweep.filename, where, f"{shown} is not a list in the base")
            if step >= len(node):
                raise _fail(sweep.filename, where,
                            f"{shown} has {len(node)} item(s) in the base, no item {step}")
        else:
            if not isinstance(node, dict):
                raise _fail(sweep.filename, where, f"{shown} is not a mapping in the base")
            if step not in node:
                if not last:
                    node[step] = {}
                elif node is data:
                    raise _fail(sweep.filename, where, f"the base scenario has no key {step}")
        if last:
            node[step] = copy.deepcopy(value)
        else:
            node = node[step]


def _define_value(sweep: Sweep, where: str, value: Value) -> ast.Expr:
    if isinstance(value, bool):
        return ast.BoolConst(value)
    if isinstance(value, int):
        if value < 0:
            return ast.Arith(ast.ArithOp.SUB, ast.IntConst(0), ast.IntConst(-value))
        return ast.IntConst(value)
    raise _fail(sweep.filename, where, f"a define takes an integer or a boolean, found "
                                       f"{short(value)}")


def _with_defines(sweep: Sweep, spec: ast.Spec, defines: Mapping[str, ast.Expr],
                  params: Sequence[tuple[str, Value]]) -> str:
    names = {s.name for s in spec.statements if isinstance(s, ast.Define)}
    for name in defines:
        if name not in names:
            raise _fail(sweep.filename, _where(f"define.{name}", params),
                        f"the base spec has no define {name}")
    statements = tuple(
        ast.Define(s.name, defines[s.name]) if isinstance(s, ast.Define) and s.name in defines
        else s for s in spec.statements)
    return print_spec(ast.Spec(spec.name, statements))
