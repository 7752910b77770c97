"""Symbolic layer: the only part of mtdra that imports ``dd``.

``make_manager`` chooses the backend, ``VarTable`` encodes variables, ``Compiler`` turns core
formulas into BDDs and ``build_game`` assembles the GR(1) game of a specification.
"""

from mtdra.bdd import Manager, Node
from mtdra.symbolic.compiler import Compiler, IntTerm
from mtdra.symbolic.encoding import Order, Valuation, Value, VarTable, variable_order
from mtdra.symbolic.game import SymbolicGame, build_game
from mtdra.symbolic.manager import (
    Backend,
    and_exists,
    disjunction,
    exactly_one,
    make_manager,
    node_count,
    node_lists,
)

__all__ = [
    "Backend",
    "Compiler",
    "IntTerm",
    "Manager",
    "Node",
    "Order",
    "SymbolicGame",
    "Valuation",
    "Value",
    "VarTable",
    "and_exists",
    "build_game",
    "disjunction",
    "exactly_one",
    "make_manager",
    "node_count",
    "node_lists",
    "variable_order",
]
