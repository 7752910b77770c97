"""Expansion of the surface language: defines, arrays, quantifiers, tuples.

The result is a formula over scalar variables that may still contain the temporal operators;
``mtdra.spec.check`` classifies it into GR(1) parts. Array elements become scalar names such
as ``a[2][3]``. Every new node keeps the span of the source node it came from, so later errors
point at the user's text.
"""

from __future__ import annotations

import bisect
import difflib
import itertools
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, assert_never, cast

from mtdra.errors import Span, SpecError
from mtdra.spec import ast, limits

if TYPE_CHECKING:
    from mtdra.spec.guards import Grid, Segments


@dataclass(frozen=True, slots=True)
class ArrayInfo:
    """A declared array's dimensions, each as its evaluated bounds ``(lo, hi)``, and whether
    its elements are booleans."""

    dims: tuple[tuple[int, int], ...]
    is_bool: bool


_Fn = Callable[[Mapping[str, int]], Any]
"""A compiled constant expression: the binding of the quantified indices to its value."""

_COMPARE: dict[ast.CmpOp, Callable[[int, int], bool]] = {
    ast.CmpOp.EQ: operator.eq, ast.CmpOp.NE: operator.ne, ast.CmpOp.LT: operator.lt,
    ast.CmpOp.LE: operator.le, ast.CmpOp.GT: operator.gt, ast.CmpOp.GE: operator.ge,
}


def _connective(op: ast.BinOp, a: _Fn, b: _Fn) -> _Fn:
    match op:
        case ast.BinOp.AND:
            return lambda env: a(env) & b(env)
        case ast.BinOp.OR:
            return lambda env: a(env) | b(env)
        case ast.BinOp.IMPLIES:
            return lambda env: (not a(env)) | b(env)
        case ast.BinOp.IFF:
            return lambda env: a(env) == b(env)
        case _:
            assert_never(op)


def _too_many(binders: tuple[ast.Binder, ...], count: int) -> SpecError:
    span = binders[0].span
    if span is not None and binders[-1].span is not None:
        last = binders[-1].span
        span = Span(span.line, span.col, last.end_line, last.end_col)
    return SpecError(f"this quantifier expands to {count:,} instances or more (at most "
                     f"{limits.MAX_INSTANCES:,})", span)


