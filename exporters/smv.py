"""Export a ``GR1Spec`` to NuSMV 2.5 (``.smv``): the game's variables and its GR(1) formula.

The module declares every variable (environment ones first, as comments say) with no
constraint, and states the GR(1) implication as one ``LTLSPEC``:
``(θe & G ρe & G F Je…) -> (θs & G ρs & G F Js…)``. NuSMV's LTL has no next *value*, so
history variables ``prev_x`` hold the previous values and a transition predicate is read at
the state it enters (:func:`history`, :func:`render`). It is an export of the formula, not
of the game: model checking it asks whether *every* behaviour satisfies the implication
(the closed loop of a strategy is :mod:`mtdra.exporters.smv_loop`). Only NuSMV 2.5 syntax is
used (no nuXmv features).
Names ``a[2][3]`` are written ``a__2__3`` (:func:`smv_name`).
"""

from __future__ import annotations

from mtdra.exporters.common import BINOP_SYMBOLS, CMPOP_SYMBOLS, ExportError, is_int_term, push_next
from mtdra.spec.ast import (
    Arith,
    Binary,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    IntConst,
    Name,
    Next,
    Not,
)
from mtdra.spec.gr1spec import GR1Spec, Variable

RESERVED = frozenset({"MODULE", "VAR", "IVAR", "DEFINE", "ASSIGN", "INIT", "TRANS", "INVAR",
                      "LTLSPEC", "SPEC", "CTLSPEC", "INVARSPEC", "TRUE", "FALSE", "next",
                      "init", "case", "esac", "boolean", "integer", "X", "G", "F", "U", "V",
                      "Y", "Z", "H", "O", "S", "T", "A", "E", "AX", "AG", "AF", "EX", "EG",
                      "EF", "xor", "xnor", "mod", "in", "union", "self", "process", "word",
                      "array", "of", "FAIRNESS", "JUSTICE", "COMPASSION", "main", "s", "ok"})


def smv_name(name: str) -> str:
    """An SMV identifier for our name: ``a[2][-3]`` is written ``a__2__m3``; a reserved word
    (or a name the closed loop uses, ``s`` and ``ok``) gets a ``_v`` suffix."""
    text = name.replace("][", "__").replace("[", "__").replace("]", "").replace("-", "m")
    return text + "_v" if text in RESERVED else text


def declaration(variable: Variable) -> str:
    kind = "boolean" if variable.is_bool else f"{variable.lo}..{variable.hi}"
    return f"{smv_name(variable.name)} : {kind};"


def render(expr: Expr, spec: GR1Spec, mode: str = "prev") -> str:
    """A core formula in SMV syntax. NuSMV's LTL cannot compare a next value with a current
    one, so by default (``mode="prev"``) a transition predicate is written as a predicate of
    the state it enters: ``x`` reads the history variable ``prev_x`` and ``x'`` reads ``x``
    (see :func:`history`). ``mode="next"`` writes ``next(x)``, for TRANS and ASSIGN."""
    return _render(push_next(expr), spec, mode)


def prev_name(name: str) -> str:
    return "prev_" + smv_name(name)


def history(variables: tuple[Variable, ...]) -> tuple[list[str], list[str]]:
    """VAR and ASSIGN lines of ``started`` (false in the first state only) and of a copy
    ``prev_x`` of each variable's previous value."""
    var = ["  started : boolean;"]
    var += [f"  {declaration(v).replace(smv_name(v.name), prev_name(v.name), 1)}"
            for v in variables]
    assign = ["  init(started) := FALSE;", "  next(started) := TRUE;"]
    for v in variables:
        assign.append(f"  init({prev_name(v.name)}) := {'FALSE' if v.is_bool else v.lo};")
        assign.append(f"  next({prev_name(v.name)}) := {smv_name(v.name)};")
    return var, assign


def _render(expr: Expr, spec: GR1Spec, nxt: str) -> str:
    match expr:
        case BoolConst(value=value):
            return "TRUE" if value else "FALSE"
        case IntConst(value=value):
            return str(value)
        case Name(name=name):
            return prev_name(name) if nxt == "prev" else smv_name(name)
        case Next(arg=Name(name=name)):
            return f"next({smv_name(name)})" if nxt == "next" else smv_name(name)
        case Not(arg=arg):
            return f"!({_render(arg, spec, nxt)})"
        case Binary(op=op, left=left, right=right):
            return f"({_render(left, spec, nxt)} {BINOP_SYMBOLS[op]} {_render(right, spec, nxt)})"
        case Compare(op=op, left=left, right=right):
            a, b = _render(left, spec, nxt), _render(right, spec, nxt)
            if is_int_term(left, spec):
                return f"({a} {CMPOP_SYMBOLS[op]} {b})"
            if op is CmpOp.EQ:
                return f"({a} <-> {b})"
            if op is CmpOp.NE:
                return f"({a} xor {b})"
            raise ExportError(f"ordering comparison {op.value!r} between two formulas")
        case Arith(op=op, left=left, right=right):
            return f"({_render(left, spec, nxt)} {op.value} {_render(right, spec, nxt)})"
        case _:
            raise ExportError(f"not a core formula node: {type(expr).__name__}")


def conjunction(formulas: tuple[Expr, ...], spec: GR1Spec, mode: str = "prev",
                wrap: str = "{}") -> str:
    """``f1 & f2 & …`` (``TRUE`` when empty), each put into ``wrap``."""
    if not formulas:
        return "TRUE"
    return " & ".join(wrap.format(render(f, spec, mode)) for f in formulas)


def gr1_formula(spec: GR1Spec) -> str:
    """The GR(1) implication as an LTL formula over a model with :func:`history`: init parts
    hold in the first state, safety and liveness are read on each step (s, s') at s'."""
    def side(init: tuple[Expr, ...], safety: tuple[Expr, ...],
             liveness: tuple[Expr, ...]) -> str:
        return " & ".join([f"({conjunction(init, spec, 'current')})",
                           f"G (started -> ({conjunction(safety, spec)}))",
                           f"({conjunction(liveness, spec, wrap='G F (started & {})')})"])
    assumptions = side(spec.env_init, spec.env_safety, spec.env_liveness)
    guarantees = side(spec.sys_init, spec.sys_safety, spec.sys_liveness)
    return f"({assumptions})\n  -> ({guarantees})"


def export_spec(spec: GR1Spec) -> str:
    """The spec as an SMV module with its GR(1) formula as an LTLSPEC."""
    lines = [f"-- {spec.name or 'spec'}: exported by mtdra (NuSMV 2.5)", "MODULE main", "VAR"]
    lines += ["  -- environment (inputs)"] + [f"  {declaration(v)}" for v in spec.env_vars]
    lines += ["  -- system (outputs)"] + [f"  {declaration(v)}" for v in spec.sys_vars]
    var, assign = history(spec.variables)
    lines += ["  -- previous values, to read transition predicates", *var, "ASSIGN", *assign]
    lines += ["LTLSPEC", f"  {gr1_formula(spec)}"]
    return "\n".join(lines) + "\n"
