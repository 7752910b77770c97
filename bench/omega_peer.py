"""omega as a peer of mtdra: the spec in omega's syntax, and omega's GR(1) solver as a command.

``python -m bench.omega_peer SPEC --phase realizability|synthesis [--semantics mealy|moore]``
reads a spec (``.gr1`` or scenario ``.yaml``, translated here) or a translation written before
by ``write_translation`` (``.json``), builds omega's automaton, solves the game with
``omega.games.gr1.solve_streett_game`` and, for ``synthesis``, builds omega's strategy with
``make_streett_transducer``. That strategy is a BDD (a symbolic transducer); omega does not list
its states, so this phase does less work than mtdra's and Slugs' explicit strategies.
Exit codes as ``mtdra synth``: 0 realizable, 1 unrealizable, 2 bad input.

The omega tests (``test_omega.py``) use this translation to cross-check verdicts on random
specs.
omega's defaults (Moore, ``plus_one``, ``\\E \\A``) are set to the game mtdra solves (the
chosen semantics, no ``plus_one``, initial condition ``\\A \\E``); integer domains are added to
the init and action parts. Names that are not omega identifiers
(array elements such as ``a[2][3]``) are renamed (``a_2_3``), and a liveness formula with a
next value is refused, because omega's goals must be predicates of a state.

The benchmark runner writes the translation to a file before it measures, so that the time of
an omega run does not include mtdra's parser. Importing this module does not import mtdra.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

# mtdra is imported inside the functions that translate a spec: a measured run that reads a
# translation file must not load it (see the module docstring).
if TYPE_CHECKING:
    from mtdra.spec import GR1Spec
    from mtdra.spec.ast import Expr

EXIT_REALIZABLE = 0
EXIT_UNREALIZABLE = 1
EXIT_USAGE = 2

FORMAT = "mtdra-bench-omega-1"
"""The ``format`` field of a translation file."""

_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# Words omega's lexer reserves (omega.logic.lexyacc), and ``next``, which it reads as ``X``.
_RESERVED = frozenset({
    "VARIABLE", "VARIABLES", "CONSTANT", "CONSTANTS", "ite", "X", "FALSE", "False", "false",
    "TRUE", "True", "true", "LET", "IN", "IF", "THEN", "ELSE", "U", "W", "V", "S", "T", "next"})


class TranslationError(ValueError):
    """The spec uses something omega cannot express (a liveness formula with a next value)."""


def omega_names(spec: GR1Spec) -> dict[str, str]:
    """A valid, distinct omega identifier for every variable of ``spec``.

    Array elements lose their brackets (``a[2][3]`` becomes ``a_2_3``). omega names the bits of
    an integer ``x`` as ``x_0, x_1, ...``; if a name meets such a bit name, a reserved word or
    another name, every variable is numbered instead (``v0, v1, ...``).
    """
    names = {v.name: _mangle(v.name) for v in spec.variables}
    if not _distinct(spec, names):
        names = {v.name: f"v{k}" for k, v in enumerate(spec.variables)}
    return names


def _mangle(name: str) -> str:
    if _IDENTIFIER.match(name):
        return name
    base = re.sub(r"[^A-Za-z0-9_]", "_", name.replace("]", "")).strip("_")
    return base if _IDENTIFIER.match(base) else "v_" + base


def _distinct(spec: GR1Spec, names: dict[str, str]) -> bool:
    chosen = list(names.values())
    # Two spare bits: omega may add a sign bit, and a spare name costs nothing.
    bits = {f"{names[v.name]}_{k}" for v in spec.variables if not v.is_bool
            for k in range(v.bits + 2)}
    return (len(set(chosen)) == len(chosen) and not set(chosen) & bits
            and not set(chosen) & _RESERVED)


def _is_bool(spec: GR1Spec, e: Expr) -> bool:
    from mtdra.spec import ast

    match e:
        case ast.IntConst() | ast.Arith():
            return False
        case ast.Name(name=name):
            return spec.variable(name).is_bool
        case ast.Next(arg=arg):
            return _is_bool(spec, arg)
        case _:
            return True


def to_omega(spec: GR1Spec, names: dict[str, str], e: Expr, primed: bool = False) -> str:
    """A core formula in omega's TLA+-like syntax, with next pushed onto the variables."""
    from mtdra.spec import ast

    binops = {ast.BinOp.AND: "/\\", ast.BinOp.OR: "\\/", ast.BinOp.IMPLIES: "=>",
              ast.BinOp.IFF: "<=>"}
    match e:
        case ast.BoolConst(value=value):
            return "TRUE" if value else "FALSE"
        case ast.IntConst(value=value):
            return str(value)
        case ast.Name(name=name):
            return names[name] + ("'" if primed else "")
        case ast.Next(arg=arg):
            return to_omega(spec, names, arg, True)
        case ast.Not(arg=arg):
            return f"~ ({to_omega(spec, names, arg, primed)})"
        case ast.Binary(op=op, left=left, right=right):
            lhs, rhs = to_omega(spec, names, left, primed), to_omega(spec, names, right, primed)
            return f"({lhs}) {binops[op]} ({rhs})"
        case ast.Compare(op=op, left=left, right=right):
            lhs, rhs = to_omega(spec, names, left, primed), to_omega(spec, names, right, primed)
            if _is_bool(spec, left):
                iff = f"(({lhs}) <=> ({rhs}))"
                return iff if op is ast.CmpOp.EQ else f"~ {iff}"
            op_text = "#" if op is ast.CmpOp.NE else op.value
            return f"(({lhs}) {op_text} ({rhs}))"
        case ast.Arith(op=op, left=left, right=right):
            lhs, rhs = to_omega(spec, names, left, primed), to_omega(spec, names, right, primed)
            return f"(({lhs}) {op.value} ({rhs}))"
        case _:
            raise AssertionError(f"not a core formula: {e!r}")


