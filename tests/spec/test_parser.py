"""The parser and the expansion of the surface language, through ``mtdra.spec``'s public API.

* robustness: random bytes, random text and mutated valid specs never raise anything but
  ``MtdraError`` (a traceback would reach the user);
* reserved keywords, long literals and deep nesting are reported, not crashed on;
* expansion: quantifiers, empty ranges, guards, dependent ranges, defines in ranges, and the
  rewrite of nested reachability, whose counting rule is checked by evaluating the generated
  formulas with a small evaluator written here.
"""

from __future__ import annotations

import itertools
import os
import re
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from profiles import examples
from spec_gen import KEYWORDS

from mtdra.gr1.solver import solve
from mtdra.spec import (
    Kind,
    SpecError,
    ast,
    check_text,
    parse_spec,
    parse_text,
    print_expr,
    print_spec,
)
from mtdra.spec.parser import MAX_DEPTH

ROOT = Path(__file__).resolve().parents[2]

EXAMPLE_TEXT = (Path(__file__).resolve().parents[2] / "examples" / "paper_example1.gr1"
                ).read_text(encoding="utf-8")

SMALL_SPECS = [
    """spec arbiter
env r1, r2 : bool
sys g1, g2 : bool
sys p : 0..5
assume init: !r1 & !r2
guarantee mutex: G !(g1' & g2')
guarantee G (p' = p + 1 | p' = 0)
guarantee G F (r1 -> g1)
""",
    """env d[1..3][1..2]
sys a[1..3][1..2]
sys k : -2..4
define n := 3
define hit := exists i in 1..n, j in 1..2: a[i][j] & d[i][j]
assume forall i in 1..n, j in 1..2 if (i, j) != (1, 1): !d[i][j]
assume G (hit -> X d[1][1]) & G F ¬hit
guarantee visit: F (a[1][1] & F (a[2][2] ∧ F a[3][1]))
guarantee □ (k' >= k - 1 → ◯(k <= 3)) # a comment
guarantee G ((exists i in 1..3, j in i - 1..2 if j >= 1: next(a[i][j])) | k = -2)
""",
]

# Pieces of the language that mutations insert or substitute.
VOCABULARY = [
    *sorted(KEYWORDS),
    "<->", "->", "|", "&", "!", "=", "!=", "<", "<=", ">", ">=", "+", "-", "'", "(", ")", "[", "]",
    ",", ":", ":=", "..", "[]", "<>", "¬", "∧", "∨", "→", "↔", "□", "◇", "◯", "#", "\n",
    "0", "1", "3", "-1", "99", "x", "a", "d", "i", "j", "k", "over", "caught", "t", "p",
]
_TOKEN = re.compile(r"<->|->|<>|\[\]|\.\.|:=|!=|<=|>=|[A-Za-z_][A-Za-z0-9_]*|[0-9]+|\S")


def tokens(text: str) -> list[str]:
    return _TOKEN.findall(re.sub(r"#[^\n]*", "", text))


def assert_only_spec_errors(text: str) -> None:
    """Checking ``text`` either succeeds or raises a located ``SpecError``."""
    try:
        parse_spec(text, "fuzz.gr1")
    except SpecError as error:
        assert str(error).startswith("fuzz.gr1")
        assert error.message


# Mutations are lists of (operation, position as a fraction of the length, replacement).
_edits = st.lists(st.tuples(st.sampled_from(["delete", "insert", "replace"]),
                            st.floats(min_value=0, max_value=1, exclude_max=True),
                            st.sampled_from(VOCABULARY) | st.characters()),
                  min_size=1, max_size=4)


# Replacements of names and numbers only, which mostly keep the syntax and so reach the checker.
_word_edits = st.lists(st.tuples(st.floats(min_value=0, max_value=1, exclude_max=True),
                                 st.sampled_from(["a", "d", "k", "n", "i", "j", "p", "r1", "g2",
                                                  "hit", "0", "1", "2", "3", "4", "-2", "7"])),
                       min_size=1, max_size=3)


def replace_words(items: list[str], edits: list[tuple[float, str]]) -> list[str]:
    items = list(items)
    words = [n for n, item in enumerate(items)
             if re.fullmatch(r"[A-Za-z_0-9]+", item) and item not in KEYWORDS]
    for where, piece in edits:
        items[words[int(where * len(words))]] = piece
    return items


