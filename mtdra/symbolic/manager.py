"""The one place that chooses a BDD backend.

``dd`` offers two managers with the same interface: ``dd.cudd`` (CUDD, in C; the default) and
``dd.autoref`` (pure Python, slower, always available). Everything in mtdra that builds BDDs
gets its manager from :func:`make_manager`; nothing else imports ``dd``'s backends.

Managers and nodes are typed by the protocols of ``mtdra.bdd``, which both backends satisfy.
"""

from __future__ import annotations

from collections.abc import Sequence
from enum import StrEnum

from mtdra.bdd import Manager, Node
from mtdra.errors import InputError
from mtdra.resources import bdd_memory_limit


class Backend(StrEnum):
    """The BDD libraries :func:`make_manager` knows."""

    CUDD = "cudd"
    AUTOREF = "autoref"

CUDD_INITIAL_CACHE = 2**16
"""Slots of CUDD's computed table at the start. CUDD's default, 2**18 slots, is filled when the
manager is made, which is most of a small game's solve time; CUDD doubles the table whenever
its hit rate is above 30%, so large games get the larger table anyway.

The memory estimate stays dd's (1 GiB): CUDD also derives from it the bound above which it
collects garbage eagerly and stops growing its tables, which no later call can raise, so a
smaller estimate makes large games much slower (``docs/performance.md``)."""


def make_manager(backend: str = "cudd", *, reorder: bool = False) -> Manager:
    """Return a fresh BDD manager of the named backend.

    ``backend`` is ``"cudd"`` or ``"autoref"``. Dynamic variable reordering is off unless
    ``reorder`` is set (CUDD enables it by default; we do not, so that the documented variable
    order holds and runs are reproducible). Raises ``InputError`` for an unknown backend name.
    """
    if backend == "cudd":
        import dd.cudd

        manager = dd.cudd.BDD(initial_cache_size=CUDD_INITIAL_CACHE)
        limit = bdd_memory_limit()
        if limit is not None:  # --memory-limit: CUDD's allocations fail beyond it
            manager.configure(max_memory=limit)
    elif backend == "autoref":
        import dd.autoref

        manager = dd.autoref.BDD()
    else:
        raise InputError(
            f"unknown BDD backend {backend!r}", hint=f"choose one of: {', '.join(Backend)}"
        )
    manager.configure(reordering=reorder)
    chosen: Manager = manager
    return chosen


def keep_pairs(manager: Manager, firsts: Sequence[str]) -> None:
    """Have CUDD's reordering move each variable of ``firsts`` together with the variable
    declared right after it (its next-step copy), as one block; the pure-Python backend has
    no such blocks and is left as it is. Call it before any BDD is built."""
    if type(manager).__module__ != "dd.cudd" or not firsts:
        return
    import dd.cudd

    assert isinstance(manager, dd.cudd.BDD)
    manager.group(dict.fromkeys(firsts, 2))


def and_exists(manager: Manager, u: Node, v: Node, qvars: Sequence[str]) -> Node:
    """``∃ qvars. u ∧ v``: with CUDD one relational product (``Cudd_bddAndAbstract``), which
    never builds the conjunction in full; with the pure-Python backend the plain two steps."""
    if not qvars:
        return u & v
    if type(manager).__module__ == "dd.cudd":
        import dd.cudd

        product: Node = dd.cudd.and_exists(u, v, qvars)
        return product
    return manager.exist(qvars, u & v)


def disjunction(manager: Manager, nodes: Sequence[Node]) -> Node:
    """The disjunction of ``nodes``, joined pairwise (cheaper than one by one into a BDD that
    keeps growing)."""
    layer = list(nodes)
    if not layer:
        return manager.false
    while len(layer) > 1:
        layer = [layer[k] | layer[k + 1] if k + 1 < len(layer) else layer[k]
                 for k in range(0, len(layer), 2)]
    return layer[0]


def exactly_one(manager: Manager, nodes: Sequence[Node]) -> Node:
    """Exactly one of ``nodes`` is true (a BDD linear in their number)."""
    none, one = manager.true, manager.false
    for x in nodes:
        none, one = none & ~x, (one & ~x) | (none & x)
    return one


def node_lists(m: Manager, root: Node) -> tuple[list[int], list[int], list[int], int]:
    """The BDD of ``root`` as lists: node 0 is the true constant; node k > 0 tests the
    variable at ``level[k]`` and has the child edges ``low[k]`` and ``high[k]``. An edge is
    ``2 * node + c``, c = 1 where it complements; the last item is the root's edge."""
    true = m.true
    index = {int(true): 0}
    levels, lows, highs = [-1], [0], [0]
    children: list[tuple[Node, Node]] = [(true, true)]

    def regular(u: Node) -> Node:
        return ~u if u.negated else u

    todo = [regular(root)]
    while todo:
        u = todo.pop()
        if int(u) in index:
            continue
        index[int(u)] = len(levels)
        levels.append(u.level)
        pair = (u.low, u.high)
        children.append(pair)
        lows.append(0)
        highs.append(0)
        for child in pair:
            child = regular(child)
            if int(child) not in index:
                todo.append(child)

    def edge(u: Node) -> int:
        return 2 * index[int(regular(u))] + int(bool(u.negated))

    for k in range(1, len(levels)):
        low_child, high_child = children[k]
        lows[k], highs[k] = edge(low_child), edge(high_child)
    return levels, lows, highs, edge(root)


def node_count(node: Node) -> int:
    """Number of BDD nodes reachable from ``node`` (its DAG size)."""
    return int(node.dag_size)
