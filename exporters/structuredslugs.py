"""Export a ``GR1Spec`` to Slugs' structured input format (``.structuredslugs``).

Format: Slugs' ``doc/input_formats.md`` and ``tools/StructuredSlugsParser/compiler.py``.
Sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS] [SYS_TRANS] [ENV_LIVENESS]
[SYS_LIVENESS]``, one formula per line (a section is the conjunction of its lines; liveness
lines are separate ``GF`` goals, which may read primed values as in our semantics). Integers are
declared ``x:lo...hi``.

Slugs' compiler has no subtraction and no negative numerals, so every comparison is first
brought to the form ``Σ plus + k1 op Σ minus + k2`` with nonnegative ``k1, k2`` (the same
comparison over unbounded integers, which is also how Slugs computes: its adders widen).
Negative domain bounds cannot be written and raise ``ExportError``.
Formulas are fully parenthesized; names are mangled by :mod:`mtdra.formats.slugs_names`.
"""

from __future__ import annotations

from mtdra.exporters.common import (
    BINOP_SYMBOLS,
    CMPOP_SYMBOLS,
    ExportError,
    is_int_term,
    linear_form,
    push_next,
    subtract,
)
from mtdra.formats.slugs_names import to_slugs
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
    Owner,
)
from mtdra.spec.gr1spec import GR1Spec, Variable

SECTIONS = ("ENV_INIT", "SYS_INIT", "ENV_TRANS", "SYS_TRANS", "ENV_LIVENESS", "SYS_LIVENESS")


def section_parts(spec: GR1Spec) -> dict[str, tuple[Expr, ...]]:
    """The spec's formulas per Slugs section."""
    return {"ENV_INIT": spec.env_init, "SYS_INIT": spec.sys_init,
            "ENV_TRANS": spec.env_safety, "SYS_TRANS": spec.sys_safety,
            "ENV_LIVENESS": spec.env_liveness, "SYS_LIVENESS": spec.sys_liveness}


def declaration(variable: Variable) -> str:
    if variable.lo < 0:
        raise ExportError(f"Slugs cannot declare {variable.name!r} with the negative bound "
                          f"{variable.lo}")
    name = to_slugs(variable.name)
    return name if variable.is_bool else f"{name}:{variable.lo}...{variable.hi}"


def render(expr: Expr, spec: GR1Spec) -> str:
    """One core formula in structured Slugs syntax."""
    return _formula(push_next(expr), spec)


def export_spec(spec: GR1Spec) -> str:
    """The whole spec as a ``.structuredslugs`` file."""
    lines = [f"# {spec.name or 'spec'}: exported by mtdra (structured Slugs format)"]
    for title, owner in (("INPUT", Owner.ENV), ("OUTPUT", Owner.SYS)):
        lines += ["", f"[{title}]"] + [declaration(v) for v in spec.owned(owner)]
    for title, formulas in section_parts(spec).items():
        if formulas:
            lines += ["", f"[{title}]"] + [render(f, spec) for f in formulas]
    return "\n".join(lines) + "\n"


def _formula(expr: Expr, spec: GR1Spec) -> str:
    match expr:
        case BoolConst(value=value):
            return "TRUE" if value else "FALSE"
        case Name(name=name):
            return to_slugs(name)
        case Next(arg=Name(name=name)):
            return to_slugs(name) + "'"
        case Not(arg=arg):
            return f"!({_formula(arg, spec)})"
        case Binary(op=op, left=left, right=right):
            return f"({_formula(left, spec)} {BINOP_SYMBOLS[op]} {_formula(right, spec)})"
        case Compare(op=op, left=left, right=right):
            if is_int_term(left, spec):
                return _comparison(op, left, right)
            iff = f"({_formula(left, spec)} <-> {_formula(right, spec)})"
            if op is CmpOp.EQ:
                return iff
            if op is CmpOp.NE:
                return f"!{iff}"
            raise ExportError(f"ordering comparison {op.value!r} between two formulas")
        case IntConst() | Arith() | Next():
            raise ExportError("an integer term where a formula is expected")
        case _:
            raise ExportError(f"not a core formula node: {type(expr).__name__}")


def _comparison(op: CmpOp, left: Expr, right: Expr) -> str:
    plus, minus, k_plus, k_minus = subtract(linear_form(left), linear_form(right)).split()
    return f"{_sum(plus, k_plus)} {CMPOP_SYMBOLS[op]} {_sum(minus, k_minus)}"


def _sum(atoms: list[tuple[str, bool]], constant: int) -> str:
    words = [to_slugs(name) + ("'" if primed else "") for name, primed in atoms]
    if constant or not words:
        words.append(str(constant))
    return " + ".join(words)

