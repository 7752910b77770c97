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
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = str(Path(__file__).resolve().parent.parent)
if ROOT not in sys.path:
    sys.path.append(ROOT)
TESTS = str(Path(__file__).resolve().parent)
if TESTS not in sys.path:
    sys.path.insert(0, TESTS)
