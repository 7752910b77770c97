"""Text → surface AST, with lark (LALR, strict) and positions on every node.

``parse_text`` only parses; ``mtdra.spec.check`` turns the tree into a ``GR1Spec``. Syntax
errors become ``SpecError`` with ``file:line:col``, the offending line and a caret, and a list
of what the parser expected there.

The parser is lark's *standalone* LALR(1) parser of ``grammar/mtdra.lark``: the module
``mtdra.spec.lalr_parser``, generated ahead of time by ``tools/generate_parser.py`` and
committed (a test checks that it is the parser of the grammar), so that a run neither builds
the parse tables nor imports lark. lark's parse loop is iterative, and the tree it returns is
turned into the AST by an explicit stack (:func:`_build`), not by lark's recursive
``Transformer``: parsing never recurses, however deep the formula. The AST is then bounded by
:data:`MAX_DEPTH` (:func:`_check_depth`), since the checker and the compiler after it do recurse.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache
from typing import TYPE_CHECKING, Any

from mtdra.errors import Span, SpecError
from mtdra.spec import ast, lalr_parser

if TYPE_CHECKING:
    from lark import Token


# Tokens named by the grammar, in readable form for "expected ..." messages.
_TOKEN_TEXT = {
    "NAME": "a name", "INT": "an integer", "MINUS": "'-'", "PLUS": "'+'", "PRIME": "'''",
    "CMP": "a comparison", "IFF": "'<->'", "IMPLIES": "'->'", "OR": "'|'", "AND": "'&'",
    "UNTIL": "'U'", "NOT": "'!'", "G": "'G'", "F": "'F'", "X": "'X'", "ALWAYS": "'[]'",
    "EVENTUALLY": "'<>'", "NEXT_OP": "'◯'", "LPAR": "'('", "RPAR": "')'", "LSQB": "'['",
    "RSQB": "']'", "COMMA": "','", "COLON": "':'", "ENV": "'env'", "SYS": "'sys'",
    "ASSUME": "'assume'", "GUARANTEE": "'guarantee'", "FORALL": "'forall'", "EXISTS": "'exists'",
    "SPEC": "'spec'", "DEFINE": "'define'", "BOOL": "'bool'", "TRUE": "'true'",
    "FALSE": "'false'", "NEXT": "'next'", "IN": "'in'", "IF": "'if'", "DOTDOT": "'..'",
    "ASSIGN": "':='", "$END": "end of input",
}

NESTED_TOO_DEEPLY = "the specification is nested too deeply (Python's recursion limit)"

_BINOPS = {"IFF": ast.BinOp.IFF, "IMPLIES": ast.BinOp.IMPLIES, "OR": ast.BinOp.OR,
           "AND": ast.BinOp.AND}
_CMPOPS = {op.value: op for op in ast.CmpOp}

MAX_DEPTH = 400
"""Deepest nesting of a formula's operators that a spec may have. The checker, the expander
and the BDD compiler walk formulas recursively, within Python's recursion limit (1000 frames);
400 levels leave room for the frames each of them needs per level. A formula deeper than that
has its long conjunctions and disjunctions rebalanced first (:func:`shallow`)."""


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


def _bound(expr: ast.Expr) -> ast.Bound:
    """A declaration's bound as ``ast.Bound`` has it: a literal as its ``int``, else the term."""
    return expr.value if isinstance(expr, ast.IntConst) else expr


class _Builders:
    """The methods of the transformer that builds AST nodes bottom-up; each gets lark's
    ``meta`` (positions). ``_to_ast`` puts them on the standalone parser's ``Transformer``."""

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

    def dim(self, meta: Any, items: list[ast.Expr]) -> ast.Dim:
        return ast.Dim(_bound(items[0]), _bound(items[1]), _span_of(meta))

    def bool_type(self, meta: Any, items: list[Any]) -> ast.BoolType:
        return ast.BoolType(_span_of(meta))

    def int_type(self, meta: Any, items: list[ast.Expr]) -> ast.IntType:
        return ast.IntType(_bound(items[0]), _bound(items[1]), _span_of(meta))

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


@cache
def _parser() -> Any:
    return lalr_parser.Lark_StandAlone()  # type: ignore[no-untyped-call]


def _build(tree: Any) -> Any:
    """The AST of lark's parse ``tree``, bottom-up, with an explicit stack. Each rule's builder
    in :class:`_Builders` gets the node's positions (``meta``) and its children built."""
    builders = _Builders()
    done: list[Any] = []  # built children, in order, of the nodes on ``stack``
    stack: list[tuple[Any, bool]] = [(tree, False)]
    counts: list[int] = []  # for each node being built, len(done) before its children
    while stack:
        node, children_built = stack.pop()
        if not isinstance(node, lalr_parser.Tree):
            done.append(node)  # a token
            continue
        if children_built:
            start = counts.pop()
            items = done[start:]
            del done[start:]
            done.append(getattr(builders, node.data)(node.meta, items))
            continue
        stack.append((node, True))
        counts.append(len(done))
        stack.extend((child, False) for child in reversed(node.children))
    return done[0]


