"""Surface AST → checked ``GR1Spec``.

Checks, each reported as ``SpecError`` with the position of the offending text: duplicate
names, bounds of declarations that are not constant integers, empty ranges, ``define`` cycles,
undeclared names (with a did-you-mean), type errors (boolean against integer), literals outside
a variable's domain, nested ``next``, and the GR(1) shape of every part. Then each
assume/guarantee is split at its top-level ``&`` and each conjunct classified:

* init — no temporal operator and no next;
* safety — ``G φ`` with φ free of temporal operators (next allowed, not nested);
* liveness — ``G F φ`` with the same condition on φ;
* nested reachability (guarantees only) — ``F(p1 & F(p2 & … F pn))`` with state predicates
  ``pk`` (the paper's Eq. 17). It is rewritten into GR(1) with a system memory variable
  ``<part>_stage : 0..n`` that counts how many of ``p1 … pn`` have been met, in order, before
  the current step: init ``stage = 0``; safety ``stage' = stage + (number of consecutive
  p's true now, starting at p_{stage+1})``; liveness ``G F stage = n``. The counter only reads
  current values, so the rewrite is valid under Moore semantics too.

Ownership rules follow Slugs: an init assumption reads environment variables only; a safety
assumption may read everything now but only environment variables next; guarantees and liveness
assumptions may read anything.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import assert_never

from mtdra.errors import Span, SpecError
from mtdra.spec import ast, limits
from mtdra.spec.expand import ArrayInfo, Expander, balanced_and, element_name, tree_size
from mtdra.spec.gr1spec import GR1Part, GR1Spec, Kind, Variable
from mtdra.spec.parser import NESTED_TOO_DEEPLY

BOUND_RULE = ("a bound may use integer literals, '+', '-', parentheses and defines of constant "
              "integers written above the declaration")

ALLOWED_FORMS = ("allowed forms: an init formula (no temporal operator), G φ, G F φ, and for "
                 "guarantees F(p1 & F(p2 & ... F pn)); φ may use next, not nested")


@dataclass(frozen=True, slots=True)
class Checked:
    """The result of checking: the GR(1) spec and the rewrites done on the way."""

    spec: GR1Spec
    rewrites: tuple[str, ...]


def check_spec(tree: ast.Spec, source: str = "", filename: str | None = None) -> Checked:
    """Check a parsed spec; raise ``SpecError`` (located in ``filename``) on the first error."""
    try:
        return _Checker(tree, source, filename).run()
    except SpecError as error:
        raise error.located(filename, source) from None
    except RecursionError:
        raise SpecError(NESTED_TOO_DEEPLY, filename=filename, source=source) from None


class _Checker:
    def __init__(self, tree: ast.Spec, source: str, filename: str | None) -> None:
        self.tree = tree
        self.source = source
        self.filename = filename
        self.variables: list[Variable] = []
        self.owner_of: dict[str, ast.Owner] = {}
        self.scalars: dict[str, bool] = {}
        self.arrays: dict[str, ArrayInfo] = {}
        self.defines: dict[str, ast.Define] = {}
        self.declared_at: dict[str, Span | None] = {}
        self.rewrites: list[str] = []
        self.types: dict[int, tuple[ast.Expr, bool]] = {}
        # Every define (the first of a name) and every declared name in the file, wherever it
        # stands: they say why a bound may not read a name (see ``bound_error``).
        self.all_defines: dict[str, ast.Define] = {}
        self.all_variables: set[str] = set()
        self.define_values: dict[str, int] = {}  # defines evaluated for bounds
        self.evaluating: set[str] = set()  # defines whose value for a bound is being computed

    def run(self) -> Checked:
        for stmt in self.tree.statements:
            if isinstance(stmt, ast.Define):
                self.all_defines.setdefault(stmt.name, stmt)
            elif isinstance(stmt, ast.VarDecl):
                self.all_variables.update(d.name for d in stmt.names)
        for stmt in self.tree.statements:
            match stmt:
                case ast.VarDecl():
                    self.declare(stmt)
                case ast.Define():
                    self.claim(stmt.name, stmt.span)
                    self.defines[stmt.name] = stmt
                case ast.Part():
                    pass
                case _:
                    assert_never(stmt)
        self.check_define_cycles()
        expander = Expander(self.scalars, self.arrays, self.defines)
        for define in self.defines.values():
            # Expanding once reports undeclared names at the define itself.
            expander.expand(define.body, {})
        parts: list[GR1Part] = []
        counter = {ast.Side.ASSUME: 0, ast.Side.GUARANTEE: 0}
        for stmt in self.tree.statements:
            if isinstance(stmt, ast.Part):
                counter[stmt.side] += 1
                parts.extend(self.part(stmt, expander, counter[stmt.side]))
        spec = GR1Spec(self.tree.name, tuple(self.variables), tuple(parts), self.source,
                       self.filename)
        return Checked(spec, tuple(self.rewrites))

    # -- declarations --------------------------------------------------------------------------

    def claim(self, name: str, span: Span | None) -> None:
        if name in self.declared_at:
            first = self.declared_at[name]
            where = f" (first declared on line {first.line})" if first else ""
            raise SpecError(f"'{name}' is declared twice{where}", span)
        self.declared_at[name] = span

    def declare(self, decl: ast.VarDecl) -> None:
        """Declare the variables of ``decl``. Called in the order of the statements, so that
        ``self.defines`` holds the defines above ``decl``: the only ones its bounds may read."""
        match decl.type:
            case None | ast.BoolType():
                is_bool, lo, hi = True, 0, 1
            case ast.IntType():
                is_bool = False
                lo, hi = self.bound(decl.type.lo), self.bound(decl.type.hi)
                if lo > hi:
                    raise SpecError(f"empty range {lo}..{hi}", decl.type.span)
                if hi - lo + 1 > limits.MAX_DOMAIN:
                    raise SpecError(f"a domain of {hi - lo + 1:,} values (at most "
                                    f"{limits.MAX_DOMAIN:,})", decl.type.span,
                                    hint="integers are compiled value by value; scale the "
                                         "quantity down or split it into several variables")
            case _:
                assert_never(decl.type)
        for d in decl.names:
            self.claim(d.name, d.span)
            dims: list[tuple[int, int]] = []
            for dim in d.dims:
                dim_lo, dim_hi = self.bound(dim.lo), self.bound(dim.hi)
                if dim_lo > dim_hi:
                    raise SpecError(f"empty array dimension {dim_lo}..{dim_hi}", dim.span)
                dims.append((dim_lo, dim_hi))
            elements = 1
            for dim_lo, dim_hi in dims:
                elements *= dim_hi - dim_lo + 1
            if elements > limits.MAX_INSTANCES or \
                    len(self.variables) + elements > limits.MAX_VARIABLES:
                raise SpecError(f"this declaration makes the spec's variables more than "
                                f"{limits.MAX_VARIABLES:,} (it declares {elements:,})", d.span)
            if dims:
                self.arrays[d.name] = ArrayInfo(tuple(dims), is_bool)
            for indices in _index_tuples(tuple(dims)):
                name = element_name(d.name, indices)
                self.scalars[name] = is_bool
                self.variables.append(Variable(name, decl.owner, lo, hi, is_bool))
                self.owner_of[name] = decl.owner

    # -- bounds of declarations ----------------------------------------------------------------

    def bound(self, bound: ast.Bound) -> int:
        """The value of a bound of an integer type or an array dimension. A bound is a constant
        integer term: literals, ``+``, ``-`` and defines above the declaration whose bodies are
        such terms in turn. Any other bound is a ``SpecError`` located in the bound."""
        if isinstance(bound, int):
            return bound
        return self.bound_value(bound, None, None)

    def bound_value(self, e: ast.Expr, via: ast.Name | None, within: str | None) -> int:
        """The value of ``e``, a bound or a part of one. ``via`` is the define's name written
        in the bound through which the evaluation reached ``e`` (None in the bound itself), and
        ``within`` the define whose body holds ``e``: an error inside a define's body is
        reported at ``via``, in the declaration that failed, and names the cause."""
        match e:
            case ast.IntConst(value=value):
                return value
            case ast.Arith(op=op, left=left, right=right):
                a = self.bound_value(left, via, within)
                b = self.bound_value(right, via, within)
                return a + b if op is ast.ArithOp.ADD else a - b
            case ast.Name(name=name) if name in self.defines:
                return self.define_value(e, via)
            case _:
                raise self.bound_error(e, via, within)

    def define_value(self, use: ast.Name, via: ast.Name | None) -> int:
        """The value of the define ``use`` names, computed once. Its body may read only
        defines above the declaration too; one that reads itself is the cycle error that
        ``check_define_cycles`` would report later."""
        name = use.name
        value = self.define_values.get(name)
        if value is None:
            if name in self.evaluating:
                self.check_define_cycles()
                raise AssertionError(f"define '{name}' reads itself but forms no cycle")
            self.evaluating.add(name)
            try:
                value = self.bound_value(self.defines[name].body,
                                         use if via is None else via, name)
            finally:
                self.evaluating.discard(name)
            self.define_values[name] = value
        return value

    def bound_error(self, e: ast.Expr, via: ast.Name | None, within: str | None) -> SpecError:
        """The error for ``e``, which is not a constant integer term, met while evaluating a
        bound (``via`` and ``within`` as in ``bound_value``)."""
        top: str  # the message when ``e`` stands in the bound itself
        inner: str  # the cause when ``e`` stands in the body of a define the bound reads
        if isinstance(e, ast.Name):
            name = e.name
            later = self.all_defines.get(name)
            if later is not None:
                where = f" on line {later.span.line}" if later.span is not None else ""
                top = f"define '{name}' is used before its definition{where}"
                inner = f"it reads define '{name}', defined below the declaration{where}"
            elif name in self.all_variables:
                top = f"'{name}' is a variable, not a constant"
                inner = f"it reads variable '{name}'"
            else:
                known = sorted({*self.all_defines, *self.all_variables})
                close = difflib.get_close_matches(name, known, n=1)
                top = f"undeclared name '{name}'"
                if close:
                    top += f" (did you mean '{close[0]}'?)"
                inner = f"it reads undeclared name '{name}'"
        else:
            what = _not_an_integer(e)
            top = f"expected a constant integer, found {what}"
            is_body = within is not None and e is self.defines[within].body
            inner = f"it is {what}" if is_body else f"it contains {what}"
        if via is None:
            return SpecError(top, e.span, hint=BOUND_RULE)
        if within is not None and within != via.name:
            inner += f" (in the definition of '{within}')"
        return SpecError(f"define '{via.name}' is not a constant integer: {inner}", via.span,
                         hint=BOUND_RULE)

    def check_define_cycles(self) -> None:
        state: dict[str, int] = {}  # 1 = on the current path, 2 = done
        for name in self.defines:
            if name not in state:
                self._visit_define(name, [name], state)

    def _visit_define(self, name: str, path: list[str], state: dict[str, int]) -> None:
        # A method, not a function nested in check_define_cycles: a nested function that calls
        # itself is a reference cycle, which would keep the checker and the whole syntax tree
        # alive until the garbage collector next runs.
        state[name] = 1
        for used in ast.names_in(self.defines[name].body):
            if used not in self.defines:
                continue
            if state.get(used) == 1:
                cycle = " -> ".join([*path[path.index(used):], used])
                raise SpecError(f"define cycle: {cycle}", self.defines[used].span)
            if used not in state:
                self._visit_define(used, [*path, used], state)
        state[name] = 2

    # -- parts ---------------------------------------------------------------------------------

    def part(self, part: ast.Part, expander: Expander, number: int) -> list[GR1Part]:
        """Classify the conjuncts of one statement.

        Init and safety conjuncts of one statement are joined again into one part each (their
        conjunction means the same); liveness conjuncts stay separate, since G F a & G F b is
        not G F (a & b).
        """
        formula = expander.expand(part.formula, {})
        if tree_size(formula, limits.MAX_PART_NODES) is None:
            raise SpecError(f"with its defines and quantifiers expanded, this part has more than "
                            f"{limits.MAX_PART_NODES:,} operators and operands", part.span,
                            hint="a define used several times is copied at each use; "
                                 "split the part, or write the repeated formula once")
        classified: list[GR1Part] = []
        for conjunct in _conjuncts(formula):
            classified.extend(self.classify(part, conjunct, number))
        joined: dict[Kind, list[GR1Part]] = {}
        results: list[GR1Part | Kind] = []
        for p in classified:
            if p.kind is Kind.LIVENESS or p.note is not None:
                results.append(p)
            else:
                if p.kind not in joined:
                    joined[p.kind] = []
                    results.append(p.kind)  # placeholder: the joined part goes here
                joined[p.kind].append(p)
        parts: list[GR1Part] = []
        for item in results:
            if isinstance(item, GR1Part):
                parts.append(item)
                continue
            group = joined[item]
            if len(group) == 1:
                parts.append(group[0])
            else:
                formula = balanced_and([p.formula for p in group], part.span)
                parts.append(GR1Part(part.side, item, part.name, formula, part.span))
        return parts

    def classify(self, part: ast.Part, f: ast.Expr, number: int) -> list[GR1Part]:
        side = part.side
        match f:
            case ast.Temporal(op=ast.TempOp.ALWAYS, arg=ast.Temporal(op=ast.TempOp.EVENTUALLY,
                                                                     arg=body)):
                self.plain(body, allow_next=True)
                return [GR1Part(side, Kind.LIVENESS, part.name, body, f.span)]
            case ast.Temporal(op=ast.TempOp.ALWAYS, arg=body):
                self.plain(body, allow_next=True, owners=(side, Kind.SAFETY))
                return [GR1Part(side, Kind.SAFETY, part.name, body, f.span)]
            case ast.Temporal(op=ast.TempOp.EVENTUALLY):
                stages = self.reach_chain(f)
                if stages is None:
                    raise SpecError("this formula is not GR(1): F must be G F φ or a nested "
                                    "reachability F(p1 & F(p2 & ... F pn))", f.span,
                                    hint=ALLOWED_FORMS)
                if side is ast.Side.ASSUME:
                    raise SpecError("nested reachability is allowed in guarantees only; write "
                                    "the assumption as G F φ", f.span, hint=ALLOWED_FORMS)
                return self.rewrite_reach(part, stages, f, number)
            case _:
                self.plain(f, allow_next=False, context="an init formula",
                           owners=(side, Kind.INIT))
                return [GR1Part(side, Kind.INIT, part.name, f, f.span)]

    def plain(self, f: ast.Expr, *, allow_next: bool, context: str = "",
              owners: tuple[ast.Side, Kind] | None = None) -> None:
        """Check that ``f`` is free of temporal operators, and its types and literals; with
        ``owners`` (the side and kind of the part), also the ownership rules. Errors come in
        that order: the first misplaced operator, then types, then ownership."""
        owner_error: SpecError | None = None
        for node, under_next in _walk(f):
            if isinstance(node, ast.Name):
                if owners is not None and owner_error is None:
                    owner_error = self.owner_error(owners, node, under_next)
            elif isinstance(node, ast.Next):
                if not allow_next:
                    raise SpecError(f"next is not allowed in {context or 'this formula'}",
                                    node.span, hint="init parts read current values only")
                if under_next:
                    raise SpecError("next may not be nested", node.span)
            elif isinstance(node, ast.Temporal | ast.Until):
                op = "U" if isinstance(node, ast.Until) else node.op.value
                raise SpecError(f"temporal operator '{op}' not allowed here: this formula "
                                "is not GR(1)", node.span, hint=ALLOWED_FORMS)
        self.type_of(f, expect_bool=True)
        if owner_error is not None:
            raise owner_error

    def type_of(self, e: ast.Expr, *, expect_bool: bool | None = None) -> bool:
        """Return True for a boolean expression, False for an integer one; check literals.
        Each node is checked once: the expander shares the copies of a quantifier's body."""
        hit = self.types.get(id(e))
        if hit is None:
            # The node is kept in the value so that its id stays valid.
            hit = self.types[id(e)] = (e, self._type_of(e))
        result = hit[1]
        if expect_bool is not None and result != expect_bool:
            raise SpecError(f"expected {_a(expect_bool)}, found {_a(result)}", e.span)
        return result

    def _type_of(self, e: ast.Expr) -> bool:
        result: bool
        match e:
            case ast.BoolConst():
                result = True
            case ast.IntConst():
                result = False
            case ast.Name(name=name):
                result = self.scalars[name]
            case ast.Next(arg=arg):
                result = self.type_of(arg)
            case ast.Not(arg=arg):
                self.type_of(arg, expect_bool=True)
                result = True
            case ast.Binary(left=left, right=right):
                self.type_of(left, expect_bool=True)
                self.type_of(right, expect_bool=True)
                result = True
            case ast.Arith(left=left, right=right):
                self.type_of(left, expect_bool=False)
                self.type_of(right, expect_bool=False)
                result = False
            case ast.Compare(op=op, left=left, right=right):
                lt = self.type_of(left)
                rt = self.type_of(right)
                if lt != rt:
                    raise SpecError(f"cannot compare {_a(lt)} with {_a(rt)}", e.span)
                if lt and op not in (ast.CmpOp.EQ, ast.CmpOp.NE):
                    raise SpecError(f"'{op.value}' compares integers, not booleans", e.span)
                if op in (ast.CmpOp.EQ, ast.CmpOp.NE):
                    self.literal_in_domain(left, right)
                    self.literal_in_domain(right, left)
                result = True
            case ast.Temporal() | ast.Until():
                self.type_of(e.arg if isinstance(e, ast.Temporal) else e.left, expect_bool=True)
                result = True
            case ast.Index() | ast.Tuple() | ast.Quantifier():
                raise AssertionError("expanded formulas have no arrays, tuples or quantifiers")
            case _:
                assert_never(e)
        return result

    def literal_in_domain(self, var_side: ast.Expr, lit_side: ast.Expr) -> None:
        inner = var_side.arg if isinstance(var_side, ast.Next) else var_side
        if not (isinstance(inner, ast.Name) and isinstance(lit_side, ast.IntConst)):
            return
        var = next(v for v in self.variables if v.name == inner.name)
        if not var.lo <= lit_side.value <= var.hi:
            raise SpecError(f"{lit_side.value} is outside the domain {var.lo}..{var.hi} of "
                            f"'{var.name}'", lit_side.span)

    def owner_error(self, owners: tuple[ast.Side, Kind], node: ast.Name,
                    under_next: bool) -> SpecError | None:
        """The error of reading ``node`` in a part of this side and kind, if it breaks a rule."""
        side, kind = owners
        if side is not ast.Side.ASSUME or kind is Kind.LIVENESS \
                or self.owner_of.get(node.name) is not ast.Owner.SYS:
            return None
        if kind is Kind.INIT:
            return SpecError(f"an init assumption may read environment variables only, not "
                             f"system variable '{node.name}'", node.span,
                             hint="move it to a guarantee")
        if under_next:
            return SpecError(f"an assumption may not constrain the next value of system "
                             f"variable '{node.name}'", node.span,
                             hint="the environment moves first: its safety may read the "
                                  "system's current values and its own next values")
        return None

    # -- nested reachability -------------------------------------------------------------------

    def reach_chain(self, f: ast.Expr) -> list[ast.Expr] | None:
        """Return [p1, ..., pn] if ``f`` is F(p1 & F(p2 & ... F pn)), else None."""
        stages: list[ast.Expr] = []
        current: ast.Expr | None = f
        while current is not None:
            if not (isinstance(current, ast.Temporal)
                    and current.op is ast.TempOp.EVENTUALLY):
                return None
            conjuncts = list(_conjuncts(current.arg))
            inner = [c for c in conjuncts if _has_temporal(c)]
            here = [c for c in conjuncts if not _has_temporal(c)]
            if len(inner) > 1 or not here:
                return None
            stage = here[0]
            for c in here[1:]:
                stage = ast.Binary(ast.BinOp.AND, stage, c, c.span)
            self.plain(stage, allow_next=False, context="a reachability target")
            stages.append(stage)
            current = inner[0] if inner else None
        return stages

    def rewrite_reach(self, part: ast.Part, stages: list[ast.Expr], f: ast.Expr,
                      number: int) -> list[GR1Part]:
        base = part.name or f"reach{number}"
        name = f"{base}_stage"
        while name in self.declared_at:
            name = "_" + name
        self.declared_at[name] = None
        n = len(stages)
        var = Variable(name, ast.Owner.SYS, 0, n, is_bool=False, auxiliary=True)
        self.variables.append(var)
        self.owner_of[name] = var.owner
        self.scalars[name] = False
        span = f.span
        stage = ast.Name(name, span)

        def eq(e: ast.Expr, k: int) -> ast.Expr:
            return ast.Compare(ast.CmpOp.EQ, e, ast.IntConst(k, span), span)

        def conj(items: list[ast.Expr]) -> ast.Expr:
            result = items[0]
            for item in items[1:]:
                result = ast.Binary(ast.BinOp.AND, result, item, span)
            return result

        rules: list[ast.Expr] = []
        for k in range(n + 1):
            options: list[ast.Expr] = []
            for reached in range(k, n + 1):
                met = stages[k:reached]
                missed = [ast.Not(stages[reached], span)] if reached < n else []
                condition = met + missed
                target = eq(ast.Next(stage, span), reached)
                if condition:
                    options.append(ast.Binary(ast.BinOp.IMPLIES, conj(condition), target, span))
                else:
                    options.append(target)
            rules.append(ast.Binary(ast.BinOp.IMPLIES, eq(stage, k), conj(options), span))
        note = f"rewrite of nested reachability with {n} stage{'s' if n != 1 else ''}"
        self.rewrites.append(
            f"{part.name or f'guarantee #{number}'}: nested reachability of {n} target"
            f"{'s' if n != 1 else ''} becomes memory "
            f"'{name} : 0..{n}' (the number of targets met in order before the current step), "
            f"init {name} = 0, a safety rule that counts, and the liveness G F {name} = {n}")
        return [
            GR1Part(part.side, Kind.INIT, part.name, eq(stage, 0), span, note),
            GR1Part(part.side, Kind.SAFETY, part.name, conj(rules), span, note),
            GR1Part(part.side, Kind.LIVENESS, part.name, eq(stage, n), span, note),
        ]


