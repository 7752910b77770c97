"""The one place that chooses a BDD backend.

``dd`` offers two managers with the same interface: ``dd.cudd`` (CUDD, in C; the default) and
``dd.autoref`` (pure Python, slower, always available). Everything in mtdra that builds BDDs
gets its manager from :func:`make_manager`; nothing else imports ``dd``'s backends.

BDD nodes are typed as :data:`Node` (``Any``) because ``dd`` ships no type information.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from mtdra.errors import InputError

Node = Any
"""A BDD node of either backend (``dd.cudd.Function`` or ``dd.autoref.Function``)."""

Manager = Any
"""A BDD manager of either backend (``dd.cudd.BDD`` or ``dd.autoref.BDD``)."""

BACKENDS = ("cudd", "autoref")


def make_manager(backend: str = "cudd", *, reorder: bool = False) -> Manager:
    """Return a fresh BDD manager of the named backend.

    ``backend`` is ``"cudd"`` or ``"autoref"``. Dynamic variable reordering is off unless
    ``reorder`` is set (CUDD enables it by default; we do not, so that the documented variable
    order holds and runs are reproducible). Raises ``InputError`` for an unknown backend name.
    """
    if backend == "cudd":
        import dd.cudd

        manager = dd.cudd.BDD()
    elif backend == "autoref":
        import dd.autoref

        manager = dd.autoref.BDD()
    else:
        raise InputError(
            f"unknown BDD backend {backend!r}", hint=f"choose one of: {', '.join(BACKENDS)}"
        )
    manager.configure(reordering=reorder)
    return manager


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
