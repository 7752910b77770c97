"""Names in Slugs' two formats, and Slugs' encoding of integer variables by bits.

Slugs' structured parser reads identifiers ``[a-zA-Z_.'@][a-zA-Z0-9_.'@]*`` and reserves
``X F G U W FALSE TRUE next LEASTSIGNIFICANTBITOVERWRITES``; ``'`` marks a next value and ``@``
the bits of integers. Our flattened array elements ``a[2][-3]`` are written ``a.2.m3`` (our
names never contain ``.``, so this is reversible), and a name that Slugs reserves gets a
trailing dot (``W`` is written ``W.``).

An integer ``x : lo..hi`` is stored, as by Slugs' ``compiler.py``, in the bits of ``x - lo``,
least significant first, named ``x@0.lo.hi``, ``x@1``, ... (see Slugs' doc/input_formats.md).
Slugs gives a one-value domain no bit at all (:func:`slugs_bit_count`); our export gives it one
bit, forbidden to be set, and the readers of Slugs' files take it with or without that bit.
"""

from __future__ import annotations

import re

from mtdra.spec.gr1spec import Variable

SLUGS_RESERVED = frozenset(
    {"X", "F", "G", "U", "W", "FALSE", "TRUE", "next", "LEASTSIGNIFICANTBITOVERWRITES"})
# Words of our own DSL that cannot be a variable name.
DSL_RESERVED = frozenset(
    {"spec", "env", "sys", "assume", "guarantee", "forall", "exists", "G", "F", "X", "U",
     "define", "bool", "in", "if", "next", "true", "false"})
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_ELEMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[-?[0-9]+\])*)\Z")
_INDEX = re.compile(r"\[(-?[0-9]+)\]")
_BIT0 = re.compile(r"0\.(-?[0-9]+)\.(-?[0-9]+)\Z")


def to_slugs(name: str) -> str:
    """Our scalar name (``a[2][3]``) as a Slugs identifier (``a.2.3``)."""
    match = _ELEMENT.match(name)
    if match is None:
        raise ValueError(f"not a scalar variable name: {name!r}")
    base, indices = match.group(1), _INDEX.findall(match.group(2))
    if not indices and base in SLUGS_RESERVED:
        return base + "."
    return ".".join([base, *(i.replace("-", "m") for i in indices)])


def from_slugs(identifier: str) -> str | None:
    """The inverse of :func:`to_slugs`; None if ``identifier`` is not one of its results."""
    base, *rest = identifier.split(".")
    if not _NAME.match(base) or base in DSL_RESERVED:
        return None
    if rest == [""]:
        return base if base in SLUGS_RESERVED else None
    indices: list[str] = []
    for part in rest:
        digits = part[1:] if part.startswith("m") else part
        if not digits.isdigit() or (digits != "0" and digits.startswith("0")):
            return None
        indices.append(f"[-{digits}]" if part.startswith("m") else f"[{digits}]")
    return base + "".join(indices)


def bit_names(variable: Variable) -> list[str]:
    """The Slugs bit names of an integer variable, least significant first (``variable.bits``
    of them, at least one)."""
    base = to_slugs(variable.name)
    return [f"{base}@0.{variable.lo}.{variable.hi}" if k == 0 else f"{base}@{k}"
            for k in range(variable.bits)]


def slugs_bit_count(lo: int, hi: int) -> int:
    """The bits Slugs' ``compiler.py`` gives an integer ``lo...hi``: ceil(log2(hi - lo + 1)),
    so 0 for one value and 1 for two (``variable.bits`` is at least 1)."""
    return (hi - lo).bit_length()


def parse_bit(identifier: str) -> tuple[str, int, tuple[int, int] | None] | None:
    """Split a bit name into (Slugs base name, bit index, (lo, hi) for bit 0); None if it is
    not a bit name."""
    if "@" not in identifier:
        return None
    base, _, tail = identifier.partition("@")
    found = _BIT0.match(tail)
    if found is not None:
        return base, 0, (int(found.group(1)), int(found.group(2)))
    if tail.isdigit() and tail != "0":
        return base, int(tail), None
    return None
