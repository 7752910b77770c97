"""Text → surface AST, with lark (LALR, strict) and positions on every node.

``parse_text`` only parses; ``mtdra.spec.check`` turns the tree into a ``GR1Spec``. Syntax
errors become ``SpecError`` with ``file:line:col``, the offending line and a caret, and a list
of what the parser expected there.
"""

from __future__ import annotations

import hashlib
import os
import sys
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import lark
from lark import Token, Transformer, v_args

from mtdra.errors import Span, SpecError
from mtdra.spec import ast

# Tokens named by the grammar, in readable form for "expected ..." messages.
_TOKEN_TEXT = {
    "NAME": "a name", "INT": "an integer", "MINUS": "'-'", "PLUS": "'+'", "PRIME": "'''",
    "CMP": "a comparison", "IFF": "'<->'", "IMPLIES": "'->'", "OR": "'|'", "AND": "'&'",
    "UNTIL": "'U'", "NOT": "'!'", "G": "'G'", "F": "'F'", "X": "'X'", "ALWAYS": "'[]'",
    "EVENTUALLY": "'<>'", "NEXT_OP": "'◯'", "LPAR": "'('", "RPAR": "')'", "LSQB": "'['",
    "RSQB": "']'", "COMMA": "','", "COLON": "':'", "ENV": "'env'", "SYS": "'sys'",
    "ASSUME": "'assume'", "GUARANTEE": "'guarantee'", "FORALL": "'forall'", "EXISTS": "'exists'",
    "SPEC": "'spec'", "DEFINE": "'define'", "BOOL": "'bool'", "TRUE": "'true'",
    "FALSE": "'false'", "NEXT": "'next'", "IN": "'in'", "IF": "'if'", "__ANON_0": "'..'",
    "__ANON_1": "':='", "$END": "end of input",
}

NESTED_TOO_DEEPLY = "the specification is nested too deeply (Python's recursion limit)"

_BINOPS = {"IFF": ast.BinOp.IFF, "IMPLIES": ast.BinOp.IMPLIES, "OR": ast.BinOp.OR,
           "AND": ast.BinOp.AND}
_CMPOPS = {op.value: op for op in ast.CmpOp}


@cache
def _parser() -> lark.Lark:
    text = resources.files("mtdra.grammar").joinpath("mtdra.lark").read_text(encoding="utf-8")
    return build_parser(text, cache_file(text))


def build_parser(text: str, cache_path: str | None) -> lark.Lark:
    """The LALR parser of the grammar ``text``; with ``cache_path``, lark keeps the built
    parser there and reuses it while the grammar, the options and lark's version are the same
    (lark checks a hash of them). Building takes about 0.5 s, most of it lark's check that no
    two terminals' patterns overlap (``strict``), which runs on a cache miss only."""
    # The basic lexer (not lark's default contextual one) keeps keywords reserved everywhere:
    # the contextual lexer would read ``forall`` as a name wherever a keyword cannot stand.
    return lark.Lark(text, parser="lalr", lexer="basic", strict=True, propagate_positions=True,
                     maybe_placeholders=False, cache=cache_path or False)


def cache_file(text: str) -> str | None:
    """Where the built parser of ``text`` is cached: ``$XDG_CACHE_HOME/mtdra`` (by default
    ``~/.cache/mtdra``); None, for no cache, when that folder cannot be made or
    ``MTDRA_NO_CACHE`` is set. A failed read or write of the file only costs the rebuild."""
    if os.environ.get("MTDRA_NO_CACHE"):
        return None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(base) / "mtdra"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    key = "\0".join((text, lark.__version__, sys.version)).encode("utf-8")
    return str(folder / f"parser-{hashlib.sha256(key).hexdigest()[:20]}.lark")


def _span_of(meta: Any) -> Span | None:
    if getattr(meta, "empty", True):
        return None
    return Span(meta.line, meta.column, meta.end_line, meta.end_column)


def _tok_span(tok: Token) -> Span:
    line = tok.line if tok.line is not None else 1
    col = tok.column if tok.column is not None else 1
    end_line = tok.end_line if tok.end_line is not None else line
    end_col = tok.end_column if tok.end_column is not None else col + len(tok)
    return Span(line, col, end_line, end_col)


