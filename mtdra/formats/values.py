"""Values of spec variables as strategy files hold them: Python ``bool`` for a boolean
variable, ``int`` for an integer one (never a ``bool``)."""

from __future__ import annotations

from mtdra.spec.gr1spec import Variable

Value = bool | int


def in_domain(variable: Variable, value: object) -> bool:
    """Whether ``value`` (as read from JSON, say) is a value of ``variable``'s type and domain."""
    if variable.is_bool:
        return type(value) is bool
    return type(value) is int and variable.lo <= value <= variable.hi


def format_value(value: Value) -> str:
    """``true``/``false`` for a boolean, the number for an integer, as messages write them."""
    if type(value) is bool:
        return "true" if value else "false"
    return str(value)
