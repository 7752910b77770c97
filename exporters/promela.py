"""The closed loop of a strategy as a Promela model for SPIN 6.

One process plays the game step by step, each step in one ``atomic`` block: it saves the
current values in ``prev_*``, lets the environment choose any next values (``select``), and
then

* if ρe(prev, now) is false the environment broke its assumptions: ``dead`` is set and the
  run stops (the property's premise ``[] !dead`` is then false);
* else it takes the strategy's transition for these inputs (``assert(false)`` if there is
  none: the strategy is incomplete), sets the system variables to the target's values,
  ``assert``s ρs(prev, now), and records in ``ja_i``/``jg_j`` whether each liveness part holds
  on this step.

The initial step does the same with θe, the strategy's initial states (any of those matching
the environment's values; none is an error under the ``forall-*`` init modes) and θs.
Liveness is the LTL property ``([] !dead && []<> ja_0 && …) -> ([]<> jg_0 && …)``; check it
with ``spin -a``, ``gcc -o pan pan.c`` and ``./pan -a -f -m…`` (weak fairness; with one
process it changes nothing but is the documented way to run liveness checks).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from mtdra.exporters.common import ExportError, is_int_term, push_next
from mtdra.formats.strategy_file import StrategyFile
from mtdra.formats.values import Value
from mtdra.spec.ast import (
    Arith,
    Binary,
    BinOp,
    BoolConst,
    CmpOp,
    Compare,
    Expr,
    IntConst,
    Name,
    Next,
    Not,
)
from mtdra.spec.gr1spec import GR1Spec, InitMode, Variable

CMPOP_SYMBOLS = {CmpOp.EQ: "==", CmpOp.NE: "!=", CmpOp.LT: "<", CmpOp.LE: "<=", CmpOp.GT: ">",
                 CmpOp.GE: ">="}
RESERVED = frozenset({
    "active", "assert", "atomic", "bit", "bool", "break", "byte", "chan", "d_step", "do",
    "else", "empty", "enabled", "eval", "false", "fi", "full", "goto", "hidden", "if", "init",
    "int", "len", "mtype", "nempty", "never", "nfull", "od", "of", "pid", "printf",
    "proctype", "provided", "run", "short", "skip", "timeout", "true", "typedef", "unless",
    "unsigned", "xr", "xs", "ltl", "select", "local", "show", "inline", "np_", "s", "dead",
    "loop", "live", "X", "U", "V"})
BINOP_SYMBOLS = {BinOp.OR: "||", BinOp.AND: "&&"}


def promela_name(name: str) -> str:
    """A Promela identifier: ``a[2][-3]`` is written ``a__2__m3``; reserved words get ``_v``."""
    text = name.replace("][", "__").replace("[", "__").replace("]", "").replace("-", "m")
    return text + "_v" if text in RESERVED or text.startswith(("prev_", "ja_", "jg_")) else text


def render(expr: Expr, spec: GR1Spec, prev: bool = True) -> str:
    """A core formula as a Promela expression. With ``prev`` it is read on the step just made:
    ``x`` is ``prev_x`` and ``x'`` is ``x``; without, ``x`` is ``x`` (init parts)."""
    return _render(push_next(expr), spec, prev)


def _render(expr: Expr, spec: GR1Spec, prev: bool) -> str:
    match expr:
        case BoolConst(value=value):
            return "true" if value else "false"
        case IntConst(value=value):
            return str(value) if value >= 0 else f"(0 - {-value})"
        case Name(name=name):
            return ("prev_" if prev else "") + promela_name(name)
        case Next(arg=Name(name=name)):
            if not prev:
                raise ExportError("a next value in an init part")
            return promela_name(name)
        case Not(arg=arg):
            return f"!({_render(arg, spec, prev)})"
        case Binary(op=op, left=left, right=right):
            a, b = _render(left, spec, prev), _render(right, spec, prev)
            if op is BinOp.IMPLIES:
                return f"(!({a}) || {b})"
            if op is BinOp.IFF:
                return f"(({a}) == ({b}))"
            return f"({a} {BINOP_SYMBOLS[op]} {b})"
        case Compare(op=op, left=left, right=right):
            a, b = _render(left, spec, prev), _render(right, spec, prev)
            if not is_int_term(left, spec) and op not in (CmpOp.EQ, CmpOp.NE):
                raise ExportError(f"ordering comparison {op.value!r} between two formulas")
            return f"(({a}) {CMPOP_SYMBOLS[op]} ({b}))"
        case Arith(op=op, left=left, right=right):
            return f"({_render(left, spec, prev)} {op.value} {_render(right, spec, prev)})"
        case _:
            raise ExportError(f"not a core formula node: {type(expr).__name__}")