def _int(tok: Token) -> int:
    try:
        return int(tok)
    except ValueError:  # more digits than Python converts (sys.get_int_max_str_digits)
        raise SpecError(f"integer literal of {len(tok)} digits is too long", _tok_span(tok)) \
            from None


@v_args(meta=True)
class _ToAst(Transformer[Token, ast.Spec]):
    """Builds AST nodes bottom-up; each method gets lark's ``meta`` (positions)."""

    def start(self, meta: Any, items: list[Any]) -> ast.Spec:
        name: str | None = None
        statements: list[ast.Statement] = []
        for item in items:
            if isinstance(item, tuple):
                if name is not None:
                    raise SpecError("a spec has only one 'spec NAME' statement", item[1])
                name = item[0]
            else:
                statements.append(item)
        return ast.Spec(name, tuple(statements), _span_of(meta))

    def spec_name(self, meta: Any, items: list[Token]) -> tuple[str, Span | None]:
        return str(items[0]), _span_of(meta)

    def var_decl(self, meta: Any, items: list[Any]) -> ast.VarDecl:
        owner = ast.Owner(str(items[0]))
        declarators = tuple(i for i in items[1:] if isinstance(i, ast.Declarator))
        types = [i for i in items[1:] if isinstance(i, ast.BoolType | ast.IntType)]
        return ast.VarDecl(owner, declarators, types[0] if types else None, _span_of(meta))

    def declarator(self, meta: Any, items: list[Any]) -> ast.Declarator:
        return ast.Declarator(str(items[0]), tuple(items[1:]), _span_of(meta))

    def dim(self, meta: Any, items: list[int]) -> ast.Dim:
        return ast.Dim(items[0], items[1], _span_of(meta))

    def bool_type(self, meta: Any, items: list[Any]) -> ast.BoolType:
        return ast.BoolType(_span_of(meta))

    def int_type(self, meta: Any, items: list[int]) -> ast.IntType:
        return ast.IntType(items[0], items[1], _span_of(meta))

    def signed(self, meta: Any, items: list[Token]) -> int:
        return -_int(items[1]) if len(items) == 2 else _int(items[0])

    def define(self, meta: Any, items: list[Any]) -> ast.Define:
        return ast.Define(str(items[0]), items[1], _span_of(meta))

    def part(self, meta: Any, items: list[Any]) -> ast.Part:
        side = ast.Side(str(items[0]))
        label = items[1] if len(items) == 3 else None
        return ast.Part(side, label, items[-1], _span_of(meta))

    def label(self, meta: Any, items: list[Token]) -> str:
        return str(items[0])

    def quantifier(self, meta: Any, items: list[Any]) -> ast.Quantifier:
        kind = ast.QuantKind(str(items[0]))
        binders = tuple(i for i in items[1:-1] if isinstance(i, ast.Binder))
        guards = [i for i in items[1:-1] if not isinstance(i, ast.Binder)]
        guard = guards[0] if guards else None
        return ast.Quantifier(kind, binders, guard, items[-1], _span_of(meta))

    def binder(self, meta: Any, items: list[Any]) -> ast.Binder:
        return ast.Binder(str(items[0]), items[1], items[2], _span_of(meta))

    def guard(self, meta: Any, items: list[Any]) -> ast.Expr:
        result: ast.Expr = items[0]
        return result

    def binary(self, meta: Any, items: list[Any]) -> ast.Binary:
        return ast.Binary(_BINOPS[items[1].type], items[0], items[2], _span_of(meta))

    def until(self, meta: Any, items: list[Any]) -> ast.Until:
        return ast.Until(items[0], items[2], _span_of(meta))

    def not_(self, meta: Any, items: list[Any]) -> ast.Not:
        return ast.Not(items[1], _span_of(meta))

    def temporal(self, meta: Any, items: list[Any]) -> ast.Temporal:
        op = ast.TempOp.ALWAYS if items[0].type in ("G", "ALWAYS") else ast.TempOp.EVENTUALLY
        return ast.Temporal(op, items[1], _span_of(meta))

    def next_op(self, meta: Any, items: list[Any]) -> ast.Next:
        return ast.Next(items[1], _span_of(meta))

    def next_call(self, meta: Any, items: list[Any]) -> ast.Next:
        return ast.Next(items[0], _span_of(meta))

    def prime(self, meta: Any, items: list[Any]) -> ast.Next:
        return ast.Next(items[0], _span_of(meta))

    def compare(self, meta: Any, items: list[Any]) -> ast.Compare:
        return ast.Compare(_CMPOPS[str(items[1])], items[0], items[2], _span_of(meta))

    def arith(self, meta: Any, items: list[Any]) -> ast.Arith:
        return ast.Arith(ast.ArithOp(str(items[1])), items[0], items[2], _span_of(meta))

    def true(self, meta: Any, items: list[Any]) -> ast.BoolConst:
        return ast.BoolConst(True, _span_of(meta))

    def false(self, meta: Any, items: list[Any]) -> ast.BoolConst:
        return ast.BoolConst(False, _span_of(meta))

    def int_lit(self, meta: Any, items: list[Token]) -> ast.IntConst:
        return ast.IntConst(_int(items[0]), _span_of(meta))

    def neg_int(self, meta: Any, items: list[Token]) -> ast.IntConst:
        return ast.IntConst(-_int(items[1]), _span_of(meta))

    def name(self, meta: Any, items: list[Token]) -> ast.Name:
        return ast.Name(str(items[0]), _tok_span(items[0]))

    def index(self, meta: Any, items: list[Any]) -> ast.Index:
        base = ast.Name(str(items[0]), _tok_span(items[0]))
        return ast.Index(base, tuple(items[1:]), _span_of(meta))

    def tuple(self, meta: Any, items: list[Any]) -> ast.Tuple:
        return ast.Tuple(tuple(items), _span_of(meta))


