"""AST → canonical DSL text, such that ``parse_text(print_spec(s)) == s``.

Parentheses are written only where precedence needs them, except that a comparison under a
prefix operator is parenthesized for the reader (``!(x = 1)`` rather than ``!x = 1``). The
precedence levels match ``grammar/mtdra.lark``.
"""

from __future__ import annotations

from typing import assert_never

from mtdra.spec import ast

# Precedence levels, loosest first.
QUANT, IFF, IMPLIES, OR, AND, UNTIL, UNARY, COMPARE, SUM, POSTFIX, ATOM = range(11)

_BIN_LEVEL = {ast.BinOp.IFF: IFF, ast.BinOp.IMPLIES: IMPLIES, ast.BinOp.OR: OR,
              ast.BinOp.AND: AND}
_RIGHT_ASSOC = {ast.BinOp.IFF, ast.BinOp.IMPLIES}


def print_expr(expr: ast.Expr) -> str:
    return _expr(expr)[0]


def _wrap(expr: ast.Expr, level: int) -> str:
    text, own = _expr(expr)
    return text if own >= level else f"({text})"


def _prefix_arg(expr: ast.Expr) -> str:
    text, own = _expr(expr)
    if own < UNARY or isinstance(expr, ast.Compare):
        return f"({text})"
    return text


def _expr(expr: ast.Expr) -> tuple[str, int]:
    match expr:
        case ast.BoolConst(value=value):
            return ("true" if value else "false"), ATOM
        case ast.IntConst(value=value):
            return str(value), ATOM
        case ast.Name(name=name):
            return name, ATOM
        case ast.Index(base=base, indices=indices):
            return base.name + "".join(f"[{_wrap(i, SUM)}]" for i in indices), ATOM
        case ast.Tuple(items=items):
            return "(" + ", ".join(_wrap(i, QUANT) for i in items) + ")", ATOM
        case ast.Next(arg=arg):
            text, own = _expr(arg)
            if own >= POSTFIX:
                return f"{text}'", POSTFIX
            return f"X {_prefix_arg(arg)}", UNARY
        case ast.Not(arg=arg):
            return f"!{_prefix_arg(arg)}", UNARY
        case ast.Temporal(op=op, arg=arg):
            return f"{op.value} {_prefix_arg(arg)}", UNARY
        case ast.Binary(op=op, left=left, right=right):
            level = _BIN_LEVEL[op]
            if op in _RIGHT_ASSOC:
                lhs, rhs = _wrap(left, level + 1), _wrap(right, level)
            else:
                lhs, rhs = _wrap(left, level), _wrap(right, level + 1)
            return f"{lhs} {op.value} {rhs}", level
        case ast.Until(left=left, right=right):
            return f"{_wrap(left, UNARY)} U {_wrap(right, UNTIL)}", UNTIL
        case ast.Compare(op=op, left=left, right=right):
            return f"{_wrap(left, SUM)} {op.value} {_wrap(right, SUM)}", COMPARE
        case ast.Arith(op=op, left=left, right=right):
            return f"{_wrap(left, SUM)} {op.value} {_wrap(right, POSTFIX)}", SUM
        case ast.Quantifier(kind=kind, binders=binders, guard=guard, body=body):
            parts = ", ".join(
                f"{b.name} in {_wrap(b.lo, SUM)}..{_wrap(b.hi, SUM)}" for b in binders)
            guard_text = f" if {_wrap(guard, IFF)}" if guard is not None else ""
            return f"{kind.value} {parts}{guard_text}: {_wrap(body, QUANT)}", QUANT
        case _:
            assert_never(expr)


def _bound(bound: ast.Bound) -> str:
    """A bound as written: a literal as its digits, a term at the level the grammar reads
    there (``sum``)."""
    return str(bound) if isinstance(bound, int) else _wrap(bound, SUM)


def _range(lo: ast.Bound, hi: ast.Bound) -> str:
    return f"{_bound(lo)}..{_bound(hi)}"


def _type(t: ast.VarType | None) -> str:
    match t:
        case None:
            return ""
        case ast.BoolType():
            return " : bool"
        case ast.IntType(lo=lo, hi=hi):
            return f" : {_range(lo, hi)}"
        case _:
            assert_never(t)


def print_statement(stmt: ast.Statement) -> str:
    match stmt:
        case ast.VarDecl(owner=owner, names=names, type=vtype):
            decls = ", ".join(
                d.name + "".join(f"[{_range(dim.lo, dim.hi)}]" for dim in d.dims) for d in names)
            return f"{owner.value} {decls}{_type(vtype)}"
        case ast.Define(name=name, body=body):
            return f"define {name} := {print_expr(body)}"
        case ast.Part(side=side, name=name, formula=formula):
            label = f"{name}: " if name is not None else ""
            return f"{side.value} {label}{print_expr(formula)}"
        case _:
            assert_never(stmt)


def print_spec(spec: ast.Spec) -> str:
    lines = [f"spec {spec.name}"] if spec.name is not None else []
    lines.extend(print_statement(s) for s in spec.statements)
    return "\n".join(lines) + "\n"
