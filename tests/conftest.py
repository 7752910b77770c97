"""Shared test setup.

The benchmark (``bench/``) is a tool of the repository and is not installed with mtdra; its
tests import it from the checkout. The checkout goes at the end of the path, so that ``mtdra``
itself still comes from the installed package (with ``mtdra.verify`` and ``mtdra.exporters``
mapped from their folders).

The tests sit in one folder per layer (``spec/``, ``symbolic/``, ``gr1/``, ``scenario/``,
``hybrid/``, ``verify/``, ``exporters/``, ``cli/``), without ``__init__.py``: every test module has
a name of its own. The random generators shared by several layers (``gen``, ``spec_gen``,
``scenario_gen``, ``run_gen``) and the golden files (``golden/``) stay here, at the top of
``tests/``, which goes first on the path so that ``from gen import ...`` works from any folder.

Hypothesis runs under one of two profiles, chosen by ``$HYPOTHESIS_PROFILE``:

- ``dev`` (the default of a plain ``pytest``): a tenth of the examples, no deadline;
- ``ci`` (what ``make test`` runs): the full counts, 100 examples by default.

A test that needs another count than the profile's asks for it with ``profiles.examples(N)``,
N being its count under ``ci``, so that it still scales with the profile.

Tests that take more than about five seconds even under ``dev`` (whole runs of the demo, the
paper's example solved several ways, the wheel's build) are marked ``slow``; the random tests
are left to the profile. For a fast run while working::

    pytest -m "not slow"            # dev profile, slow tests left out
    HYPOTHESIS_PROFILE=ci pytest    # everything, full counts, as make test

No test writes into the user's cache: ``$XDG_CACHE_HOME`` points at a temporary folder for the
session (and so for every process a test starts), and is put back at the end.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = str(Path(__file__).resolve().parent.parent)
if ROOT not in sys.path:
    sys.path.append(ROOT)
TESTS = str(Path(__file__).resolve().parent)
if TESTS not in sys.path:
    sys.path.insert(0, TESTS)

settings.register_profile("ci", max_examples=100)
settings.register_profile("dev", max_examples=10, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))

_SAVED_CACHE_HOME: str | None = None
_CACHE_HOME: str | None = None


def pytest_configure(config: pytest.Config) -> None:
    """``$XDG_CACHE_HOME`` goes to a fresh temporary folder before any test is collected."""
    global _SAVED_CACHE_HOME, _CACHE_HOME
    _SAVED_CACHE_HOME = os.environ.get("XDG_CACHE_HOME")
    _CACHE_HOME = tempfile.mkdtemp(prefix="mtdra-tests-cache-")
    os.environ["XDG_CACHE_HOME"] = _CACHE_HOME


def pytest_unconfigure(config: pytest.Config) -> None:
    """The user's ``$XDG_CACHE_HOME`` comes back; the temporary one is removed."""
    if _SAVED_CACHE_HOME is None:
        os.environ.pop("XDG_CACHE_HOME", None)
    else:
        os.environ["XDG_CACHE_HOME"] = _SAVED_CACHE_HOME
    if _CACHE_HOME is not None:
        shutil.rmtree(_CACHE_HOME, ignore_errors=True)