def _has_next(e: Expr) -> bool:
    from mtdra.spec import ast

    match e:
        case ast.Next():
            return True
        case ast.Not(arg=arg):
            return _has_next(arg)
        case ast.Binary(left=left, right=right) | ast.Compare(left=left, right=right) \
                | ast.Arith(left=left, right=right):
            return _has_next(left) or _has_next(right)
        case _:
            return False


def translate(spec: GR1Spec, semantics: str) -> dict[str, Any]:
    """The game of ``spec`` as omega formulas (a JSON-ready dict); see the module docstring."""
    from mtdra.spec.ast import Owner

    if semantics not in ("mealy", "moore"):
        raise TranslationError(f"unknown semantics {semantics!r}")
    for f in (*spec.env_liveness, *spec.sys_liveness):
        if _has_next(f):
            raise TranslationError("a liveness formula reads a next value; omega's goals "
                                   "must be predicates of a state")
    names = omega_names(spec)

    def conj(formulas: list[str]) -> str:
        return " /\\ ".join(f"({f})" for f in formulas) if formulas else "TRUE"

    def domains(owner: Owner, primed: bool) -> list[str]:
        out = []
        for v in spec.owned(owner):
            if not v.is_bool:
                name = names[v.name] + ("'" if primed else "")
                out.append(f"({name} >= {v.lo}) /\\ ({name} <= {v.hi})")
        return out

    def omega_of(formulas: tuple[Expr, ...]) -> list[str]:
        return [to_omega(spec, names, f) for f in formulas]

    return {
        "format": FORMAT,
        "name": spec.name or "",
        "semantics": semantics,
        "variables": [{"name": names[v.name], "owner": v.owner.value,
                       "type": "bool" if v.is_bool else [v.lo, v.hi]}
                      for v in spec.variables],
        "env_init": conj(omega_of(spec.env_init) + domains(Owner.ENV, False)),
        "sys_init": conj(omega_of(spec.sys_init) + domains(Owner.SYS, False)),
        "env_action": conj(omega_of(spec.env_safety) + domains(Owner.ENV, True)),
        "sys_action": conj(omega_of(spec.sys_safety) + domains(Owner.SYS, True)),
        "goals": omega_of(spec.sys_liveness) or ["TRUE"],
        "holds": [f"~ ({g})" for g in omega_of(spec.env_liveness)] or ["FALSE"],
    }