def tree_size(expr: ast.Expr, limit: int) -> int | None:
    """The number of nodes of ``expr`` read as a tree (a subformula shared by several parents
    counts once for each), or None if it is more than ``limit``. Linear in the number of
    distinct nodes: each one's size is computed once."""
    sizes: dict[int, int] = {}
    keep: list[ast.Expr] = []  # the nodes whose ids are in ``sizes`` stay alive
    stack: list[tuple[ast.Expr, bool]] = [(expr, False)]
    while stack:
        node, children_done = stack.pop()
        if id(node) in sizes:
            continue
        children = ast.children(node)
        if not children_done and children:
            stack.append((node, True))
            stack.extend((child, False) for child in children if id(child) not in sizes)
            continue
        size = 1 + sum(sizes[id(child)] for child in children)
        if size > limit:
            return None
        sizes[id(node)] = size
        keep.append(node)
    return sizes[id(expr)]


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
        self._int_fns: dict[int, tuple[ast.Expr, _Fn | None]] = {}
        self._bool_fns: dict[int, tuple[ast.Expr, _Fn | None]] = {}
        self._names: dict[int, tuple[ast.Expr, tuple[str, ...]]] = {}
        self._bodies: dict[tuple[int, tuple[int | None, ...]], ast.Expr] = {}
        self._segments: dict[tuple[object, ...], tuple[ast.Quantifier, ast.Expr]] = {}
        # The expansion of each define under each binding of the indices it is used with: a
        # define used k times is expanded once and shared, so that a chain of defines each
        # using the one before several times costs linear time (and memory), not exponential.
        self._define_uses: dict[tuple[str, tuple[tuple[str, int], ...]], ast.Expr] = {}

    # -- compile-time integers (indices, ranges, guards) --------------------------------------
    #
    # A quantifier's guard and an array's indices are evaluated once per binding, for the
    # paper's one-hot rules once for every pair of cells. Each expression is therefore turned
    # once into a Python function of the binding (``_int_fn``, ``_bool_fn``), which is what
    # ``const_int`` and ``const_bool`` call. Where that function fails (a name without a value)
    # or where the expression is not one it handles, the evaluation is done again by the tree
    # walk (``_eval_int``, ``_eval_bool``), which gives the same value or the error message.

    def const_int(self, expr: ast.Expr, env: Mapping[str, int]) -> int:
        return cast(int, self._const(expr, env, self._int_fns, self._int_fn, self._eval_int))

    def const_bool(self, expr: ast.Expr, env: Mapping[str, int]) -> bool:
        return cast(bool, self._const(expr, env, self._bool_fns, self._bool_fn,
                                      self._eval_bool))

    @staticmethod
    def _const(expr: ast.Expr, env: Mapping[str, int],
               cache: dict[int, tuple[ast.Expr, _Fn | None]],
               compile_fn: Callable[[ast.Expr], _Fn | None],
               tree_walk: Callable[[ast.Expr, Mapping[str, int]], Any]) -> Any:
        hit = cache.get(id(expr))
        if hit is None:
            # The node is kept in the value so that its id stays valid.
            hit = (expr, compile_fn(expr))
            cache[id(expr)] = hit
        fn = hit[1]
        if fn is not None:
            try:
                return fn(env)
            except KeyError:
                pass
        return tree_walk(expr, env)

    def _int_fn(self, expr: ast.Expr) -> _Fn | None:
        """``expr`` as a function of the binding, None where only the tree walk applies. The
        function raises ``KeyError`` for a name that has no value in the binding."""
        match expr:
            case ast.IntConst(value=value):
                return lambda env: value
            case ast.Name(name=name) if name in self.defines:
                # No binding has a define's name: ``bindings`` refuses such an index.
                return self._int_fn(self.defines[name].body)
            case ast.Name(name=name):
                return lambda env: env[name]
            case ast.Arith(op=op, left=left, right=right):
                a, b = self._int_fn(left), self._int_fn(right)
                if a is None or b is None:
                    return None
                if op is ast.ArithOp.ADD:
                    return lambda env: a(env) + b(env)
                return lambda env: a(env) - b(env)
            case _:
                return None

    def _bool_fn(self, expr: ast.Expr) -> _Fn | None:
        """Like ``_int_fn`` for a guard. Both sides of a connective are evaluated, as the tree
        walk does, so that an error on either side is never skipped."""
        match expr:
            case ast.BoolConst(value=value):
                return lambda env: value
            case ast.Not(arg=arg):
                f = self._bool_fn(arg)
                return None if f is None else (lambda env: not f(env))
            case ast.Binary(op=op, left=left, right=right):
                a, b = self._bool_fn(left), self._bool_fn(right)
                return None if a is None or b is None else _connective(op, a, b)
            case ast.Compare(op=op, left=ast.Tuple(items=li), right=ast.Tuple(items=ri)):
                if op not in (ast.CmpOp.EQ, ast.CmpOp.NE) or len(li) != len(ri):
                    return None
                pairs = [(self._int_fn(x), self._int_fn(y)) for x, y in zip(li, ri, strict=True)]
                if any(x is None or y is None for x, y in pairs):
                    return None
                fns = cast(list[tuple[_Fn, _Fn]], pairs)
                is_eq = op is ast.CmpOp.EQ

                def compare_tuples(env: Mapping[str, int]) -> bool:
                    for x, y in fns:  # the first pair that differs decides, as in all()
                        if x(env) != y(env):
                            return not is_eq
                    return is_eq

                return compare_tuples
            case ast.Compare(op=op, left=left, right=right):
                a, b = self._int_fn(left), self._int_fn(right)
                if a is None or b is None:
                    return None
                compare = _COMPARE[op]
                return lambda env: compare(a(env), b(env))
            case ast.Name(name=name) if name in self.defines:
                return self._bool_fn(self.defines[name].body)
            case _:
                return None

    def _eval_int(self, expr: ast.Expr, env: Mapping[str, int]) -> int:
        match expr:
            case ast.IntConst(value=value):
                return value
            case ast.Name(name=name) if name in env:
                return env[name]
            case ast.Name(name=name) if name in self.defines:
                return self._eval_int(self.defines[name].body, env)
            case ast.Arith(op=op, left=left, right=right):
                a, b = self._eval_int(left, env), self._eval_int(right, env)
                return a + b if op is ast.ArithOp.ADD else a - b
            case _:
                raise SpecError(
                    "expected a constant integer here (a literal, a quantified index or a "
                    "define of a constant)" + _binding_text(env), expr.span)

    def _eval_bool(self, expr: ast.Expr, env: Mapping[str, int]) -> bool:
        match expr:
            case ast.BoolConst(value=value):
                return value
            case ast.Not(arg=arg):
                return not self._eval_bool(arg, env)
            case ast.Binary(op=op, left=left, right=right):
                a, b = self._eval_bool(left, env), self._eval_bool(right, env)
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
                same = all(self._eval_int(a, env) == self._eval_int(b, env)
                           for a, b in zip(li, ri, strict=True))
                return same if op is ast.CmpOp.EQ else not same
            case ast.Compare(op=op, left=left, right=right):
                return _COMPARE[op](self._eval_int(left, env), self._eval_int(right, env))
            case ast.Name(name=name) if name in self.defines:
                return self._eval_bool(self.defines[name].body, env)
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
                    key = (name, tuple(sorted(env.items())))
                    shared = self._define_uses.get(key)
                    if shared is None:
                        shared = self.expand(self.defines[name].body, env)
                        self._define_uses[key] = shared
                    return shared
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
        for index, (lo, hi) in zip(indices, info.dims, strict=True):
            value = self.const_int(index, env)
            if not lo <= value <= hi:
                raise SpecError(f"index {value} out of range {lo}..{hi} of "
                                f"'{name}'" + _binding_text(env), index.span,
                                hint="exclude it with a guard: forall i in ... if ...: ...")
            values.append(value)
        return element_name(name, tuple(values))

    def quantifier(self, q: ast.Quantifier, env: Mapping[str, int]) -> ast.Expr:
        is_forall = q.kind is ast.QuantKind.FORALL
        op = ast.BinOp.AND if is_forall else ast.BinOp.OR
        result = self.solved_quantifier(q, op, env)
        if result is False:
            # Tried binding by binding.
            terms = [self.body(q.body, b) for b in self.bindings(q.binders, env)
                     if q.guard is None or self.const_bool(q.guard, b)]
            result = ast.balanced(op, terms, q.span) if terms else None
        return ast.BoolConst(is_forall, q.span) if result is None else result

    def solved_quantifier(self, q: ast.Quantifier, op: ast.BinOp,
                          env: Mapping[str, int]) -> ast.Expr | Literal[False] | None:
        """The terms of ``q`` joined with ``op`` where its ranges are closed and its guard is
        absent or solved (``mtdra.spec.guards``); None if there are no terms; False where the
        quantifier must be tried binding by binding."""
        # Imported where quantifiers are expanded: making its classes would lengthen the start
        # of every run, and a spec without quantifiers does not need them.
        from mtdra.spec.guards import Segments, solve_guard

        grid = self.grid(q.binders, env)
        if grid is None:
            return False
        if grid.count == 0:
            return None
        solved = None if q.guard is None else solve_guard(q.guard, grid, env)
        if q.guard is not None and solved is None:
            return False
        if solved is not None and not solved.excluded:
            terms = [self.body(q.body, grid.binding(env, p)) for p in solved.positions]
            return ast.balanced(op, terms, q.span) if terms else None
        # Every binding, or all but a few: a tree over all positions with holes, whose full
        # segments are shared between the expansions of this quantifier.
        holes = () if solved is None else solved.positions
        return self.segment(Segments(q, op, grid, env, holes, self._outer(q, env)),
                            0, grid.count)

    def grid(self, binders: tuple[ast.Binder, ...], env: Mapping[str, int]) -> Grid | None:
        """The bindings of ``binders`` as a grid, if every range is closed (literals and outer
        indices, see ``closed_int``) and the names are distinct; else None. Raises the error
        ``bindings`` raises for a binder that hides a declared name, at the same point."""
        from mtdra.spec.guards import Grid, closed_int  # see solved_quantifier

        names = tuple(b.name for b in binders)
        if len(set(names)) != len(names):
            return None
        los: list[int] = []
        sizes: list[int] = []
        for binder in binders:
            self.check_binder(binder)
            lo, hi = closed_int(binder.lo, env, names), closed_int(binder.hi, env, names)
            if lo is None or hi is None:
                return None
            los.append(lo)
            sizes.append(max(hi - lo + 1, 0))
        count = 1
        for size in sizes:
            count *= size
        if count > limits.MAX_INSTANCES:
            raise _too_many(binders, count)
        return Grid(names, tuple(los), tuple(sizes))

    def segment(self, s: Segments, start: int, stop: int) -> ast.Expr | None:
        """The terms at positions ``start .. stop - 1`` but the holes, joined as the balanced
        tree over the positions; None if all are holes."""
        first_hole = bisect.bisect_left(s.holes, start)
        if first_hole == len(s.holes) or s.holes[first_hole] >= stop:
            return self.full_segment(s, start, stop)
        if stop - start == 1:
            return None
        middle = ast.middle(start, stop)
        left, right = self.segment(s, start, middle), self.segment(s, middle, stop)
        if left is None or right is None:
            return left if right is None else right
        return ast.Binary(s.op, left, right, s.q.span)

    def full_segment(self, s: Segments, start: int, stop: int) -> ast.Expr:
        """Like ``segment`` without holes: the same tree as ``ast.balanced`` of those terms, made
        once for each value of the outer names the body reads. In the paper's singularity rule
        the exclusion of (i, j) leaves all but one segment of each level the same for every
        (i, j), so the rule has n log n nodes for n cells, not n squared."""
        key = (id(s.q), s.grid.los, s.grid.sizes, s.outer, start, stop)
        hit = self._segments.get(key)
        if hit is not None:
            return hit[1]
        if stop - start == 1:
            result = self.body(s.q.body, s.grid.binding(s.env, start))
        else:
            middle = ast.middle(start, stop)
            result = ast.Binary(s.op, self.full_segment(s, start, middle),
                                self.full_segment(s, middle, stop), s.q.span)
        # The quantifier is kept in the value so that its id stays valid.
        self._segments[key] = (s.q, result)
        return result

    def _outer(self, q: ast.Quantifier, env: Mapping[str, int]) -> tuple[int | None, ...]:
        """The values in ``env`` of the names the body of ``q`` reads, its own indices aside:
        the body's expansion at a binding depends on nothing else."""
        own = {b.name for b in q.binders}
        return tuple(env.get(name) for name in self._names_of(q.body) if name not in own)

    def body(self, body: ast.Expr, binding: Mapping[str, int]) -> ast.Expr:
        """``expand(body, binding)``, made once for each value of the indices the body reads
        and shared after that.

        The paper's singularity rule ``exists i, j: a[i][j]' & (forall k, l if (k, l) !=
        (i, j): !a[k][l]')`` expands ``!a[k][l]'`` for every (i, j) and every other (k, l):
        n (n - 1) times over n values of (k, l), for n cells. Shared, each later pass over the
        formulas (the checks, the compilation to BDDs, the rewrite of exclusive groups) sees each
        copy once."""
        key = (id(body), tuple(map(binding.get, self._names_of(body))))
        expanded = self._bodies.get(key)
        if expanded is None:
            expanded = self._bodies[key] = self.expand(body, binding)
        return expanded

    def _names_of(self, body: ast.Expr) -> tuple[str, ...]:
        """Every name in ``body``, indices or not (a value the body does not read only costs a
        miss in the caches keyed by them)."""
        hit = self._names.get(id(body))
        if hit is None:
            # The node is kept in the value so that its id stays valid.
            hit = self._names[id(body)] = (body, ast.names_in(body))
        return hit[1]

    def bindings(self, binders: tuple[ast.Binder, ...],
                 env: Mapping[str, int]) -> list[dict[str, int]]:
        """Every assignment of the binders, in order, later ranges may read earlier indices."""
        results: list[dict[str, int]] = [dict(env)]
        for binder in binders:
            self.check_binder(binder)
            step: list[dict[str, int]] = []
            for partial in results:
                lo, hi = self.const_int(binder.lo, partial), self.const_int(binder.hi, partial)
                if len(step) + hi - lo + 1 > limits.MAX_INSTANCES:
                    raise _too_many(binders, len(step) + hi - lo + 1)
                step.extend({**partial, binder.name: v} for v in range(lo, hi + 1))
            results = step
        return results

    def check_binder(self, binder: ast.Binder) -> None:
        if binder.name in self.scalars or binder.name in self.arrays \
                or binder.name in self.defines:
            raise SpecError(f"quantified index '{binder.name}' hides a declared name",
                            binder.span)

    def undeclared(self, name: str, span: Span | None, env: Mapping[str, int]) -> SpecError:
        known = itertools.chain(self.scalars, self.arrays, self.defines, env)
        close = difflib.get_close_matches(name, sorted(set(known) - {""}), n=1)
        message = f"undeclared name '{name}'"
        if close:
            message += f" (did you mean '{close[0]}'?)"
        return SpecError(message, span)


def balanced_and(terms: list[ast.Expr], span: Span | None) -> ast.Expr:
    """The conjunction of ``terms`` (at least one) as a balanced tree."""
    return ast.balanced(ast.BinOp.AND, terms, span)


def _binding_text(env: Mapping[str, int]) -> str:
    if not env:
        return ""
    return " (with " + ", ".join(f"{k} = {v}" for k, v in env.items()) + ")"


def _fold_arith(e: ast.Arith) -> ast.Expr:
    if isinstance(e.left, ast.IntConst) and isinstance(e.right, ast.IntConst):
        a, b = e.left.value, e.right.value
        return ast.IntConst(a + b if e.op is ast.ArithOp.ADD else a - b, e.span)
    return e


def _fold_compare(e: ast.Compare) -> ast.Expr:
    if isinstance(e.left, ast.IntConst) and isinstance(e.right, ast.IntConst):
        return ast.BoolConst(_COMPARE[e.op](e.left.value, e.right.value), e.span)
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
