"""Example counts that follow the hypothesis profile (the profiles are in ``conftest.py``).

A ``max_examples`` set on a test overrides the profile, so a test that needs more or fewer
examples than the profile's default asks for them through :func:`examples`: it names the count
it runs under the ``ci`` profile, whose default is hypothesis's own (100), and gets that count
scaled in proportion to the default of the profile in use: a tenth under ``dev``.
"""

from __future__ import annotations

from hypothesis import settings

CI_EXAMPLES = 100
"""The default ``max_examples`` of the ``ci`` profile, the scale of the counts passed in."""

FLOOR = 5
"""However small the profile, a test runs this many examples (or its own count, if smaller)."""


def examples(n: int) -> int:
    """``n`` under the ``ci`` profile, never fewer; proportionally fewer under ``dev``."""
    return max(n * settings().max_examples // CI_EXAMPLES, min(n, FLOOR))
