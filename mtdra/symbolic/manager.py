"""The one place that chooses a BDD backend.

``dd`` offers two managers with the same interface: ``dd.cudd`` (CUDD, in C; the default) and
``dd.autoref`` (pure Python, slower, always available). Everything in mtdra that builds BDDs
gets its manager from :func:`make_manager`; nothing else imports ``dd``'s backends.

BDD nodes are typed as :data:`Node` (``Any``) because ``dd`` ships no type information.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from mtdra.errors import InputError
from mtdra.resources import bdd_memory_limit

Node = Any
"""A BDD node of either backend (``dd.cudd.Function`` or ``dd.autoref.Function``)."""

Manager = Any
"""A BDD manager of either backend (``dd.cudd.BDD`` or ``dd.autoref.BDD``)."""

BACKENDS = ("cudd", "autoref")

CUDD_INITIAL_CACHE = 2**16
"""Slots of CUDD's computed table at the start. CUDD's default, 2**18 slots, is filled when the
manager is made: 7 ms and 7.7 MiB before the first BDD, which is most of a 16 x 16 verdict's
solve time. CUDD doubles the table whenever its hit rate is above 30%, so large games get the
larger table anyway: 64 x 64 and 128 x 128 solve as fast as with the default.

The memory estimate stays dd's (1 GiB). CUDD sizes its death row from it (8 MiB cleared when
the manager is made, about 4 ms of every run; dd's constructor then turns reordering on, which
shrinks the row to one entry, so it is never used), but also the bound above which it collects
garbage eagerly and stops growing its tables (nine tenths of it), which no later call can
raise. Told to expect 64 MiB, the 16 x 16 verdict made its manager in 1.5 ms instead of 5.3 ms;
but the counterstrategy of ``v4_swap_2`` (136 MiB in CUDD) took 23.5 s instead of 8.4 s, and
``v5_swap_2``'s ends with 926 MiB in CUDD."""


def make_manager(backend: str = "cudd", *, reorder: bool = False) -> Manager:
    """Return a fresh BDD manager of the named backend.

    ``backend`` is ``"cudd"`` or ``"autoref"``. Dynamic variable reordering is off unless
    ``reorder`` is set (CUDD enables it by default; we do not, so that the documented variable
    order holds and runs are reproducible). Raises ``InputError`` for an unknown backend name.
    """
    if backend == "cudd":
        load_dd()
        import dd.cudd

        manager = dd.cudd.BDD(initial_cache_size=CUDD_INITIAL_CACHE)
        limit = bdd_memory_limit()
        if limit is not None:  # --memory-limit: CUDD's allocations fail beyond it
            manager.configure(max_memory=limit)
    elif backend == "autoref":
        load_dd()
        import dd.autoref

        manager = dd.autoref.BDD()
    else:
        raise InputError(
            f"unknown BDD backend {backend!r}", hint=f"choose one of: {', '.join(BACKENDS)}"
        )
    manager.configure(reordering=reorder)
    return manager


def load_dd() -> None:
    """Import dd (both backends), without networkx; :func:`make_manager` does it when it makes
    the first manager. dd imports networkx, when it is installed, only for its own graph
    conversions, which mtdra does not use; that import is 80 ms of the 360 ms that ``mtdra
    synth`` took on a 16 x 16 grid. A module set to None in ``sys.modules`` makes its import
    fail, so dd goes on without it; networkx is importable again afterwards (the strategy plots
    use it). ``mtdra synth`` calls this while it starts up (see ``mtdra.process``): importing
    dd makes tens of thousands of objects, which Python's collector would otherwise walk."""
    if "dd" in sys.modules or "networkx" in sys.modules:
        return
    sys.modules["networkx"] = None  # type: ignore[assignment]
    try:
        import dd
        import dd._utils  # noqa: F401
    finally:
        del sys.modules["networkx"]


def and_exists(manager: Manager, u: Node, v: Node, qvars: Sequence[str]) -> Node:
    """``∃ qvars. u ∧ v``: with CUDD one relational product (``Cudd_bddAndAbstract``), which
    never builds the conjunction in full; with the pure-Python backend the plain two steps."""
    if not qvars:
        return u & v
    if type(manager).__module__ == "dd.cudd":
        import dd.cudd

        return dd.cudd.and_exists(u, v, qvars)
    return manager.exist(qvars, u & v)


def node_count(node: Node) -> int:
    """Number of BDD nodes reachable from ``node`` (its DAG size)."""
    return int(node.dag_size)