def mutate(items: list[str], edits: list[tuple[str, float, str]]) -> list[str]:
    items = list(items)
    for op, where, piece in edits:
        at = int(where * len(items)) if items else 0
        if op == "insert" or not items:
            items.insert(at, piece)
        elif op == "delete":
            del items[at]
        else:
            items[at] = piece
    return items


@settings(max_examples=examples(300), deadline=None)
@given(st.binary(max_size=200))
def test_random_bytes_raise_only_spec_errors(data: bytes) -> None:
    assert_only_spec_errors(data.decode("utf-8", errors="replace"))


@settings(max_examples=examples(300), deadline=None)
@given(st.text(max_size=60)
       | st.lists(st.sampled_from(VOCABULARY) | st.characters(), max_size=40).map("".join)
       | st.lists(st.sampled_from(VOCABULARY), max_size=30).map(" ".join))
def test_random_text_raises_only_spec_errors(text: str) -> None:
    assert_only_spec_errors(text)


@settings(max_examples=examples(300), deadline=None)
@given(st.sampled_from(SMALL_SPECS), _edits, st.booleans())
def test_mutated_small_specs_raise_only_spec_errors(
        text: str, edits: list[tuple[str, float, str]], by_token: bool) -> None:
    if by_token:
        assert_only_spec_errors(" ".join(mutate(tokens(text), edits)))
    else:
        assert_only_spec_errors("".join(mutate(list(text), edits)))


@settings(max_examples=examples(300), deadline=None)
@given(st.sampled_from(SMALL_SPECS), _word_edits)
def test_small_specs_with_replaced_words_raise_only_spec_errors(
        text: str, edits: list[tuple[float, str]]) -> None:
    assert_only_spec_errors(" ".join(replace_words(tokens(text), edits)))


@settings(max_examples=examples(25), deadline=None)
@given(_edits, st.booleans())
def test_mutated_paper_example_raises_only_spec_errors(
        edits: list[tuple[str, float, str]], by_token: bool) -> None:
    if by_token:
        assert_only_spec_errors(" ".join(mutate(tokens(EXAMPLE_TEXT), edits)))
    else:
        assert_only_spec_errors("".join(mutate(list(EXAMPLE_TEXT), edits)))


def test_small_specs_and_token_join_are_valid() -> None:
    # The mutation tests start from valid texts; re-joined tokens stay valid (no comments).
    for text in [*SMALL_SPECS, EXAMPLE_TEXT]:
        parse_spec(text)
        parse_spec(" ".join(tokens(text)))


# -- reserved words, literals, nesting --------------------------------------------------------


