"""Expansion of the surface language: defines, arrays, quantifiers, tuples.

The result is a formula over scalar variables that may still contain the temporal operators;
``mtdra.spec.check`` classifies it into GR(1) parts. Array elements become scalar names such
as ``a[2][3]``. Every new node keeps the span of the source node it came from, so later errors
point at the user's text.
"""

from __future__ import annotations

import difflib
import itertools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import assert_never

from mtdra.errors import Span, SpecError
from mtdra.spec import ast


@dataclass(frozen=True, slots=True)
class ArrayInfo:
    dims: tuple[ast.Dim, ...]
    is_bool: bool


def element_name(base: str, indices: tuple[int, ...]) -> str:
    return base + "".join(f"[{i}]" for i in indices)


class Expander:
    """Expands formulas against a symbol table.

    ``scalars`` maps every scalar variable name (array elements included) to True for boolean,
    False for integer; ``arrays`` describes the declared arrays; ``defines`` holds the macro
    bodies (already checked for cycles).
    """

    def __init__(self, scalars: Mapping[str, bool], arrays: Mapping[str, ArrayInfo],
                 defines: Mapping[str, ast.Define]) -> None:
        self.scalars = scalars
        self.arrays = arrays
        self.defines = defines

    # -- compile-time integers (indices, ranges, guards) --------------------------------------

    def const_int(self, expr: ast.Expr, env: Mapping[str, int]) -> int:
        match expr:
            case ast.IntConst(value=value):
                return value
            case ast.Name(name=name) if name in env:
                return env[name]
            case ast.Name(name=name) if name in self.defines:
                return self.const_int(self.defines[name].body, env)
            case ast.Arith(op=op, left=left, right=right):
                a, b = self.const_int(left, env), self.const_int(right, env)
                return a + b if op is ast.ArithOp.ADD else a - b
            case _:
                raise SpecError(
                    "expected a constant integer here (a literal, a quantified index or a "
                    "define of a constant)" + _binding_text(env), expr.span)

    def const_bool(self, expr: ast.Expr, env: Mapping[str, int]) -> bool:
        match expr:
            case ast.BoolConst(value=value):
                return value
            case ast.Not(arg=arg):
                return not self.const_bool(arg, env)
            case ast.Binary(op=op, left=left, right=right):
                a, b = self.const_bool(left, env), self.const_bool(right, env)
                match op:
                    case ast.BinOp.AND:
                        return a and b
                    case ast.BinOp.OR:
                        return a or b
                    case ast.BinOp.IMPLIES:
                        return (not a) or b
                    case ast.BinOp.IFF:
                        return a == b
                    case _:
                        assert_never(op)
            case ast.Compare(op=op, left=ast.Tuple(items=li), right=ast.Tuple(items=ri)):
                if op not in (ast.CmpOp.EQ, ast.CmpOp.NE) or len(li) != len(ri):
                    raise SpecError("tuples are compared with = or != and must have the same "
                                    "length", expr.span)
                same = all(self.const_int(a, env) == self.const_int(b, env)
                           for a, b in zip(li, ri, strict=True))
                return same if op is ast.CmpOp.EQ else not same
            case ast.Compare(op=op, left=left, right=right):
                return _compare(op, self.const_int(left, env), self.const_int(right, env))
            case ast.Name(name=name) if name in self.defines:
                return self.const_bool(self.defines[name].body, env)
            case _:
                raise SpecError("a quantifier's guard must be decidable at compile time: it may "
                                "use only quantified indices and constants" + _binding_text(env),
                                expr.span)

    # -- formulas ------------------------------------------------------------------------------

    def expand(self, expr: ast.Expr, env: Mapping[str, int]) -> ast.Expr:
        """Return ``expr`` with defines, arrays, quantifiers and tuples expanded."""
        span = expr.span
        match expr:
            case ast.BoolConst() | ast.IntConst():
                return expr
            case ast.Name(name=name):
                if name in env:
                    return ast.IntConst(env[name], span)
                if name in self.scalars:
                    return expr
                if name in self.defines:
                    return self.expand(self.defines[name].body, env)
                if name in self.arrays:
                    dims = len(self.arrays[name].dims)
                    raise SpecError(f"array '{name}' needs {dims} "
                                    f"ind{'ex' if dims == 1 else 'ices'}", span)
                raise self.undeclared(name, span, env)
            case ast.Index(base=base, indices=indices):
                return ast.Name(self.element(base, indices, env, span), span)
            case ast.Next(arg=arg):
                return ast.Next(self.expand(arg, env), span)
            case ast.Not(arg=arg):
                return ast.Not(self.expand(arg, env), span)
            case ast.Temporal(op=op, arg=arg):
                return ast.Temporal(op, self.expand(arg, env), span)
            case ast.Binary(op=op, left=left, right=right):
                return ast.Binary(op, self.expand(left, env), self.expand(right, env), span)
            case ast.Until(left=left, right=right):
                return ast.Until(self.expand(left, env), self.expand(right, env), span)
            case ast.Arith(op=op, left=left, right=right):
                return _fold_arith(ast.Arith(op, self.expand(left, env),
                                             self.expand(right, env), span))
            case ast.Compare(op=op, left=ast.Tuple() as lt, right=ast.Tuple() as rt):
                return self.tuple_compare(op, lt, rt, env, span)
            case ast.Compare(left=ast.Tuple() as t) | ast.Compare(right=ast.Tuple() as t):
                raise SpecError("a tuple can only be compared with another tuple", t.span)
            case ast.Compare(op=op, left=left, right=right):
                return _fold_compare(ast.Compare(op, self.expand(left, env),
                                                 self.expand(right, env), span))
            case ast.Tuple():
                raise SpecError("a tuple may only appear on either side of = or !=", span)
            case ast.Quantifier():
                return self.quantifier(expr, env)
            case _:
                assert_never(expr)

    def tuple_compare(self, op: ast.CmpOp, lt: ast.Tuple, rt: ast.Tuple,
                      env: Mapping[str, int], span: Span | None) -> ast.Expr:
        if op not in (ast.CmpOp.EQ, ast.CmpOp.NE):
            raise SpecError(f"tuples are compared with = or !=, not {op.value}", span)
        if len(lt.items) != len(rt.items):
            raise SpecError(f"cannot compare a {len(lt.items)}-tuple with a "
                            f"{len(rt.items)}-tuple", span)
        pairs = [ast.Compare(ast.CmpOp.EQ, self.expand(a, env), self.expand(b, env), span)
                 for a, b in zip(lt.items, rt.items, strict=True)]
        result: ast.Expr = _fold_compare(pairs[0])
        for pair in pairs[1:]:
            result = ast.Binary(ast.BinOp.AND, result, _fold_compare(pair), span)
        result = _fold_bool(result)
        if op is ast.CmpOp.NE:
            return _fold_bool(ast.Not(result, span))
        return result

    def element(self, base: ast.Name, indices: tuple[ast.Expr, ...], env: Mapping[str, int],
                span: Span | None) -> str:
        name = base.name
        if name not in self.arrays:
            if name in self.scalars or name in self.defines or name in env:
                raise SpecError(f"'{name}' is not an array", base.span)
            raise self.undeclared(name, base.span, env)
        info = self.arrays[name]
        if len(indices) != len(info.dims):
            raise SpecError(f"array '{name}' has {len(info.dims)} dimension"
                            f"{'s' if len(info.dims) != 1 else ''}, not {len(indices)}", span)
        values: list[int] = []
        for index, dim in zip(indices, info.dims, strict=True):
            value = self.const_int(index, env)
            if not dim.lo <= value <= dim.hi:
                raise SpecError(f"index {value} out of range {dim.lo}..{dim.hi} of "
                                f"'{name}'" + _binding_text(env), index.span,
                                hint="exclude it with a guard: forall i in ... if ...: ...")
            values.append(value)
        return element_name(name, tuple(values))

    def quantifier(self, q: ast.Quantifier, env: Mapping[str, int]) -> ast.Expr:
        is_forall = q.kind is ast.QuantKind.FORALL
        op = ast.BinOp.AND if is_forall else ast.BinOp.OR
        terms: list[ast.Expr] = []
        for binding in self.bindings(q.binders, env):
            if q.guard is not None and not self.const_bool(q.guard, binding):
                continue
            terms.append(self.expand(q.body, binding))
        if not terms:
            return ast.BoolConst(is_forall, q.span)
        return _balanced(op, terms, q.span)

    def bindings(self, binders: tuple[ast.Binder, ...],
                 env: Mapping[str, int]) -> list[dict[str, int]]:
        """Every assignment of the binders, in order, later ranges may read earlier indices."""
        results: list[dict[str, int]] = [dict(env)]
        for binder in binders:
            if binder.name in self.scalars or binder.name in self.arrays \
                    or binder.name in self.defines:
                raise SpecError(f"quantified index '{binder.name}' hides a declared name",
                                binder.span)
            step: list[dict[str, int]] = []
            for partial in results:
                lo, hi = self.const_int(binder.lo, partial), self.const_int(binder.hi, partial)
                step.extend({**partial, binder.name: v} for v in range(lo, hi + 1))
            results = step
        return results

    def undeclared(self, name: str, span: Span | None, env: Mapping[str, int]) -> SpecError:
        known = itertools.chain(self.scalars, self.arrays, self.defines, env)
        close = difflib.get_close_matches(name, sorted(set(known) - {""}), n=1)
        message = f"undeclared name '{name}'"
        if close:
            message += f" (did you mean '{close[0]}'?)"
        return SpecError(message, span)


