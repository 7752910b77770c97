"""Shared test setup.

The benchmark (``bench/``) is a tool of the repository and is not installed with mtdra; its
tests import it from the checkout. The checkout goes at the end of the path, so that ``mtdra``
itself still comes from the installed package (with ``mtdra.verify`` and ``mtdra.exporters``
mapped from their folders).
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = str(Path(__file__).resolve().parent.parent)
if ROOT not in sys.path:
    sys.path.append(ROOT)