@pytest.mark.parametrize("keyword", sorted(KEYWORDS))
def test_keywords_cannot_be_declared(keyword: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_text(f"sys {keyword} : bool\n")
    assert (info.value.span.line, info.value.span.col) == (1, 5)  # type: ignore[union-attr]
    assert info.value.message.startswith("unexpected")


def test_quantifier_as_operand_without_parentheses_points_at_the_quantifier() -> None:
    with pytest.raises(SpecError) as info:
        parse_text("sys a[1..3]\nguarantee G forall i in 1..3: a[i]\n")
    error = info.value
    assert error.message == "unexpected 'forall'"
    assert (error.span.line, error.span.col) == (2, 13)  # type: ignore[union-attr]
    assert error.hint is not None and "parentheses" in error.hint
    parse_text("sys a[1..3]\nguarantee G (forall i in 1..3: a[i])\n")


def test_overlong_integer_literal_is_a_spec_error() -> None:
    with pytest.raises(SpecError, match="too long") as info:
        parse_spec("sys x : 0..3\nguarantee x = " + "7" * 5000 + "\n", "f.gr1")
    assert (info.value.span.line, info.value.span.col) == (2, 15)  # type: ignore[union-attr]


@pytest.mark.parametrize("text", [
    "sys x\nguarantee " + "!" * 5000 + "x\n",
    "sys x\nguarantee " + " | ".join(["!" * 500 + "x"] * 3) + "\n",
])
def test_deep_nesting_is_a_spec_error(text: str) -> None:
    with pytest.raises(SpecError, match=f"nests more than {MAX_DEPTH} operators deep"):
        parse_spec(text, "deep.gr1")


def test_big_quantifiers_expand_to_shallow_formulas() -> None:
    # forall over 5000 elements is joined as a balanced tree, not a chain 5000 deep
    spec = parse_spec("sys x[1..5000]\nguarantee forall i in 1..5000: x[i]\n", "big.gr1")
    assert len(spec.sys_init) == 1
    assert print_expr(spec.sys_init[0]).count("x[") == 5000


def test_moderately_long_chains_are_fine() -> None:
    names = [f"x{i}" for i in range(200)]
    spec = parse_spec(f"sys {', '.join(names)}\nguarantee {' | '.join(names)}\n")
    assert len(spec.sys_init) == 1


def test_parse_text_does_not_check() -> None:
    # Undeclared names and non-GR(1) forms are the checker's business.
    tree = parse_text("guarantee F G nobody\n")
    assert tree.statements == (ast.Part(ast.Side.GUARANTEE, None, ast.Temporal(
        ast.TempOp.EVENTUALLY, ast.Temporal(ast.TempOp.ALWAYS, ast.Name("nobody")))),)
    with pytest.raises(SpecError):
        parse_spec("guarantee F G nobody\n")


def test_declarations_parse_to_the_expected_tree() -> None:
    tree = parse_text("spec s\nenv a, b\nsys p[1..2][-1..0] : -3..7\ndefine n := 2\n"
                      "assume l: a\nguarantee b\n")
    assert tree == ast.Spec("s", (
        ast.VarDecl(ast.Owner.ENV, (ast.Declarator("a"), ast.Declarator("b")), None),
        ast.VarDecl(ast.Owner.SYS, (ast.Declarator("p", (ast.Dim(1, 2), ast.Dim(-1, 0))),),
                    ast.IntType(-3, 7)),
        ast.Define("n", ast.IntConst(2)),
        ast.Part(ast.Side.ASSUME, "l", ast.Name("a")),
        ast.Part(ast.Side.GUARANTEE, None, ast.Name("b")),
    ))


def test_nodes_carry_source_spans() -> None:
    tree = parse_text("sys x : 0..3\nguarantee G (x' = x + 1)\n")
    part = tree.statements[1]
    assert isinstance(part, ast.Part)
    assert part.span is not None and (part.span.line, part.span.col) == (2, 1)
    g = part.formula
    assert isinstance(g, ast.Temporal) and isinstance(g.arg, ast.Compare)
    cmp = g.arg
    assert cmp.span is not None and (cmp.span.col, cmp.span.end_col) == (14, 24)
    assert cmp.right.span is not None and cmp.right.span.col == 19


# -- expansion --------------------------------------------------------------------------------

Value = bool | int


def evaluate(e: ast.Expr, now: Mapping[str, Value], nxt: Mapping[str, Value]) -> Value:
    """Evaluate a core formula; ``nxt`` holds the next-step values."""
    match e:
        case ast.BoolConst(value=v) | ast.IntConst(value=v):
            return v
        case ast.Name(name=n):
            return now[n]
        case ast.Next(arg=arg):
            return evaluate(arg, nxt, {})
        case ast.Not(arg=arg):
            return not evaluate(arg, now, nxt)
        case ast.Binary(op=op, left=left, right=right):
            a, b = bool(evaluate(left, now, nxt)), bool(evaluate(right, now, nxt))
            return {ast.BinOp.AND: a and b, ast.BinOp.OR: a or b,
                    ast.BinOp.IMPLIES: (not a) or b, ast.BinOp.IFF: a == b}[op]
        case ast.Compare(op=op, left=left, right=right):
            x, y = evaluate(left, now, nxt), evaluate(right, now, nxt)
            return {ast.CmpOp.EQ: x == y, ast.CmpOp.NE: x != y, ast.CmpOp.LT: x < y,
                    ast.CmpOp.LE: x <= y, ast.CmpOp.GT: x > y, ast.CmpOp.GE: x >= y}[op]
        case ast.Arith(op=op, left=left, right=right):
            i, j = int(evaluate(left, now, nxt)), int(evaluate(right, now, nxt))
            return i + j if op is ast.ArithOp.ADD else i - j
        case _:
            raise AssertionError(f"not a core formula: {e!r}")


def names_in(e: ast.Expr) -> set[str]:
    match e:
        case ast.Name(name=n):
            return {n}
        case ast.Next(arg=a) | ast.Not(arg=a):
            return names_in(a)
        case ast.Binary(left=a, right=b) | ast.Compare(left=a, right=b) | \
                ast.Arith(left=a, right=b):
            return names_in(a) | names_in(b)
        case _:
            return set()


def valuations(names: list[str]) -> list[dict[str, Value]]:
    return [dict(zip(names, bits, strict=True))
            for bits in itertools.product([False, True], repeat=len(names))]


def only_init(text: str) -> ast.Expr:
    (formula,) = parse_spec(text).sys_init
    return formula


def test_forall_is_a_conjunction_and_exists_a_disjunction() -> None:
    cells = ["a[1]", "a[2]", "a[3]"]
    conj = only_init("sys a[1..3]\nguarantee forall i in 1..3: a[i]\n")
    disj = only_init("sys a[1..3]\nguarantee exists i in 1..3: a[i]\n")
    assert names_in(conj) == names_in(disj) == set(cells)
    for v in valuations(cells):
        assert evaluate(conj, v, {}) == all(v.values())
        assert evaluate(disj, v, {}) == any(v.values())


def test_empty_ranges_give_true_and_false() -> None:
    # The body would index out of range, but it is never instantiated.
    assert only_init("sys a[1..3]\nguarantee forall i in 5..4: a[i]\n") == ast.BoolConst(True)
    assert only_init("sys a[1..3]\nguarantee exists i in 5..4: a[i]\n") == ast.BoolConst(False)


def test_guards_exclude_out_of_range_indices() -> None:
    f = only_init("sys a[1..3]\nguarantee forall i in 0..4 if i >= 1 & i <= 3: a[i]\n")
    assert names_in(f) == {"a[1]", "a[2]", "a[3]"}
    g = only_init("sys a[1..3][1..3]\n"
                  "guarantee forall i in 1..3, j in 1..3 if (i, j) != (2, 2): !a[i][j]\n")
    assert names_in(g) == {f"a[{i}][{j}]" for i in range(1, 4) for j in range(1, 4)} - {"a[2][2]"}
    with pytest.raises(SpecError, match="out of range"):
        parse_spec("sys a[1..3]\nguarantee forall i in 0..4: a[i]\n")


def test_a_later_range_may_use_an_earlier_index() -> None:
    f = only_init("sys b[1..3][1..3]\nguarantee exists i in 1..3, j in i..3: b[i][j]\n")
    upper = {f"b[{i}][{j}]" for i in range(1, 4) for j in range(i, 4)}
    assert names_in(f) == upper
    for v in valuations(sorted(upper)):
        assert evaluate(f, v, {}) == any(v.values())


def test_defines_of_constants_in_ranges_and_indices() -> None:
    f = only_init("sys a[1..4]\ndefine n := 3\ndefine m := n - 1\n"
                  "guarantee (forall i in 1..n: a[i]) & !a[m + 2]\n")
    cells = ["a[1]", "a[2]", "a[3]", "a[4]"]
    assert names_in(f) == set(cells)
    for v in valuations(cells):
        assert evaluate(f, v, {}) == (v["a[1]"] and v["a[2]"] and v["a[3]"] and not v["a[4]"])


def test_defines_expand_where_used() -> None:
    spec = parse_spec("env e\nsys s\ndefine both := e & s\nguarantee G (both -> s')\n")
    (safety,) = spec.sys_safety
    assert safety == ast.Binary(ast.BinOp.IMPLIES, ast.Binary(
        ast.BinOp.AND, ast.Name("e"), ast.Name("s")), ast.Next(ast.Name("s")))


def test_tuple_comparison_is_elementwise() -> None:
    f = only_init("sys x : 0..3\nsys y : 0..3\nguarantee (x, y) != (1, 2)\n")
    for x, y in itertools.product(range(4), repeat=2):
        assert evaluate(f, {"x": x, "y": y}, {}) == ((x, y) != (1, 2))


def test_conjuncts_are_classified_and_safety_joined() -> None:
    spec = parse_spec("env e\nsys s\nassume e & G (e' | s) & G F e\n"
                      "guarantee s & G s' & G (s -> s') & G F s & G F !s\n")
    kinds = [(p.side.value, p.kind) for p in spec.parts]
    assert kinds == [("assume", Kind.INIT), ("assume", Kind.SAFETY), ("assume", Kind.LIVENESS),
                     ("guarantee", Kind.INIT), ("guarantee", Kind.SAFETY),
                     ("guarantee", Kind.LIVENESS), ("guarantee", Kind.LIVENESS)]
    assert spec.sys_liveness == (ast.Name("s"), ast.Not(ast.Name("s")))
    (safety,) = spec.sys_safety
    for s, s2 in itertools.product([False, True], repeat=2):
        assert evaluate(safety, {"s": s}, {"s": s2}) == (s2 and ((not s) or s2))


def _reach(text: str, stage: str, n: int) -> None:
    checked = check_text(text)
    spec = checked.spec
    var = spec.variable(stage)
    assert (var.owner, var.lo, var.hi, var.is_bool, var.auxiliary) == (
        ast.Owner.SYS, 0, n, False, True)
    assert len(checked.rewrites) == 1 and f"'{stage} : 0..{n}'" in checked.rewrites[0]
    generated = [p for p in spec.parts if p.note is not None]
    assert [(p.side, p.kind) for p in generated] == [
        (ast.Side.GUARANTEE, Kind.INIT), (ast.Side.GUARANTEE, Kind.SAFETY),
        (ast.Side.GUARANTEE, Kind.LIVENESS)]
    init, safety, live = (p.formula for p in generated)
    targets = [f"p{k}" for k in range(1, n + 1)]
    for k in range(n + 1):
        assert evaluate(init, {stage: k}, {}) == (k == 0)
        assert evaluate(live, {stage: k}, {}) == (k == n)
    # The counting rule: stage' = stage + the number of consecutive targets true now,
    # starting with the first one not met yet.
    for k in range(n + 1):
        for v in valuations(targets):
            count = 0
            while k + count < n and v[targets[k + count]]:
                count += 1
            for k2 in range(n + 1):
                assert evaluate(safety, {**v, stage: k}, {stage: k2}) == (k2 == k + count), (
                    k, v, k2)


def test_nested_reachability_of_three_targets_counts_in_order() -> None:
    _reach("env p1, p2, p3\nguarantee F (p1 & F (p2 & F p3))\n", "reach1_stage", 3)


def test_nested_reachability_label_names_the_memory() -> None:
    _reach("sys p1, p2\nguarantee G (p1 | p2)\nguarantee visit: F (p1 & F p2)\n", "visit_stage", 2)
    _reach("sys p1\nguarantee F p1\n", "reach1_stage", 1)


def test_nested_reachability_memory_does_not_clash_with_declared_names() -> None:
    _reach("sys p1, p2, visit_stage\nguarantee visit_stage\nguarantee visit: F (p1 & F p2)\n",
           "_visit_stage", 2)


def test_nested_reachability_with_a_conjunction_as_target() -> None:
    spec = parse_spec("env p1, q\nsys p2\nguarantee F (p1 & q & F p2)\n")
    (safety,) = spec.sys_safety
    for p1, q, p2 in itertools.product([False, True], repeat=3):
        met = 0 if not (p1 and q) else (2 if p2 else 1)
        for k2 in range(3):
            now = {"p1": p1, "q": q, "p2": p2, "reach1_stage": 0}
            assert evaluate(safety, now, {"reach1_stage": k2}) == (k2 == met)


def test_the_committed_parser_is_the_parser_of_the_grammar() -> None:
    """``mtdra/spec/lalr_parser.py`` is what ``tools/generate_parser.py`` writes for the grammar
    and the installed lark: regenerating it gives the same bytes."""
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "generate_parser.py"),
                           "--check"], capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr


def test_parsing_imports_neither_lark_nor_a_cache(tmp_path: Path) -> None:
    code = ("import sys; from mtdra.spec import parse_spec; parse_spec('env x : 0..3'); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('lark', 'interegular')))")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=120, check=True)
    assert done.stdout.strip() == "[]"
    assert list(tmp_path.iterdir()) == []


def _chain(operator: str, count: int) -> str:
    return "sys a\nguarantee G (" + f" {operator} ".join(["a"] * count) + ")\n"


@pytest.mark.parametrize("operator", ["->", "<->"])
def test_a_formula_nested_deeper_than_the_limit_is_a_located_error(operator: str) -> None:
    text = _chain(operator, 20_000)
    with pytest.raises(SpecError) as caught:
        parse_spec(text, "deep.gr1")
    error = caught.value
    assert error.message == f"this formula nests more than {MAX_DEPTH} operators deep"
    assert error.span is not None and error.span.line == 2
    shown = str(error).splitlines()
    assert shown[0].startswith("deep.gr1:2:") and len(shown[1]) < 120


def _depth(expr: ast.Expr) -> int:
    deepest, stack = 0, [(expr, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in ast.children(node))
    return deepest


@pytest.mark.parametrize("operator", ["&", "|"])
def test_a_long_chain_of_one_associative_connective_is_rebalanced(operator: str) -> None:
    """20,000 operands of ``&`` (or ``|``) in one formula, 20,000 levels as parsed, are
    rebuilt as a balanced tree: accepted, about log2(20,000) deep, the operands in their order,
    and the printed spec parses back to the same tree."""
    count = 20_000
    text = ("sys a[0..19999]\nguarantee G ("
            + f" {operator} ".join(f"a[{k}]" for k in range(count)) + ")\n")
    surface = parse_text(text, "long.gr1")
    (part,) = [s for s in surface.statements if isinstance(s, ast.Part)]
    assert _depth(part.formula) <= 20
    assert ast.names_in(part.formula) == ("a",)
    assert [print_expr(i) for i in _leaves(part.formula)] == [str(k) for k in range(count)]
    assert parse_text(print_spec(surface)) == surface
    spec = parse_spec(text, "long.gr1")
    assert len(spec.sys_safety) == 1


def _leaves(expr: ast.Expr) -> list[ast.Expr]:
    """The index expressions of the array elements in ``expr``, left to right."""
    found: list[ast.Expr] = []
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Index):
            found.extend(node.indices)
        else:
            stack.extend(reversed(ast.children(node)))
    return found


