"""Names vulture reports as unused that are used, in ways it cannot see.

Pass this file to vulture with the packages:

    vulture mtdra bench verify exporters tools/vulture_whitelist.py --min-confidence 60 \
        --exclude lalr_parser.py

(``mtdra/spec/lalr_parser.py`` is lark's generated parser.) Each line names an attribute or a
variable; vulture counts it as used. The names are grouped by how they are used.
"""
# ruff: noqa: B018


class _Anything:
    """Any attribute is None, so that running this file does nothing."""

    def __getattr__(self, name: str) -> None:
        return None


_ = _Anything()

# The builders of the parse tree, called by the name of the grammar rule (``getattr(builders,
# node.data)`` in mtdra.spec.parser).
_.var_decl
_.declarator
_.bool_type
_.int_type
_.until
_.next_op
_.next_call
_.int_lit
_.neg_int

# Enum members found by value (``QuantKind(text)``, ``Order(name)``, ``Backend(name)``) or by
# iterating the enum (``", ".join(Order)``).
_.EXISTS
_.DECLARATION
_.INDEX
_.INTERLEAVE
_.AUTOREF

# Parameters that an interface requires: argparse's ``Action.__call__``, signal handlers, a
# context manager's ``__exit__``.
_.namespace
_.option_string
_.signum
_.exc

# The parameters and methods of the BDD manager's interface (the ``Protocol`` in mtdra.bdd),
# which dd's managers implement.
_.kw
_.definitions
_.as_levels
_.nvars
_.care_vars
_.dvars

# Module attribute hooks, called by Python (PEP 562).
_.__getattr__
_.__dir__

# Settings read by the library that owns the object: reprlib's limits (mtdra.readers), the
# attributes of a scipy event function (mtdra.hybrid.automaton), omega's automaton options
# (bench.omega_peer).
_.maxlevel
_.maxdict
_.maxlist
_.maxset
_.maxtuple
_.maxother
_.maxstring
_.maxlong
_.terminal
_.direction
_.moore
_.plus_one
_.qinit

# A parser method called by name (``self._left(..., "implication", ...)`` in
# mtdra.exporters.slugs_import).
_.implication

# Public functions that only the tests call: part of the modules' documented interface.
_.hold_field
_.hold_violations
_.exit_violations
_.is_winning
_.winning_valuations
_.explicit_realizable
_.scenario_realizable
_.extract
