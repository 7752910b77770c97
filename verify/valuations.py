"""Explicit valuations of a ``GR1Spec``'s variables, and names for its parts in messages.

Enumeration order is fixed: variables in spec order, the last one changing fastest; a boolean
takes ``False`` before ``True``, an integer its values upwards. Booleans are Python ``bool``,
integers ``int``, as ``verify.evaluate`` expects.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence

from mtdra.spec.ast import Side
from mtdra.spec.gr1spec import GR1Part, GR1Spec, Variable
from verify.evaluate import Valuation, Value


def domain(variable: Variable) -> tuple[Value, ...]:
    """The values ``variable`` may take, in enumeration order."""
    if variable.is_bool:
        return (False, True)
    return tuple(range(variable.lo, variable.hi + 1))


def in_domain(variable: Variable, value: object) -> bool:
    """Whether ``value`` (as read from JSON, say) is a value of ``variable``'s type and domain."""
    if variable.is_bool:
        return type(value) is bool
    return type(value) is int and variable.lo <= value <= variable.hi


def all_valuations(variables: Sequence[Variable]) -> tuple[dict[str, Value], ...]:
    """Every valuation of ``variables`` within their domains (one empty valuation if none)."""
    names = [v.name for v in variables]
    return tuple(
        dict(zip(names, values, strict=True))
        for values in itertools.product(*(domain(v) for v in variables))
    )


def format_value(value: Value) -> str:
    if type(value) is bool:
        return "true" if value else "false"
    return str(value)


def format_valuation(valuation: Valuation, names: Iterable[str] | None = None) -> str:
    """``r1=true, p=3``, in the order of ``names`` (default: the valuation's own order)."""
    keys = list(valuation) if names is None else list(names)
    return ", ".join(f"{k}={format_value(valuation[k])}" for k in keys)


def part_label(spec: GR1Spec, part: GR1Part) -> str:
    """How messages name a part: its name, else ``guarantee #2 (line 7)``.

    The number counts the parts of the same side (assumptions or guarantees) in spec order,
    from 1; the line is given when the part has a source span.
    """
    if part.name:
        return part.name
    same_side = [p for p in spec.parts if p.side is part.side]
    matches = [k for k, p in enumerate(same_side, start=1) if p is part]
    matches = matches or [k for k, p in enumerate(same_side, start=1) if p == part]
    number = matches[0] if matches else 0
    word = "guarantee" if part.side is Side.GUARANTEE else "assumption"
    where = f" (line {part.span.line})" if part.span is not None else ""
    return f"{word} #{number}{where}"