def test_a_chain_within_the_limit_keeps_the_tree_it_was_parsed_to() -> None:
    surface = parse_text("sys a, b, c, d\nguarantee a & b & c & d\n")
    (part,) = [s for s in surface.statements if isinstance(s, ast.Part)]
    left = part.formula
    assert isinstance(left, ast.Binary) and isinstance(left.left, ast.Binary)
    assert isinstance(left.left.left, ast.Binary) and left.right == ast.Name("d")


@pytest.mark.parametrize("goals", [("g0", "g1"), ("g0 & g1",)])
def test_a_rebalanced_conjunction_solves_as_its_parts_do(goals: tuple[str, ...]) -> None:
    """A mutual exclusion of 30 outputs written as one conjunction of its 435 pairs (deeper
    than the limit as written) gives the verdict of the same pairs written as 435 parts:
    realizable when g0 and g1 need only take turns, not when they must hold together."""
    names = [f"g{k}" for k in range(30)]
    pairs = [f"G !({a} & {b})" for i, a in enumerate(names) for b in names[i + 1:]]
    head = "sys " + ", ".join(names) + "\n" + "".join(f"guarantee G F ({g})\n" for g in goals)
    one = parse_spec(head + "guarantee " + " & ".join(pairs) + "\n", "one.gr1")
    many = parse_spec(head + "".join(f"guarantee {p}\n" for p in pairs), "many.gr1")
    expected = len(goals) == 2
    assert solve(one).realizable is solve(many).realizable is expected


