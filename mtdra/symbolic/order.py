"""Which integer variables to interleave: the ``"related"`` variable order.

Two integers whose digits lie far apart in the BDD order make a comparison between them, such
as ``ar = d1r``, exponential in their width, because the BDD must remember every digit of the
first until it reaches the second. Putting their digits side by side (``ar.4, d1r.4, ar.3,
d1r.3, …``) keeps it linear. The ``"interleave"`` order does that for every group of integers of
equal width, which also puts unrelated integers together and can make relations between many
of them explode. The ``"related"`` order pairs only what the spec compares.

How the groups are found: every comparison atom (``=``, ``<``, …, with its sums and
differences) links the integer variables it reads; a variable and its next-step copy count as
one (they stand side by side in every order anyway). The links are counted; integers are then
joined, the most frequent link first (ties in the order met), as long as the joined group has
at most ``max_group`` members (default :data:`MAX_GROUP`). Booleans are never grouped.

A second pass zips groups that a conjunction of comparisons reads together, such as the rows
group and the columns group in ``ar = d1r & ac = d1c`` (the attacker stands on the defender's
cell), when both groups mix the two players' integers and the zipped group has at most
``max_zip`` members (default :data:`MAX_ZIP`). The distance between two vehicles couples their
rows and columns, and the winning regions of these games follow it: zipped, the grid games
solve several times faster. Groups of one player's integers alone (a second defender's current
and previous cells, all the environment's) are not zipped, and the limit stays at four: both
made swap capture with two defenders slower. The measurements are in ``docs/performance.md``
("Figures behind the code's limits and choices").
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

from mtdra.spec.ast import Arith, Binary, BinOp, Compare, Expr, Name, Next, Not
from mtdra.spec.gr1spec import GR1Spec

MAX_GROUP = 3
"""The largest group of integers whose digits are interleaved (see the module docstring)."""

MAX_ZIP = 4
"""The largest group made by zipping two groups compared in one conjunction."""


def related_groups(spec: GR1Spec, max_group: int = MAX_GROUP,
                   max_zip: int = MAX_ZIP) -> list[list[str]]:
    """Groups of at least two integer variables of ``spec`` to interleave, each in spec order,
    the groups ordered by their first member in spec order."""
    ints = [v.name for v in spec.variables if not v.is_bool]
    position = {name: k for k, name in enumerate(ints)}
    links = _count_links(_all_formulas(spec), set(ints))
    parent = {name: name for name in ints}
    size = dict.fromkeys(ints, 1)

    def root(name: str) -> str:
        while parent[name] != name:
            parent[name] = parent[parent[name]]
            name = parent[name]
        return name

    def join(counts: dict[tuple[str, str], int], limit: int,
             allowed: Callable[[str], bool] = lambda group: True) -> None:
        # Most frequent link first; ties in the order the links were met (dicts keep it).
        for (a, b), _ in sorted(counts.items(), key=lambda item: -item[1]):
            ra, rb = root(a), root(b)
            if ra != rb and size[ra] + size[rb] <= limit and allowed(ra) and allowed(rb):
                parent[rb] = ra
                size[ra] += size[rb]

    join(links, max_group)
    # Second pass: zip groups that mix both players' integers and that the spec compares
    # together in one conjunction (see the module docstring).
    owners = {v.name: v.owner for v in spec.variables}

    def mixed(group: str) -> bool:
        return len({owners[name] for name in ints if root(name) == group}) > 1

    join(_count_conjunctions(_all_formulas(spec), set(ints), root), max_zip, mixed)
    groups: dict[str, list[str]] = {}
    for name in ints:
        groups.setdefault(root(name), []).append(name)
    found = [members for members in groups.values() if len(members) > 1]
    return sorted(found, key=lambda members: position[members[0]])


def _count_conjunctions(formulas: Iterable[Expr], ints: set[str],
                        root: Callable[[str], str]) -> dict[tuple[str, str], int]:
    """How many conjunctions of comparison atoms read each pair of groups (named by their
    roots), such as ``ar = d1r & ac = d1c``."""
    links: dict[tuple[str, str], int] = {}
    seen: set[int] = set()

    def conjunction(expr: Expr) -> list[Expr] | None:
        if not (isinstance(expr, Binary) and expr.op is BinOp.AND):
            return None
        roots: list[str] = []
        others: list[Expr] = []
        for conjunct in _conjuncts(expr, seen):
            if isinstance(conjunct, Compare):
                for name in _reading_order(conjunct, ints):
                    if root(name) not in roots:
                        roots.append(root(name))
            else:
                others.append(conjunct)
        _count_pairs(links, roots)
        return others

    _visit_once(formulas, conjunction, seen)
    return links


def _conjuncts(expr: Expr, seen: set[int]) -> list[Expr]:
    if isinstance(expr, Binary) and expr.op is BinOp.AND:
        seen.add(id(expr))
        return _conjuncts(expr.left, seen) + _conjuncts(expr.right, seen)
    return [expr]


def _all_formulas(spec: GR1Spec) -> Iterable[Expr]:
    for part in spec.parts:
        yield part.formula


def _count_links(formulas: Iterable[Expr], ints: set[str]) -> dict[tuple[str, str], int]:
    """How many comparison atoms read each pair of integers (each atom object counted once)."""
    links: dict[tuple[str, str], int] = {}

    def atom(expr: Expr) -> None:
        if isinstance(expr, Compare):
            _count_pairs(links, _reading_order(expr, ints))

    _visit_once(formulas, atom, set())
    return links


def _visit_once(formulas: Iterable[Expr], visit: Callable[[Expr], list[Expr] | None],
                seen: set[int]) -> None:
    """Call ``visit`` on every node of ``formulas`` once (by identity), left to right, going
    down through the connectives, ``!`` and next. Where ``visit`` returns a list, the walk
    goes on into those nodes instead of the node's own operands."""
    stack: list[Expr] = list(formulas)
    while stack:
        expr = stack.pop()
        if id(expr) in seen:
            continue
        seen.add(id(expr))
        inner = visit(expr)
        if inner is not None:
            stack.extend(inner)
        elif isinstance(expr, Binary):
            stack.extend((expr.right, expr.left))
        elif isinstance(expr, Not | Next):
            stack.append(expr.arg)


def _count_pairs(links: dict[tuple[str, str], int], names: list[str]) -> None:
    """Count one link for each pair of ``names``."""
    for k, a in enumerate(names):
        for b in names[k + 1:]:
            key = (a, b) if a < b else (b, a)
            links[key] = links.get(key, 0) + 1


def _reading_order(expr: Expr, ints: set[str]) -> list[str]:
    match expr:
        case Name(name=name):
            return [name] if name in ints else []
        case Next(arg=arg) | Not(arg=arg):
            return _reading_order(arg, ints)
        case Compare(left=left, right=right) | Arith(left=left, right=right) | Binary(
            left=left, right=right
        ):
            result = _reading_order(left, ints)
            return result + [n for n in _reading_order(right, ints) if n not in result]
        case _:
            return []


def width_groups(names: Sequence[tuple[str, int]]) -> list[list[str]]:
    """The ``"interleave"`` order's groups: integers (name, width) of equal width, in the
    order given; only groups of at least two."""
    groups: dict[int, list[str]] = {}
    for name, width in names:
        groups.setdefault(width, []).append(name)
    return [members for members in groups.values() if len(members) > 1]
