"""A brute-force, explicit-state GR(1) solver: the oracle the symbolic solver is tested against.

It enumerates every valuation, builds every legal move, and computes the winning region with
set fixpoints on Python frozensets. It is meant to be obviously correct, not fast: it is for
small games.

The game is the Slugs standard (see docs/semantics.md). A state ``s`` is a valuation of
every variable within its domain. From ``s`` the environment picks a next valuation ``x'`` of
its variables with ``ρe(s, x')`` (the conjunction of the env safety parts); the system picks
``y'`` with ``ρs(s, x', y')``. Liveness parts are predicates of the transition ``(s, s')``.

* Mealy: the system sees ``x'`` first: ``cpre(T) = ∀x'. ρe → ∃y'. ρs ∧ T``.
* Moore: the system commits to ``y'`` first: ``cpre(T) = ∃y'. ∀x'. ρe → (ρs ∧ T)``. This module
  computes that formula as it stands, also when ``ρs`` reads ``x'`` (the spec checker or the
  solver may reject such a spec; the formula is still well defined).
* No legal ``x'``: the system wins (the formulas above are then vacuously true).
* Winning region (Bloem et al. 2012, with liveness read on transitions as in Slugs):
  ``W = νZ. ∧_j μY. ∨_i νX. cpre((Js_j ∧ Z') ∨ Y' ∨ (¬Je_i ∧ X'))``; no system liveness means
  one goal ``true``, no environment liveness one assumption ``true``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from mtdra.errors import SpecError
from mtdra.formats.values import Value
from mtdra.spec.ast import BoolConst, Expr
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics
from mtdra.verify.evaluate import Valuation, compile_formula, holds, names_read
from mtdra.verify.valuations import all_valuations

_TRUE = BoolConst(True)

Answers = Mapping[int, tuple[int, int]]
"""System answers to one env move: sys valuation index → (env-liveness mask, sys-liveness mask);
bit ``i`` of a mask is set when liveness part ``i`` holds on the transition."""


@dataclass(frozen=True)
class ExplicitGame:
    """The explicit game graph of a spec.

    State ``s`` is the pair (env valuation ``s // len(sys_valuations)``, sys valuation
    ``s % len(sys_valuations)``). ``moves[s]`` lists, for every legal env next valuation
    (by index), the legal system answers with the liveness parts each transition satisfies.
    """

    spec: GR1Spec
    env_valuations: tuple[dict[str, Value], ...]
    sys_valuations: tuple[dict[str, Value], ...]
    moves: tuple[tuple[tuple[int, Answers], ...], ...]
    assumptions: int
    goals: int

    @property
    def state_count(self) -> int:
        return len(self.env_valuations) * len(self.sys_valuations)

    def state(self, env_index: int, sys_index: int) -> int:
        return env_index * len(self.sys_valuations) + sys_index

    def valuation(self, state: int) -> dict[str, Value]:
        env_index, sys_index = divmod(state, len(self.sys_valuations))
        return {**self.env_valuations[env_index], **self.sys_valuations[sys_index]}

    def index_of(self, valuation: Valuation) -> int:
        """The state holding ``valuation`` (every variable must be given, within its domain)."""
        env = {v.name: valuation[v.name] for v in self.spec.env_vars}
        sys = {v.name: valuation[v.name] for v in self.spec.sys_vars}
        return self.state(self.env_valuations.index(env), self.sys_valuations.index(sys))


def build_game(spec: GR1Spec) -> ExplicitGame:
    """Enumerate the states and legal moves of ``spec``; SpecError if a part breaks the rules
    of its section (env init reads only current env values, sys init only current values, env
    safety no next system values)."""
    env_names = frozenset(v.name for v in spec.env_vars)
    _require_reads(spec.env_init, env_names, frozenset(), "environment init")
    _require_reads(spec.sys_init, None, frozenset(), "system init")
    _require_reads(spec.env_safety, None, env_names, "environment safety")
    env_valuations = all_valuations(spec.env_vars)
    sys_valuations = all_valuations(spec.sys_vars)
    env_safety = [compile_formula(f) for f in spec.env_safety]
    sys_safety = [compile_formula(f) for f in spec.sys_safety]
    env_live = [compile_formula(f) for f in spec.env_liveness or (_TRUE,)]
    sys_live = [compile_formula(f) for f in spec.sys_liveness or (_TRUE,)]

    def mask(parts: Sequence[Callable[[Valuation, Valuation], Value]],
             now: Valuation, then: Valuation) -> int:
        return sum(1 << k for k, part in enumerate(parts) if _is_true(part(now, then)))

    moves: list[tuple[tuple[int, Answers], ...]] = []
    for env_now in env_valuations:
        for sys_now in sys_valuations:
            now = {**env_now, **sys_now}
            per_state: list[tuple[int, Answers]] = []
            for env_index, env_then in enumerate(env_valuations):
                if not all(_is_true(f(now, env_then)) for f in env_safety):
                    continue
                answers: dict[int, tuple[int, int]] = {}
                for sys_index, sys_then in enumerate(sys_valuations):
                    then = {**env_then, **sys_then}
                    if all(_is_true(f(now, then)) for f in sys_safety):
                        answers[sys_index] = (
                            mask(env_live, now, then), mask(sys_live, now, then)
                        )
                per_state.append((env_index, answers))
            moves.append(tuple(per_state))
    return ExplicitGame(
        spec=spec,
        env_valuations=env_valuations,
        sys_valuations=sys_valuations,
        moves=tuple(moves),
        assumptions=len(env_live),
        goals=len(sys_live),
    )


Target = Callable[[int, int, int], bool]
"""A set of transitions: ``target(next_state, env_liveness_mask, sys_liveness_mask)``."""


def cpre(game: ExplicitGame, semantics: Semantics, target: Target) -> frozenset[int]:
    """The states from which the system can force the next transition into ``target``."""
    sys_count = len(game.sys_valuations)
    result: set[int] = set()
    for s in range(game.state_count):
        moves = game.moves[s]
        match semantics:
            case Semantics.MEALY:
                # Every legal env move has some legal answer in the target.
                wins = all(
                    any(
                        target(game.state(x, y), je, js)
                        for y, (je, js) in answers.items()
                    )
                    for x, answers in moves
                )
            case Semantics.MOORE:
                # One system answer, chosen first, is legal and in the target for every
                # legal env move.
                wins = any(
                    all(
                        y in answers and target(game.state(x, y), *answers[y])
                        for x, answers in moves
                    )
                    for y in range(sys_count)
                )
        if wins:
            result.add(s)
    return frozenset(result)


def winning_region(game: ExplicitGame, semantics: Semantics) -> frozenset[int]:
    """``νZ. ∧_j μY. ∨_i νX. cpre((Js_j ∧ Z') ∨ Y' ∨ (¬Je_i ∧ X'))``, iterated naively."""
    everything = frozenset(range(game.state_count))
    z = everything
    while True:
        z_next = everything
        for j in range(game.goals):
            y: frozenset[int] = frozenset()
            while True:
                y_next: frozenset[int] = frozenset()
                for i in range(game.assumptions):
                    x = everything
                    while True:
                        x_next = cpre(game, semantics, _step(j, i, z, y, x))
                        if x_next == x:
                            break
                        x = x_next
                    y_next = y_next | x
                if y_next == y:
                    break
                y = y_next
            z_next = z_next & y
        if z_next == z:
            return z
        z = z_next


def _step(j: int, i: int, z: frozenset[int], y: frozenset[int], x: frozenset[int]) -> Target:
    def target(state: int, je: int, js: int) -> bool:
        reaches_goal = bool(js >> j & 1) and state in z
        waits = not (je >> i & 1) and state in x
        return reaches_goal or state in y or waits

    return target


@dataclass(frozen=True)
class ExplicitSolution:
    """The winning region of a spec's game under one semantics."""

    game: ExplicitGame
    semantics: Semantics
    winning: frozenset[int]

    def is_winning(self, valuation: Valuation) -> bool:
        return self.game.index_of(valuation) in self.winning

    def winning_valuations(self) -> tuple[dict[str, Value], ...]:
        return tuple(self.game.valuation(s) for s in sorted(self.winning))

    def realizable(self, init: InitMode = InitMode.FORALL_EXISTS) -> bool:
        """Whether the initial condition holds, with θe = env init and θs = sys init:

        FORALL_EXISTS ``∀x. θe → ∃y. θs ∧ W``; FORALL_FORALL every (x, y) with θe ∧ θs is in W
        and, unless θe is unsatisfiable, there is such an (x, y); EXISTS_FORALL
        ``∃y. ∀x. θe → (θs ∧ W)``; EXISTS_EXISTS ``∃x, y. θe ∧ θs ∧ W``.
        """
        game = self.game
        spec = game.spec
        env_ok = [
            x for x, env in enumerate(game.env_valuations)
            if all(holds(f, env) for f in spec.env_init)
        ]

        def sys_ok(x: int, y: int) -> bool:
            now = {**game.env_valuations[x], **game.sys_valuations[y]}
            return all(holds(f, now) for f in spec.sys_init)

        def good(x: int, y: int) -> bool:
            return sys_ok(x, y) and game.state(x, y) in self.winning

        ys = range(len(game.sys_valuations))
        match init:
            case InitMode.FORALL_EXISTS:
                return all(any(good(x, y) for y in ys) for x in env_ok)
            case InitMode.FORALL_FORALL:
                joint = [(x, y) for x in env_ok for y in ys if sys_ok(x, y)]
                if not env_ok:
                    return True
                return bool(joint) and all(game.state(x, y) in self.winning for x, y in joint)
            case InitMode.EXISTS_FORALL:
                return any(all(good(x, y) for x in env_ok) for y in ys)
            case InitMode.EXISTS_EXISTS:
                return any(good(x, y) for x in env_ok for y in ys)


def explicit_solve(spec: GR1Spec, semantics: Semantics = Semantics.MEALY) -> ExplicitSolution:
    """Build the explicit game of ``spec`` and its winning region under ``semantics``."""
    game = build_game(spec)
    return ExplicitSolution(game, semantics, winning_region(game, semantics))


def explicit_realizable(
    spec: GR1Spec,
    semantics: Semantics = Semantics.MEALY,
    init: InitMode = InitMode.FORALL_EXISTS,
) -> bool:
    """Whether ``spec`` is realizable under ``semantics`` and ``init`` (see ExplicitSolution)."""
    return explicit_solve(spec, semantics).realizable(init)


def _is_true(value: Value) -> bool:
    if type(value) is not bool:
        raise SpecError(f"a safety formula evaluated to the integer {value}")
    return value


def _require_reads(
    formulas: Sequence[Expr],
    current_allowed: frozenset[str] | None,
    next_allowed: frozenset[str] | None,
    section: str,
) -> None:
    """SpecError unless every formula reads only the allowed names (None: any name)."""
    for formula in formulas:
        current, following = names_read(formula)
        if current_allowed is not None and not current <= current_allowed:
            bad = ", ".join(sorted(current - current_allowed))
            raise SpecError(f"{section} reads {bad}, which it may not read")
        if next_allowed is not None and not following <= next_allowed:
            bad = ", ".join(f"{n}'" for n in sorted(following - next_allowed))
            raise SpecError(f"{section} reads the next value {bad}, which it may not read")