def test_a_formula_at_the_limit_goes_through_every_stage(tmp_path: Path) -> None:
    """At :data:`MAX_DEPTH` the checker, the solver, the exporters and both verifiers (each in
    a program of its own, as users run them) accept the formula."""
    # G, the MAX_DEPTH - 2 operators -> under it, and the last atom: MAX_DEPTH levels in all.
    spec = tmp_path / "deep.gr1"
    spec.write_text("sys a\nguarantee G F a\nguarantee G ("
                    + " -> ".join(["a"] * (MAX_DEPTH - 1)) + ")\n")
    strategy = tmp_path / "s.json"
    for argv in (["-m", "mtdra", "synth", str(spec), "-o", str(strategy)],
                 ["-m", "mtdra.verify.cli", str(strategy)],
                 ["-m", "mtdra.verify.cli", "--symbolic", str(strategy)],
                 *(["-m", "mtdra", "export", str(spec), "--format", f, "-o",
                    str(tmp_path / f"deep.{f}")]
                   for f in ("structuredslugs", "slugsin", "smv", "tlsf"))):
        done = subprocess.run([sys.executable, *argv], capture_output=True, text=True,
                              timeout=300, check=False)
        assert done.returncode == 0, (argv, done.stderr)
    deeper = tmp_path / "deeper.gr1"
    deeper.write_text(spec.read_text().replace("G (a", "G (a -> a"))
    done = subprocess.run([sys.executable, "-m", "mtdra", "check", str(deeper)],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 2
    assert f"nests more than {MAX_DEPTH} operators deep" in done.stderr