def _balanced(op: ast.BinOp, terms: list[ast.Expr], span: Span | None) -> ast.Expr:
    """Join ``terms`` with ``op`` as a balanced tree, so that a quantifier over thousands of
    cells gives a formula of logarithmic depth (later stages recurse over formulas)."""
    if len(terms) == 1:
        return terms[0]
    middle = len(terms) // 2
    return ast.Binary(op, _balanced(op, terms[:middle], span),
                      _balanced(op, terms[middle:], span), span)


def balanced_and(terms: list[ast.Expr], span: Span | None) -> ast.Expr:
    """The conjunction of ``terms`` (at least one) as a balanced tree."""
    return _balanced(ast.BinOp.AND, terms, span)


def _binding_text(env: Mapping[str, int]) -> str:
    if not env:
        return ""
    return " (with " + ", ".join(f"{k} = {v}" for k, v in env.items()) + ")"


def _compare(op: ast.CmpOp, a: int, b: int) -> bool:
    match op:
        case ast.CmpOp.EQ:
            return a == b
        case ast.CmpOp.NE:
            return a != b
        case ast.CmpOp.LT:
            return a < b
        case ast.CmpOp.LE:
            return a <= b
        case ast.CmpOp.GT:
            return a > b
        case ast.CmpOp.GE:
            return a >= b
        case _:
            assert_never(op)


def _fold_arith(e: ast.Arith) -> ast.Expr:
    if isinstance(e.left, ast.IntConst) and isinstance(e.right, ast.IntConst):
        a, b = e.left.value, e.right.value
        return ast.IntConst(a + b if e.op is ast.ArithOp.ADD else a - b, e.span)
    return e


def _fold_compare(e: ast.Compare) -> ast.Expr:
    if isinstance(e.left, ast.IntConst) and isinstance(e.right, ast.IntConst):
        return ast.BoolConst(_compare(e.op, e.left.value, e.right.value), e.span)
    return e


def _fold_bool(e: ast.Expr) -> ast.Expr:
    """Fold constants in the shallow and/not shapes that tuple comparison builds."""
    match e:
        case ast.Not(arg=ast.BoolConst(value=v)):
            return ast.BoolConst(not v, e.span)
        case ast.Binary(op=ast.BinOp.AND, left=ast.BoolConst(value=v), right=right):
            return right if v else ast.BoolConst(False, e.span)
        case ast.Binary(op=ast.BinOp.AND, left=left, right=ast.BoolConst(value=v)):
            return left if v else ast.BoolConst(False, e.span)
        case _:
            return e
