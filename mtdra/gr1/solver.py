"""The GR(1) fixpoint of Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1)
Designs", Journal of Computer and System Sciences 78(3), 2012 (Sect. 4, Eq. (3) and Alg. 1).

The winning region of the system is

    W = νz. ∧_j μy. ∨_i νx. cpre((J_s^j ∧ z') ∨ y' ∨ (¬J_e^i ∧ x'))

where ``j`` ranges over the system goals J_s^j, ``i`` over the environment assumptions
J_e^i (both transition predicates; an empty list is the single goal ``true``), and ``cpre`` is
the controllable predecessor of the chosen semantics (``docs/semantics.md``):

* Mealy (default, as Slugs): ``cpre(T) = ∀x'. (ρe → ∃y'. (ρs ∧ T))``;
* Moore: ``cpre(T) = ∃y'. ∀x'. (ρe → (ρs ∧ T))``; ρs may then not read any x'.

Both make a state without a legal x' winning for the system, and a state where some legal x'
has no legal y' losing. As in the paper, the rings computed inside the final z are kept for
strategy extraction (the goals are taken one at a time, see ``_Fixpoint``): ``y[j][r]`` is
the r-th iterate of the μy fixpoint for goal j (states that
reach J_s^j within r+1 "phases"), and ``x[j][r][i]`` the νx fixpoint for assumption i computed
while building ``y[j][r]``; ``y[j][r] = ∨_i x[j][r][i]``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from mtdra.errors import SpecError
from mtdra.gr1.options import DEFAULT_OPTIONS, Reordering, SolverOptions
from mtdra.spec.ast import Expr, Name, Next, Side
from mtdra.spec.gr1spec import GR1Spec, InitMode, Kind, Semantics
from mtdra.symbolic import Node, SymbolicGame, and_exists, build_game, node_count


@dataclass(frozen=True)
class Statistics:
    """What one solve did: iteration counts, BDD sizes and wall-clock seconds per phase."""

    z_iterations: int
    y_iterations: int
    x_iterations: int
    nodes: dict[str, int] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Solution:
    """The result of :func:`solve`.

    ``winning`` is the system's winning region W when ``complete``; when the solver stopped
    early because the initial condition was already lost, it is an over-approximation of W,
    ``realizable`` is False and the rings are empty.
    """

    game: SymbolicGame
    semantics: Semantics
    init: InitMode
    realizable: bool
    complete: bool
    winning: Node
    y: tuple[tuple[Node, ...], ...]
    x: tuple[tuple[tuple[Node, ...], ...], ...]
    stats: Statistics


class Cpre:
    """The controllable predecessor of one game under one semantics.

    ``cpre(target)`` takes a predicate of the transition (s, s') — usually a primed state set,
    possibly conjoined with goals — and returns the states (within the domain) from which the
    system can force the next transition into it.

    ``cpre`` is done in two halves, ``cpre(T) = outer(inner(T))``, and the inner one
    distributes over ∨: ``inner(T ∨ U) = inner(T) ∨ inner(U)``. The fixpoint uses that to add
    each new ring of the μy iteration to the inner half of its target, instead of taking the
    whole, growing y' through it again (see ``_Fixpoint``). Under Mealy semantics the inner
    half is the system's answer ``∃y'. (ρs ∧ T)``; under Moore semantics, where the system
    commits first, it is ``T`` itself.
    """

    def __init__(self, game: SymbolicGame, semantics: Semantics) -> None:
        self.game = game
        self.semantics = semantics
        self.env_next = game.digits(game.env_vars, True)
        self.sys_next = game.digits(game.sys_vars, True)

    def inner(self, target: Node) -> Node:
        """Mealy: ``∃y'. (ρs ∧ T)``, the pairs (s, x') from which the system has a legal move
        into ``target``, one relational product. Moore: ``target``."""
        if self.semantics is Semantics.MEALY:
            return and_exists(self.game.manager, self.game.sys_trans, target, self.sys_next)
        return target

    def outer(self, answer: Node) -> Node:
        """The rest of ``cpre`` on a result of :meth:`inner`, within the domain. Mealy:
        ``∀x'. (ρe → answer) = ¬∃x'. (ρe ∧ ¬answer)``, one relational product. Moore:
        ``∃y'. ∀x'. (ρe → (ρs ∧ answer))``."""
        game, m = self.game, self.game.manager
        if self.semantics is Semantics.MEALY:
            return ~and_exists(m, game.env_trans, ~answer, self.env_next) & game.domain
        forced = m.forall(self.env_next, ~game.env_trans | (game.sys_trans & answer))
        return m.exist(self.sys_next, forced) & game.domain

    def __call__(self, target: Node) -> Node:
        return self.outer(self.inner(target))


def check_moore(spec: GR1Spec) -> None:
    """Raise ``SpecError`` if a system safety part reads an environment variable's next value
    (not allowed under Moore semantics, where the system moves first)."""
    env_names = {v.name for v in spec.env_vars}
    for part in spec.parts_of(Side.GUARANTEE, Kind.SAFETY):
        culprit = _env_next_read(part.formula, env_names, inside_next=False)
        if culprit is not None:
            raise SpecError(
                f"under Moore semantics the system cannot read the next value of {culprit!r}",
                part.span,
                filename=spec.filename,
                source=spec.source or None,
                hint="use --semantics mealy, or refer to the current value",
            )


def _env_next_read(expr: Expr, env_names: set[str], inside_next: bool) -> str | None:
    if isinstance(expr, Name):
        return expr.name if inside_next and expr.name in env_names else None
    if isinstance(expr, Next):
        return _env_next_read(expr.arg, env_names, True)
    for child in ("arg", "left", "right"):
        sub = getattr(expr, child, None)
        if sub is not None:
            found = _env_next_read(sub, env_names, inside_next)
            if found is not None:
                return found
    return None


def initial_condition_holds(game: SymbolicGame, mode: InitMode, winning: Node) -> bool:
    """Whether the initial condition holds for the set ``winning`` (see ``InitMode``).

    θe and θs include the domains. FORALL_FORALL also fails when θe is satisfiable but no joint
    valuation satisfies θe ∧ θs.
    """
    m = game.manager
    env, sys = game.digits(game.env_vars, False), game.digits(game.sys_vars, False)
    theta_e, theta_s = game.env_init, game.sys_init
    if mode is InitMode.FORALL_EXISTS:
        return bool(m.forall(env, ~theta_e | m.exist(sys, theta_s & winning)) == m.true)
    if mode is InitMode.FORALL_FORALL:
        joint = theta_e & theta_s
        if joint == m.false:
            return bool(theta_e == m.false)
        return bool((joint & ~winning) == m.false)
    if mode is InitMode.EXISTS_FORALL:
        sys_domain = game.table.domain(game.sys_vars)
        good = m.forall(env, ~theta_e | (theta_s & winning))
        return bool((sys_domain & good) != m.false)
    return bool((theta_e & theta_s & winning) != m.false)


def solve(
    spec: GR1Spec,
    options: SolverOptions = DEFAULT_OPTIONS,
    *,
    early_stop: bool = True,
    progress: Callable[[str], None] | None = None,
) -> Solution:
    """Solve the GR(1) game of ``spec`` as written, under ``options``' semantics and init mode,
    with its backend, variable order, reordering and warm start (``options.exclusive`` and the
    limits are the pipeline's, :func:`mtdra.gr1.pipeline.synthesize`).

    With ``early_stop`` the solver returns as soon as the initial condition fails for the
    current z, checked each time a goal shrinks it (z only shrinks, so it would fail for W
    too); such a Solution is not ``complete``.
    ``warm_start`` reuses the x fixpoints of each goal's previous computation (see
    ``_x_fixpoint``).
    ``progress``, if given, is called with a one-line report at each y iteration and after
    each z iteration (the caller throttles it).
    Raises ``SpecError`` (Moore with ρs reading x').
    """
    if options.semantics is Semantics.MOORE:
        check_moore(spec)
    started = time.perf_counter()
    game = build_game(spec, options.backend, options.reordering is not Reordering.NONE,
                      options.order)
    built = time.perf_counter()
    solution = solve_game(game, options, early_stop=early_stop, progress=progress)
    if options.reordering is Reordering.SOLVE:
        game.manager.configure(reordering=False)  # fixed for what is built from the solution
    stats = replace(solution.stats, seconds={"build": built - started, **solution.stats.seconds})
    return replace(solution, stats=stats)


def solve_game(
    game: SymbolicGame,
    options: SolverOptions = DEFAULT_OPTIONS,
    *,
    early_stop: bool = True,
    start: Node | None = None,
    progress: Callable[[str], None] | None = None,
) -> Solution:
    """The fixpoint of :func:`solve` on a game already built, under ``options``' semantics,
    init mode and warm start; the caller has checked the spec for Moore (``check_moore``) and
    keeps the manager's reordering as it wants it. ``stats.seconds`` has the solve alone.

    ``start``, if given, is where z starts instead of the domain. Any set of states that
    contains the winning region gives the same result: the iteration ``z ∧ step(z)`` only
    shrinks z, never below the greatest fixpoint of ``step``, and stops at a fixpoint, which
    lies inside the greatest. A game with the same variables and assumptions but a subset of
    the guarantees, or a superset of the assumptions, has a winning region that contains this
    game's, so its region is such a start (``mtdra.gr1.cores`` solves many games that way).
    """
    init = options.init
    began = time.perf_counter()
    solver = _Fixpoint(game, Cpre(game, options.semantics), options.warm_start, progress)
    stopped_early = False
    z = game.domain if start is None else start & game.domain
    goals = len(game.sys_goals)
    # The goals are taken in turn, each inside the z the goals before it left (see
    # _Fixpoint), until every goal in a row has left z as it was.
    unchanged, j = 0, 0
    while unchanged < goals:
        if j == 0:
            solver.z_iterations += 1
        y = solver.goal_step(j, z)
        if y != z:  # y lies inside z: this goal shrank it
            z, unchanged = y, 0
            if early_stop and not initial_condition_holds(game, init, z):
                stopped_early = True
                break
            if solver.repeats(z):
                break
        else:
            unchanged += 1
        if progress is not None and j == goals - 1:
            progress(f"z iteration {solver.z_iterations}: {node_count(z)} nodes, "
                     f"y {solver.y_iterations}, x {solver.x_iterations}, "
                     f"{time.perf_counter() - began:.1f}s")
        j = (j + 1) % goals
    realizable = not stopped_early and initial_condition_holds(game, init, z)
    finished = time.perf_counter()
    nodes = game.node_counts()
    nodes["winning"] = node_count(z)
    nodes["manager"] = len(game.manager)
    stats = Statistics(
        z_iterations=solver.z_iterations,
        y_iterations=solver.y_iterations,
        x_iterations=solver.x_iterations,
        nodes=nodes,
        seconds={"solve": finished - began},
    )
    rings, ring_x = ((), ()) if stopped_early else (solver.y, solver.x)
    return Solution(game, options.semantics, init, realizable, not stopped_early, z, rings,
                    ring_x, stats)


class _Fixpoint:
    """The nested fixpoint, one goal at a time: ``goal_step(j, z)`` computes the μy of goal j
    inside z, keeps its rings and x fixpoints, and returns it.

    The outer νz is iterated chaotically (Gauss-Seidel rather than Jacobi): the caller takes
    the goals in turn, each inside the z the goals before it left, ``z := z ∧ f_j(z)``, and
    stops once every goal in a row has left z as it was. The greatest fixpoint is the same.
    Every ``f_j(z) = μy. ∨_i νx. …`` is monotone in z, so a step from a z that contains the
    winning region W keeps it (``W ⊆ f_j(W) ⊆ f_j(z)``); at the stop ``z ⊆ f_j(z)`` for every
    j, so z lies inside W. Compared with passes that each start from the z of the pass
    before, this takes fewer rounds, on smaller sets, and the round that confirms the
    fixpoint stops at the goal that last shrank z: the goals after it were already computed
    inside the final z. At the stop each goal's last computation was inside the final z, so
    its rings are those of W, as strategy extraction needs. The z each goal sees only
    shrinks from one computation to its next, which keeps the warm start sound.
    """

    def __init__(self, game: SymbolicGame, cpre: Cpre, warm_start: bool,
                 progress: Callable[[str], None] | None = None) -> None:
        self.game = game
        self.cpre = cpre
        self.warm_start = warm_start
        self.progress = progress
        self.z_iterations = self.y_iterations = self.x_iterations = 0
        goals = len(game.sys_goals)
        # Per goal, from its last computation: the rings, their x fixpoints, and the y.
        self._rings: list[tuple[Node, ...]] = [()] * goals
        self._ring_x: list[tuple[tuple[Node, ...], ...]] = [()] * goals
        self._last_y: list[Node | None] = [None] * goals
        # The x fixpoints of the last computation of goal j, per (j, i), one per y iterate
        # (the confirming one included): the warm start of the next.
        self._previous: dict[tuple[int, int], list[Node]] = {}

    @property
    def y(self) -> tuple[tuple[Node, ...], ...]:
        return tuple(self._rings)

    @property
    def x(self) -> tuple[tuple[tuple[Node, ...], ...], ...]:
        return tuple(self._ring_x)

    def goal_step(self, j: int, z: Node) -> Node:
        """The μy of goal j inside ``z``: the states of z from which the system can force a
        visit to J_s^j that lands in z, or an assumption violated forever."""
        game, m = self.game, self.game.manager
        toward_goal = game.sys_goals[j] & game.table.prime(z)
        y = m.false
        rings: list[Node] = []
        ring_x: list[tuple[Node, ...]] = []
        current: dict[int, list[Node]] = {}
        # The target toward_goal ∨ y' is kept as its inner half (Cpre.inner), which grows by
        # each new ring alone.
        reach = self.cpre.inner(toward_goal)
        while True:
            self.y_iterations += 1
            if self.progress is not None:
                self.progress(f"z iteration {self.z_iterations}, goal {j + 1} of "
                              f"{len(game.sys_goals)}: y {self.y_iterations}, "
                              f"x {self.x_iterations}")
            new_y = m.false
            xs: list[Node] = []
            for i, env_goal in enumerate(game.env_goals):
                x = self._x_fixpoint(z, reach, env_goal, self._previous.get((j, i)), len(rings))
                current.setdefault(i, []).append(x)
                xs.append(x)
                new_y |= x
            if new_y == y:
                break
            rings.append(new_y)
            ring_x.append(tuple(xs))
            if new_y == z:
                # Every x fixpoint lies inside z, so y cannot grow past it: this is the least
                # fixpoint, without the round that would confirm it.
                y = new_y
                break
            reach |= self.cpre.inner(game.table.prime(new_y & ~y))
            y = new_y
        for i, found in current.items():
            self._previous[(j, i)] = found
        self._rings[j], self._ring_x[j], self._last_y[j] = tuple(rings), tuple(ring_x), y
        return y

    def repeats(self, new_z: Node) -> bool:
        """Whether computing every goal again inside ``new_z``, which a goal step has just
        returned, would give each the y ``new_z`` with the same rings and x fixpoints, so
        that the fixpoint is reached and they need not be computed.

        A sufficient condition, which costs about one goal step: (1) every goal's last y
        equals ``new_z``, so every ring and every x fixpoint lies inside it; (2) no legal move
        (ρe ∧ ρs) from a state of ``new_z`` that meets a goal ``J_s^j`` leaves ``new_z``. The
        step reads z only in ``J_s^j ∧ z'`` and in ``z ∧ ...``. Both cpre's read their target
        only on legal moves; by (1) and (2) the targets with z and with ``new_z`` agree on every
        legal move from ``new_z``, so by induction over the rings each iterate, intersected
        with ``new_z``, is the same set, and each x fixpoint found inside ``new_z`` is the
        greatest for both. On the grids and the paper's example this saves the round that
        would confirm the fixpoint, half of the solve."""
        game, m = self.game, self.game.manager
        if not all(y == new_z for y in self._last_y):
            return False
        outside = ~game.table.prime(new_z)
        for goal in game.sys_goals:
            # The states with a legal move that meets the goal and leaves new_z, in two
            # relational products as in the Mealy cpre (never new_z ∧ ¬new_z', which can be
            # large when current and next digits are interleaved).
            exits = and_exists(m, game.sys_trans, goal & outside, self.cpre.sys_next)
            exits = and_exists(m, game.env_trans, exits, self.cpre.env_next)
            if (exits & new_z) != m.false:
                return False
        return True

    def _x_fixpoint(
        self, z: Node, reach: Node, env_goal: Node, previous: list[Node] | None, r: int
    ) -> Node:
        """νx. z ∧ cpre(target ∨ (¬J_e^i ∧ x')), computed downwards from ``start``, with the
        target given as its inner half ``reach = Cpre.inner(target)`` (see ``_cpre``).

        Intersecting with z does not change W (every state of an x fixpoint at the final z is
        winning), and keeps the iterates decreasing. Warm start (Firman, Maoz, Ringert 2020):
        the iteration may start from any ``start`` that contains the greatest fixpoint. Here z
        only shrinks between two computations of one goal, hence (by monotonicity, induction
        on r) the r-th y iterate and the target only shrink, so the r-th x fixpoint of the
        goal's previous computation (or its last one, for r beyond it) contains the new one;
        we start from its intersection with z.
        """
        m = self.game.manager
        start = z
        if self.warm_start and previous:
            start = z & previous[min(r, len(previous) - 1)]
        if env_goal == m.true:
            # No assumption to violate: ¬J_e ∧ x' is false and the fixpoint is one step.
            self.x_iterations += 1
            return start & self._cpre(reach, m.false)
        x = start
        while True:
            self.x_iterations += 1
            new_x = start & self._cpre(reach, ~env_goal & self.game.table.prime(x))
            if new_x == x:
                return x
            x = new_x

    def _cpre(self, reach: Node, extra: Node) -> Node:
        """``cpre(target ∨ extra)``, where ``reach = Cpre.inner(target)``: only ``extra`` goes
        through the inner half."""
        if extra != self.game.manager.false:
            reach = reach | self.cpre.inner(extra)
        return self.cpre.outer(reach)
