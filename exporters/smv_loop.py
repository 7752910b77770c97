"""The closed loop of a strategy as a NuSMV 2.5 model: the strategy composed with an
environment that may make any move.

Model: ``s`` is the strategy state (``-1``: the strategy had no transition for the
environment's move); the environment variables are free ``VAR``s; the system variables are
``DEFINE``s of ``s``. ``init(s)`` and ``next(s)`` pick the initial state and the transition that
match the environment's (next) values, else ``-1``.

Two LTLSPECs, both must be true:

1. *complete*: ``(θe -> ok) & G (ok -> X (ρe -> ok))`` (ρe read at the state it enters,
   see :func:`mtdra.exporters.smv.history`) — every legal environment move has a
   transition (for the ``exists-*`` init modes, ``INIT ok`` picks the strategy's initial
   states and the first conjunct is dropped);
2. *correct*: ``θe -> (θs & G (H ρe -> ρs) & ((G ρe & G F Je…) -> G F Js…))`` with the past
   operator ``H`` (historically): the system keeps its safety on every step until the
   environment breaks its own, as in the game (not merely the implication φd → φa, which
   would excuse a wrong initial state of a run whose environment later misbehaves). Given
   (1), a run reaches ``s = -1`` only after an illegal environment move.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from mtdra.exporters.smv import conjunction, declaration, history, smv_name
from mtdra.formats.strategy_file import StrategyFile
from mtdra.formats.values import Value
from mtdra.spec.gr1spec import GR1Spec, InitMode, Variable


def value_text(value: Value) -> str:
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    return str(value)


def _match(variables: Sequence[Variable], values: Mapping[str, Value] | Sequence[Value],
           primed: bool) -> str:
    items = (values.items() if isinstance(values, Mapping)
             else zip((v.name for v in variables), values, strict=True))
    words = []
    for name, value in items:
        ident = f"next({smv_name(name)})" if primed else smv_name(name)
        words.append(f"{ident} = {value_text(value)}")
    return " & ".join(words) or "TRUE"


def export_closed_loop(spec: GR1Spec, strategy: StrategyFile) -> str:
    """The closed loop of ``strategy`` (checked against ``spec``) as an SMV model."""
    env = spec.env_vars
    ids = sorted(strategy.states)
    lines = [f"-- closed loop of a strategy for {spec.name or 'spec'} "
             f"({strategy.semantics.value}, init {strategy.init.value}); exported by mtdra",
             "MODULE main", "VAR", f"  s : -1..{max(ids, default=0)};"]
    lines += [f"  {declaration(v)}" for v in env]
    history_var, history_assign = history(spec.variables)
    lines += history_var
    lines.append("DEFINE")
    lines.append("  ok := s != -1;")
    for v in spec.sys_vars:
        lines.append(f"  {smv_name(v.name)} := case")
        for i in ids:
            lines.append(f"    s = {i} : {value_text(strategy.states[i].values[v.name])};")
        lines.append(f"    TRUE : {value_text(False if v.is_bool else v.lo)};")
        lines.append("  esac;")
    lines += ["ASSIGN", *history_assign, "  init(s) := case"]
    by_env: dict[str, list[int]] = {}
    for i in strategy.initial:
        values = strategy.states[i].values
        key = _match(env, {v.name: values[v.name] for v in env}, primed=False)
        by_env.setdefault(key, []).append(i)
    for key, targets in by_env.items():
        lines.append(f"    {key} : {{{', '.join(str(t) for t in targets)}}};")
    lines += ["    TRUE : -1;", "  esac;", "  next(s) := case"]
    for (source, inputs), transition in sorted(strategy.transitions.items(),
                                               key=lambda item: item[1].index):
        lines.append(f"    s = {source} & {_match(env, inputs, primed=True)} : "
                     f"{transition.target};")
    lines += ["    TRUE : -1;", "  esac;"]
    exists = strategy.init in (InitMode.EXISTS_FORALL, InitMode.EXISTS_EXISTS)
    if exists:
        lines += ["INIT", "  ok"]
    rho_e = conjunction(spec.env_safety, spec)
    start = "" if exists else f"(({conjunction(spec.env_init, spec, 'current')}) -> ok) & "
    lines += ["-- complete: every legal environment move has a transition",
              f"LTLSPEC {start}G (ok -> X (({rho_e}) -> ok))",
              "-- correct: θs after θe, ρs after every legal history, liveness under fairness",
              f"LTLSPEC\n  {_correct(spec)}"]
    return "\n".join(lines) + "\n"


def _correct(spec: GR1Spec) -> str:
    rho_e = f"(started -> ({conjunction(spec.env_safety, spec)}))"
    rho_s = f"(started -> ({conjunction(spec.sys_safety, spec)}))"
    fair = conjunction(spec.env_liveness, spec, wrap="G F (started & {})")
    goals = conjunction(spec.sys_liveness, spec, wrap="G F (started & {})")
    theta_e = conjunction(spec.env_init, spec, "current")
    theta_s = conjunction(spec.sys_init, spec, "current")
    return (f"({theta_e})\n  -> (({theta_s})"
            f"\n      & G ((H {rho_e}) -> {rho_s})"
            f"\n      & ((G {rho_e} & {fair}) -> ({goals})))")