def _all(formulas: tuple[Expr, ...], spec: GR1Spec, prev: bool = True) -> str:
    return " && ".join(render(f, spec, prev) for f in formulas) or "true"


def _value(value: Value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value) if value >= 0 else f"(0 - {-value})"


def _match(variables: Sequence[Variable], values: Mapping[str, Value]) -> str:
    return " && ".join(f"{promela_name(v.name)} == {_value(values[v.name])}"
                       for v in variables) or "true"


def _choose(variable: Variable) -> str:
    name = promela_name(variable.name)
    if variable.is_bool:
        return f"if :: {name} = false :: {name} = true fi"
    if variable.lo < 0:
        return (f"select({name}_raw : 0 .. {variable.hi - variable.lo}); "
                f"{name} = {name}_raw + ({variable.lo})")
    return f"select({name} : {variable.lo} .. {variable.hi})"


def export_closed_loop(spec: GR1Spec, strategy: StrategyFile) -> str:
    """The closed loop of ``strategy`` (checked against ``spec``) as a Promela model."""
    env, sys = spec.env_vars, spec.sys_vars
    ja = [f"ja_{i}" for i in range(len(spec.env_liveness))]
    jg = [f"jg_{j}" for j in range(len(spec.sys_liveness))]
    out = [f"/* closed loop of a strategy for {spec.name or 'spec'} "
           f"({strategy.semantics.value}, init {strategy.init.value}); exported by mtdra */"]
    for v in spec.variables:
        kind = "bool" if v.is_bool else "int"
        out.append(f"{kind} {promela_name(v.name)};")
        out.append(f"{kind} prev_{promela_name(v.name)};")
        if not v.is_bool and v.lo < 0:
            out.append(f"int {promela_name(v.name)}_raw;")
    out.append("int s = -1;")
    out.append("bool dead = false;")
    out += [f"bool {flag} = false;" for flag in ja + jg]
    out.append("")
    out.append("inline set_outputs() {")
    out.append("  if")
    for i in sorted(strategy.states):
        values = strategy.states[i].values
        assigns = "; ".join(f"{promela_name(v.name)} = {_value(values[v.name])}" for v in sys)
        out.append(f"  :: s == {i} -> {assigns or 'skip'}")
    out.append("  :: else -> skip")
    out.append("  fi")
    out.append("}")
    out.append("")
    out.append("inline step() {")
    out.append("  if")
    for (source, inputs), transition in sorted(strategy.transitions.items(),
                                               key=lambda item: item[1].index):
        chosen = dict(zip((v.name for v in env), inputs, strict=True))
        out.append(f"  :: s == {source} && {_match(env, chosen)} -> s = {transition.target}")
    out.append("  :: else -> assert(false) /* no transition for a legal environment move */")
    out.append("  fi")
    out.append("}")
    out.append("")
    out.append("active proctype loop() {")
    out.append("  atomic {")
    out += [f"    {_choose(v)};" for v in env]
    out.append("    if")
    out.append(f"    :: ({_all(spec.env_init, spec, prev=False)}) ->")
    out.append("      if")
    for i in strategy.initial:
        values = strategy.states[i].values
        out.append(f"      :: {_match(env, values)} -> s = {i}")
    forall = strategy.init in (InitMode.FORALL_EXISTS, InitMode.FORALL_FORALL)
    out.append("      :: else -> " + ("assert(false) /* no initial state */" if forall
                                       else "dead = true /* not an initial state */"))
    out.append("      fi;")
    out.append("      if :: !dead -> set_outputs(); "
               f"assert({_all(spec.sys_init, spec, prev=False)}) :: else -> skip fi")
    out.append("    :: else -> dead = true")
    out.append("    fi")
    out.append("  }")
    out.append("end_loop:")
    out.append("  do")
    out.append("  :: !dead -> atomic {")
    out += [f"      prev_{promela_name(v.name)} = {promela_name(v.name)};"
            for v in spec.variables]
    out += [f"      {_choose(v)};" for v in env]
    out.append("      if")
    out.append(f"      :: ({_all(spec.env_safety, spec)}) ->")
    out.append("        step();")
    out.append("        set_outputs();")
    out.append(f"        assert({_all(spec.sys_safety, spec)});")
    for flag, formula in zip(ja + jg, spec.env_liveness + spec.sys_liveness, strict=True):
        out.append(f"        {flag} = ({render(formula, spec)});")
    out.append("      :: else -> dead = true")
    out.append("      fi")
    out.append("    }")
    out.append("  od")
    out.append("}")
    out.append("")
    premise = " && ".join(["[] !dead", *(f"[]<> {f}" for f in ja)])
    goals = " && ".join(f"[]<> {f}" for f in jg) or "true"
    out.append(f"ltl live {{ ({premise}) -> ({goals}) }}")
    return "\n".join(out) + "\n"