def write_translation(spec_path: Path, semantics: str, out: Path) -> None:
    """Translate the spec or scenario at ``spec_path`` and write it to ``out`` as JSON."""
    from mtdra.inputs import load_spec_or_scenario

    data = translate(load_spec_or_scenario(spec_path), semantics)
    out.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def read_translation(path: Path, semantics: str | None) -> dict[str, Any]:
    """A translation file, or the translation of a spec or scenario file."""
    if path.suffix.lower() == ".json":
        data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
        if data.get("format") != FORMAT:
            raise TranslationError(f"{path}: not a translation file (format {FORMAT})")
        if semantics is not None and semantics != data["semantics"]:
            raise TranslationError(f"{path}: translated for {data['semantics']}, "
                                   f"not {semantics}")
        return data
    from mtdra.inputs import read_input

    given = read_input(path)
    return translate(given.spec, semantics or given.semantics.value)


def solve(data: dict[str, Any], synthesis: bool) -> tuple[bool, dict[str, float]]:
    """Build omega's automaton, solve the game and, if asked and realizable, build the
    strategy. Returns the verdict and the seconds of each step."""
    # Here only: omega is an optional dependency (the bench extra), needed by this step alone.
    from omega.games import gr1
    from omega.symbolic import temporal

    seconds: dict[str, float] = {}
    started = time.perf_counter()
    aut = temporal.Automaton()
    aut.declare_variables(**{
        v["name"]: "bool" if v["type"] == "bool" else tuple(v["type"])
        for v in data["variables"]})
    aut.varlist["env"] = [v["name"] for v in data["variables"] if v["owner"] == "env"]
    aut.varlist["sys"] = [v["name"] for v in data["variables"] if v["owner"] == "sys"]
    aut.init["env"] = data["env_init"]
    aut.init["sys"] = data["sys_init"]
    aut.action["env"] = data["env_action"]
    aut.action["sys"] = data["sys_action"]
    aut.win["[]<>"] = [aut.add_expr(g) for g in data["goals"]]
    aut.win["<>[]"] = [aut.add_expr(h) for h in data["holds"]]
    aut.moore = data["semantics"] == "moore"
    aut.plus_one = False
    aut.qinit = "\\A \\E"
    aut.build()
    seconds["build"] = time.perf_counter() - started
    started = time.perf_counter()
    z, yij, xijk = gr1.solve_streett_game(aut)
    realizable = bool(gr1.is_realizable(z, aut))
    seconds["solve"] = time.perf_counter() - started
    if synthesis and realizable:
        started = time.perf_counter()
        gr1.make_streett_transducer(z, yij, xijk, aut)
        seconds["transducer"] = time.perf_counter() - started
    return realizable, seconds


def _is_input_error(error: Exception) -> bool:
    """True for errors of the input (unreadable or bad file), which exit 2 without traceback."""
    if isinstance(error, OSError | ValueError | KeyError | SyntaxError):
        return True
    from mtdra.errors import MtdraError

    return isinstance(error, MtdraError)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m bench.omega_peer",
        description="Solve a spec with omega's GR(1) solver. Exit 0 if realizable, 1 if not, "
                    "2 on bad input.")
    parser.add_argument("spec", help="spec (.gr1), scenario (.yaml) or translation (.json)")
    parser.add_argument("--phase", choices=["realizability", "synthesis"],
                        default="realizability",
                        help="verdict only, or also omega's strategy (a BDD)")
    parser.add_argument("--semantics", choices=["mealy", "moore"], default=None,
                        help="default: the translation's, the scenario's, or mealy")
    args = parser.parse_args(argv)
    try:
        data = read_translation(Path(args.spec), args.semantics)
    except Exception as error:
        if not _is_input_error(error):
            raise
        sys.stderr.write(f"{error}\n" if type(error).__module__.startswith("mtdra")
                         else f"{args.spec}: error: {error}\n")
        return EXIT_USAGE
    realizable, seconds = solve(data, args.phase == "synthesis")
    sys.stdout.write(f"spec: {data['name'] or args.spec}\n")
    sys.stdout.write(f"semantics: {data['semantics']}, phase: {args.phase}\n")
    sys.stdout.write("time: " + ", ".join(f"{k} {v:.3f}s" for k, v in seconds.items()) + "\n")
    sys.stdout.write("realizable\n" if realizable else "unrealizable\n")
    return EXIT_REALIZABLE if realizable else EXIT_UNREALIZABLE


if __name__ == "__main__":
    raise SystemExit(main())
