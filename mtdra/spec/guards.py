"""Quantifier guards that name their own solutions, solved instead of tried.

The paper's one-hot rules quantify over pairs of cells: ``exists k, l if (k, l) = (i - 1, j)
| (k, l) = (i + 1, j) | ...: d[k][l]'`` (the neighbours of (i, j)) and ``forall k, l if (k, l)
!= (i, j): !d[k][l]'`` (every other cell). Tried binding by binding, each such guard is
evaluated once for every cell of every cell, a number that grows with the square of the
grid's cells. A guard of the forms below says directly at which bindings it holds:

* *equalities*: ``(k, l) = (e1, e2)`` with the quantifier's own indices on one side (each
  once, in any order) and, on the other, terms that read only constants and indices bound
  outside; or a single index ``k = e``; or an ``|`` of such equalities. It holds exactly at
  the bindings the terms name.
* *exclusions*: ``!=`` of the same shape, ``!`` of equalities, or an ``&`` of exclusions. It
  holds everywhere except at the bindings named.

``solve_guard`` returns those bindings as positions in the quantifier's order of bindings (the
first index varies slowest), or None for any other guard, which is then tried binding by
binding. Solving never changes the result: a term that reads only constants and
outer indices has one value for every binding of the quantifier, so the guard is true at a
binding exactly when the binding is one of the named ones (or, for exclusions, is not).

``Segments`` carries one expansion of a quantifier with exclusions (or without a guard) through
``mtdra.spec.expand.Expander.segment``, which joins the terms as a tree over all positions with
holes where the guard excludes a binding.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass

from mtdra.spec import ast


@dataclass(frozen=True, slots=True)
class Grid:
    """The bindings of a quantifier whose ranges are constants: ``names[i]`` runs over
    ``los[i] .. los[i] + sizes[i] - 1``. Position 0 is the first binding, the last index varies
    fastest."""

    names: tuple[str, ...]
    los: tuple[int, ...]
    sizes: tuple[int, ...]

    @property
    def count(self) -> int:
        return math.prod(self.sizes)

    def position(self, values: tuple[int, ...]) -> int | None:
        """The position of the binding with these index values; None outside the ranges."""
        position = 0
        for value, lo, size in zip(values, self.los, self.sizes, strict=True):
            offset = value - lo
            if not 0 <= offset < size:
                return None
            position = position * size + offset
        return position

    def binding(self, env: Mapping[str, int], position: int) -> dict[str, int]:
        """``env`` with the indices set to the binding at ``position``."""
        values: list[int] = []
        for lo, size in zip(reversed(self.los), reversed(self.sizes), strict=True):
            position, offset = divmod(position, size)
            values.append(lo + offset)
        return {**env, **dict(zip(self.names, reversed(values), strict=True))}


def closed_int(expr: ast.Expr, env: Mapping[str, int], bound: Collection[str]) -> int | None:
    """The value of an integer term that reads only literals and names with a value in ``env``
    that are none of ``bound``; None for any other term (a define, a variable, an index of
    ``bound``), which the caller then evaluates the general way."""
    match expr:
        case ast.IntConst(value=value):
            return value
        case ast.Name(name=name) if name in env and name not in bound:
            return env[name]
        case ast.Arith(op=op, left=left, right=right):
            a, b = closed_int(left, env, bound), closed_int(right, env, bound)
            if a is None or b is None:
                return None
            return a + b if op is ast.ArithOp.ADD else a - b
        case _:
            return None


@dataclass(frozen=True, slots=True)
class Solved:
    """Where a guard holds: at ``positions`` (sorted, distinct), or, with ``excluded``, at every
    position but those."""

    positions: tuple[int, ...]
    excluded: bool


def solve_guard(guard: ast.Expr, grid: Grid, env: Mapping[str, int]) -> Solved | None:
    """The positions of ``grid`` where ``guard`` holds, for the forms of the module docstring;
    None for any other guard."""
    named = _named(guard, grid, env, excluded=False)
    if named is not None:
        return Solved(_positions(named, grid), excluded=False)
    named = _named(guard, grid, env, excluded=True)
    if named is not None:
        return Solved(_positions(named, grid), excluded=True)
    return None


def _positions(named: list[tuple[int, ...]], grid: Grid) -> tuple[int, ...]:
    """The distinct positions of the named bindings, sorted; those outside the ranges, where
    the guard holds at no binding, left out."""
    return tuple(sorted({p for p in map(grid.position, named) if p is not None}))


def _named(guard: ast.Expr, grid: Grid, env: Mapping[str, int],
           excluded: bool) -> list[tuple[int, ...]] | None:
    """The bindings named by ``guard`` read as equalities (``excluded`` False) or as exclusions
    (True), as index values in the grid's order; None if it is not of that form."""
    match guard:
        case ast.Binary(op=op, left=left, right=right) if op is (
                ast.BinOp.AND if excluded else ast.BinOp.OR):
            a = _named(left, grid, env, excluded)
            b = None if a is None else _named(right, grid, env, excluded)
            return None if a is None or b is None else a + b
        case ast.Not(arg=arg) if excluded:
            return _named(arg, grid, env, excluded=False)
        case ast.Compare(op=op, left=left, right=right) if op is (
                ast.CmpOp.NE if excluded else ast.CmpOp.EQ):
            values = _equality(left, right, grid, env)
            if values is None:
                values = _equality(right, left, grid, env)
            return None if values is None else [values]
        case _:
            return None


def _equality(indices: ast.Expr, terms: ast.Expr, grid: Grid,
              env: Mapping[str, int]) -> tuple[int, ...] | None:
    """The index values that ``indices = terms`` names, if ``indices`` is the grid's indices
    (each once, in any order; a single index may stand without parentheses) and every term is
    closed; else None."""
    match indices, terms:
        case ast.Tuple(items=names), ast.Tuple(items=items) if len(names) == len(items):
            pairs = list(zip(names, items, strict=True))
        case ast.Name(), ast.Tuple():
            return None
        case ast.Name(), _:
            pairs = [(indices, terms)]
        case _:
            return None
    value_of: dict[str, int] = {}
    for name, term in pairs:
        if not isinstance(name, ast.Name) or name.name not in grid.names \
                or name.name in value_of:
            return None
        value = closed_int(term, env, grid.names)
        if value is None:
            return None
        value_of[name.name] = value
    if len(value_of) != len(grid.names):
        return None
    return tuple(value_of[name] for name in grid.names)


@dataclass(frozen=True, slots=True)
class Segments:
    """One expansion of the quantifier ``q`` as a tree over the positions of its grid, joined
    with ``op``: ``holes`` (sorted) are the positions its guard excludes, ``outer`` the values
    of the outer names its body reads (see ``mtdra.spec.expand.Expander.full_segment``)."""

    q: ast.Quantifier
    op: ast.BinOp
    grid: Grid
    env: Mapping[str, int]
    holes: tuple[int, ...]
    outer: tuple[int | None, ...]
