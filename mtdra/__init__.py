"""mtdra: reactive synthesis for adversarial motion planning.

GR(1) specifications (or grid scenarios that mtdra turns into them), a symbolic GR(1) solver,
explicit strategies and counterstrategies, an independent verifier, exporters to the field's
tools, and a hybrid controller that drives vehicles in continuous space.

The Python API (:mod:`mtdra.api`) is re-exported here: :func:`load`, :func:`load_scenario`,
:func:`solve`, :func:`synthesize`, :func:`counterstrategy`, :func:`verify_strategy` (not
``verify``: that is the verifier's package), :func:`export`, :func:`simulate`,
:func:`example_path` (the examples shipped with the package), the options of the solver
:class:`SolverOptions`, and the enums of the game :class:`Semantics` and :class:`InitMode`.

The API's names are loaded on first use: ``import mtdra.verify`` runs this file first, and the
verifier must not load the solver it checks, so this file imports neither.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from mtdra.api import (
        Simulation,
        SolverOptions,
        counterstrategy,
        example_path,
        export,
        load,
        load_scenario,
        simulate,
        solve,
        synthesize,
        verify_strategy,
    )
    from mtdra.errors import InputError, MtdraError, SpecError
    from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics

    __version__: str

_API = ("Simulation", "SolverOptions", "counterstrategy", "example_path", "export", "load",
        "load_scenario", "simulate", "solve", "synthesize", "verify_strategy")
_HOMES = {
    **dict.fromkeys(_API, "mtdra.api"),
    **dict.fromkeys(("InputError", "MtdraError", "SpecError"), "mtdra.errors"),
    **dict.fromkeys(("GR1Spec", "InitMode", "Semantics"), "mtdra.spec.gr1spec"),
}

__all__ = [
    "GR1Spec",
    "InitMode",
    "InputError",
    "MtdraError",
    "Semantics",
    "Simulation",
    "SolverOptions",
    "SpecError",
    "__version__",
    "counterstrategy",
    "example_path",
    "export",
    "load",
    "load_scenario",
    "simulate",
    "solve",
    "synthesize",
    "verify_strategy",
]


def _version() -> str:
    """The installed distribution's version (``pyproject.toml`` is its one source)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("mtdra")
    except PackageNotFoundError:  # a source tree that was never installed
        return "0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":  # importlib.metadata is slow to import; only --version needs it
        value: Any = _version()
        globals()[name] = value
        return value
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'mtdra' has no attribute {name!r}")
    value = getattr(import_module(home), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_HOMES, "__version__"})
