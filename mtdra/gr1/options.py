"""How a GR(1) game is solved: one frozen options object for the solver and the pipeline.

Every way into the solver (``mtdra synth``, ``mtdra.api``, the scenario studies, the
benchmark) builds a :class:`SolverOptions` and passes it whole; command-line choices are taken
from the enums here, so a value the solver does not know cannot be offered.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum, StrEnum

from mtdra.errors import InputError
from mtdra.spec.gr1spec import InitMode, Semantics
from mtdra.symbolic import Backend, Order


class Reordering(StrEnum):
    """When the BDD library may reorder variables.

    NONE keeps the order of :class:`mtdra.symbolic.Order` for the whole run, so that runs are
    reproducible and the documented order holds; DYNAMIC lets CUDD sift variables when its
    tables grow (dd's default, which mtdra does not take)."""

    NONE = "none"
    DYNAMIC = "dynamic"


_CHOICES: tuple[tuple[str, type[Enum]], ...] = (
    ("semantics", Semantics), ("init", InitMode), ("backend", Backend), ("order", Order),
    ("reordering", Reordering))


@dataclass(frozen=True)
class SolverOptions:
    """What the solver is asked to do, independent of where it is asked.

    ``semantics`` and ``init`` define the game (``docs/semantics.md``); ``backend``,
    ``order`` and ``reordering`` how its BDDs are built; ``exclusive`` whether groups of
    mutually exclusive booleans are solved as one integer each (the pipeline's step; the game
    and its verdict are the same, see ``mtdra.gr1.exclusive``); ``warm_start`` whether the x
    fixpoints restart from the previous z iteration's (``mtdra.gr1.solver``). ``time_limit``
    (seconds) and ``memory_limit`` (MB) bound the run (``mtdra.resources.limits``); None is no
    limit.
    """

    semantics: Semantics = Semantics.MEALY
    init: InitMode = InitMode.FORALL_EXISTS
    backend: Backend = Backend.CUDD
    order: Order = Order.RELATED
    reordering: Reordering = Reordering.NONE
    exclusive: bool = True
    warm_start: bool = True
    time_limit: float | None = None
    memory_limit: int | None = None

    def __post_init__(self) -> None:
        # Names given as text (``SolverOptions(backend="autoref")``) become their enums, so
        # that an unknown name fails here, with the list of the known ones.
        for name, kind in _CHOICES:
            value = getattr(self, name)
            if not isinstance(value, kind):
                try:
                    chosen = kind(value)
                except ValueError:
                    known = ", ".join(str(member.value) for member in kind)
                    raise InputError(f"unknown {name} {value!r}",
                                     hint=f"choose one of: {known}") from None
                object.__setattr__(self, name, chosen)

    def describe(self) -> str:
        """One line naming the choices that shape the solve, as ``mtdra synth`` prints it."""
        reordering = " (reordering)" if self.reordering is Reordering.DYNAMIC else ""
        return (f"semantics: {self.semantics.value}, init: {self.init.value}, "
                f"backend: {self.backend}{reordering}, order: {self.order}")


DEFAULT_OPTIONS = SolverOptions()
"""The defaults of every option: the game Slugs solves, on CUDD, in the related order."""