def _a(is_bool: bool) -> str:
    return "a boolean" if is_bool else "an integer"


def _not_an_integer(e: ast.Expr) -> str:
    """What ``e`` is, for the error of a bound that is not an integer term."""
    match e:
        case ast.Index():
            return "an array element"
        case ast.Next():
            return "a next value"
        case ast.Tuple():
            return "a tuple"
        case _:
            return "a boolean"


def _index_tuples(dims: tuple[tuple[int, int], ...]) -> Iterator[tuple[int, ...]]:
    """Every index tuple of an array with dimensions ``(lo, hi)``, the last varying fastest."""
    if not dims:
        yield ()
        return
    (lo, hi), *rest = dims
    for i in range(lo, hi + 1):
        for tail in _index_tuples(tuple(rest)):
            yield (i, *tail)


def _conjuncts(f: ast.Expr) -> Iterator[ast.Expr]:
    """The top-level conjuncts of ``f``, left to right (iterative: chains may be long)."""
    stack = [f]
    while stack:
        e = stack.pop()
        if isinstance(e, ast.Binary) and e.op is ast.BinOp.AND:
            stack.append(e.right)
            stack.append(e.left)
        else:
            yield e


def _walk(e: ast.Expr, under_next: bool = False) -> Iterator[tuple[ast.Expr, bool]]:
    """Every node, parents before children and left to right, with whether it stands under a
    ``Next``; a node met again in the same position (a copy shared by the expander) is not
    walked again. Iterative: nested generators would cost one step per level for every
    node."""
    stack = [(e, under_next)]
    seen: set[tuple[int, bool]] = set()
    while stack:
        node, below = stack.pop()
        if (id(node), below) in seen:
            continue
        seen.add((id(node), below))
        yield node, below
        inner = below or isinstance(node, ast.Next)
        stack.extend((child, inner) for child in reversed(ast.children(node)))


def _has_temporal(e: ast.Expr) -> bool:
    return any(isinstance(n, ast.Temporal | ast.Until) for n, _ in _walk(e))