def _check_depth(spec: ast.Spec, text: str, filename: str | None) -> ast.Spec:
    """``spec`` with each formula deeper than :data:`MAX_DEPTH` rebuilt by :func:`shallow`;
    a :class:`SpecError` at the first formula that is still too deep."""
    statements = []
    for statement in spec.statements:
        if isinstance(statement, ast.Define | ast.Part):
            expr = statement.body if isinstance(statement, ast.Define) else statement.formula
            flat = shallow(expr)
            # shallow returns the formula itself only when it is within the limit.
            deep = None if flat is expr else too_deep(flat)
            if deep is not None:
                raise SpecError(f"this formula nests more than {MAX_DEPTH} operators deep",
                                getattr(deep, "span", None), filename=filename, source=text,
                                hint=DEPTH_HINT)
            if flat is not expr:
                statement = (replace(statement, body=flat) if isinstance(statement, ast.Define)
                             else replace(statement, formula=flat))
        statements.append(statement)
    return replace(spec, statements=tuple(statements))


def shallow(expr: ast.Expr) -> ast.Expr:
    """``expr`` itself when it nests at most :data:`MAX_DEPTH` operators deep; otherwise the
    same formula with every chain of one associative connective (``a & b & c …``, or ``|``)
    rebuilt as a balanced tree of its operands, left to right, so that a conjunction of
    thousands of parts is about log2 of that deep. Formulas within the limit keep the tree
    they were parsed to. The printer writes a balanced chain so that it parses back to the
    same tree (a right operand in parentheses), so such formulas still round-trip."""
    if too_deep(expr) is None:
        return expr
    done: dict[int, ast.Expr] = {}
    stack: list[tuple[ast.Expr, bool]] = [(expr, False)]
    while stack:
        node, ready = stack.pop()
        if id(node) in done and not ready:
            continue
        op = node.op if isinstance(node, ast.Binary) and node.op in _ASSOCIATIVE else None
        operands = _chain(node, op) if op is not None else ast.children(node)
        if not ready:
            stack.append((node, True))
            stack.extend((child, False) for child in reversed(operands))
            continue
        built = [done[id(child)] for child in operands]
        if op is not None:
            done[id(node)] = ast.balanced(op, built)
        else:
            done[id(node)] = ast.with_children(node, built) if operands else node
    return done[id(expr)]


_ASSOCIATIVE = (ast.BinOp.AND, ast.BinOp.OR)


def _chain(node: ast.Expr, op: ast.BinOp) -> list[ast.Expr]:
    """The operands, left to right, of the chain of ``op`` whose top is ``node``."""
    operands: list[ast.Expr] = []
    stack = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, ast.Binary) and item.op is op:
            stack.extend((item.right, item.left))
        else:
            operands.append(item)
    return operands


DEPTH_HINT = "split it into several parts: each assume and guarantee is a conjunct of its own"


def too_deep(expr: ast.Expr) -> ast.Expr | None:
    """A subformula of ``expr`` more than :data:`MAX_DEPTH` operators below it, or None
    (found with an explicit stack)."""
    pending: list[tuple[ast.Expr, int]] = [(expr, 1)]
    while pending:
        node, depth = pending.pop()
        if depth > MAX_DEPTH:
            return node
        pending.extend((child, depth + 1) for child in ast.children(node))
    return None


def parse_text(text: str, filename: str | None = None) -> ast.Spec:
    """Parse specification text into a surface AST; raise ``SpecError`` on a syntax error."""
    try:
        result: ast.Spec = _build(_parser().parse(text))
    except SpecError as error:
        raise error.located(filename, text) from None
    except lalr_parser.UnexpectedInput as error:
        raise _syntax_error(error, text, filename) from None
    return _check_depth(result, text, filename)


def _syntax_error(error: Any, text: str,
                  filename: str | None) -> SpecError:
    line = max(getattr(error, "line", 1) or 1, 1)
    col = max(getattr(error, "column", 1) or 1, 1)
    if isinstance(error, lalr_parser.UnexpectedCharacters):
        pos = error.pos_in_stream or 0
        char = text[pos] if pos < len(text) else ""
        message = f"unexpected character {char!r}"
        span = Span(line, col, line, col + 1)
        # The basic lexer lists every terminal as allowed, which says nothing.
        expected: set[str] = set()
    elif isinstance(error, lalr_parser.UnexpectedToken):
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
    if isinstance(error, lalr_parser.UnexpectedToken) \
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
