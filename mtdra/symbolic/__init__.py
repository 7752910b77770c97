"""Symbolic layer: the only part of mtdra that imports ``dd``.

``make_manager`` chooses the backend, ``VarTable`` encodes variables, ``Compiler`` turns core
formulas into BDDs and ``build_game`` assembles the GR(1) game of a specification.
"""

from mtdra.symbolic.compiler import Compiler, IntTerm
from mtdra.symbolic.encoding import ORDERS, Valuation, Value, VarTable, variable_order
from mtdra.symbolic.game import SymbolicGame, build_game
from mtdra.symbolic.manager import (
    BACKENDS,
    Manager,
    Node,
    and_exists,
    load_dd,
    make_manager,
    node_count,
)

__all__ = [
    "BACKENDS",
    "ORDERS",
    "Compiler",
    "IntTerm",
    "Manager",
    "Node",
    "SymbolicGame",
    "Valuation",
    "Value",
    "VarTable",
    "and_exists",
    "build_game",
    "load_dd",
    "make_manager",
    "node_count",
    "variable_order",
]