def parse_text(text: str, filename: str | None = None) -> ast.Spec:
    """Parse specification text into a surface AST; raise ``SpecError`` on a syntax error."""
    try:
        tree = _parser().parse(text)
        result: ast.Spec = _ToAst().transform(tree)
    except lark.exceptions.VisitError as error:
        cause = error.orig_exc
        if isinstance(cause, SpecError):
            raise cause.located(filename, text) from None
        raise
    except lark.exceptions.UnexpectedInput as error:
        raise _syntax_error(error, text, filename) from None
    except RecursionError:
        raise SpecError(NESTED_TOO_DEEPLY, filename=filename, source=text) from None
    return result


def _syntax_error(error: lark.exceptions.UnexpectedInput, text: str,
                  filename: str | None) -> SpecError:
    line = max(getattr(error, "line", 1) or 1, 1)
    col = max(getattr(error, "column", 1) or 1, 1)
    if isinstance(error, lark.exceptions.UnexpectedCharacters):
        pos = error.pos_in_stream or 0
        char = text[pos] if pos < len(text) else ""
        message = f"unexpected character {char!r}"
        span = Span(line, col, line, col + 1)
        # The basic lexer lists every terminal as allowed, which says nothing.
        expected: set[str] = set()
    elif isinstance(error, lark.exceptions.UnexpectedToken):
        tok = error.token
        if tok.type == "$END":
            message = "unexpected end of input"
            if tok.end_line is not None and tok.end_column is not None:
                # lark gives the end marker the position of the last token: point just after
                # it, not after trailing blank lines and comments.
                line, col = tok.end_line, tok.end_column
            else:
                lines = text.splitlines() or [""]
                line, col = len(lines), len(lines[-1]) + 1
            span = Span(line, col, line, col + 1)
        else:
            message = f"unexpected {_describe(tok)}"
            span = _tok_span(tok)
        expected = set(error.expected or ())
    else:  # UnexpectedEOF and friends
        message = "unexpected end of input"
        span = Span(line, col, line, col + 1)
        expected = set(getattr(error, "expected", ()) or ())
    hint = None
    if isinstance(error, lark.exceptions.UnexpectedToken) \
            and error.token.type in ("FORALL", "EXISTS"):
        hint = "a quantifier as an operand needs parentheses: G (forall i in 1..3: ...)"
    elif expected:
        names = sorted({_TOKEN_TEXT.get(e, e.lower()) for e in expected})
        if len(names) > 8:
            names = [*names[:8], "..."]
        hint = "expected " + ", ".join(names)
    return SpecError(message, span, filename=filename, source=text, hint=hint)


def _describe(tok: Token) -> str:
    if tok.type == "NAME":
        return f"name '{tok}'"
    if tok.type == "INT":
        return f"integer {tok}"
    return f"'{tok}'"
