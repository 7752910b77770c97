"""Check a strategy (strategy.json) against a spec, for every possible environment.

The product of the strategy with an arbitrary environment is explored explicitly. From a
strategy state the environment may make any *legal* move: a valuation ``x'`` of its variables,
within their domains, satisfying every environment safety part on (state, x'). The checks, in
the order they are reported:

1. initial states: each satisfies the environment and the system init parts, and together they
   meet the strategy's recorded init mode (FORALL_EXISTS: every env valuation allowed by the
   env init is the env part of some initial state; FORALL_FORALL: every joint valuation allowed
   by both init parts is an initial state; EXISTS_FORALL: additionally all initial states agree
   on the system's values; EXISTS_EXISTS: there is an initial state). Under the FORALL modes
   and EXISTS_FORALL an unsatisfiable env init allows no initial states at all.
2. by breadth-first search from the initial states, so that the trace reported is a shortest
   one: every legal environment move has a transition (else a *dead end*), and its target
   satisfies every system safety part on (state, target); under Moore, all transitions for
   legal moves out of one state agree on the system's values. A state with no legal
   environment move ends the play (the environment broke its assumptions; the system wins).
3. liveness: no infinite play of the product meets every environment liveness part infinitely
   often yet some system liveness part only finitely often.

Memory values are not trusted; they only tell states apart. Transitions for illegal
environment moves and unreachable states are ignored: no play uses them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from operator import itemgetter

from mtdra.errors import InputError
from mtdra.formats.strategy_file import StrategyFile, StrategyState, read_strategy
from mtdra.formats.values import Value
from mtdra.spec.ast import BoolConst, Expr, Next, Side
from mtdra.spec.gr1spec import GR1Part, GR1Spec, InitMode, Kind, Semantics
from mtdra.verify.evaluate import (
    EvaluationError,
    Valuation,
    compile_formula,
    holds,
    names_read,
)
from mtdra.verify.graph import shortest_path, strongly_connected_components
from mtdra.verify.moves import MoveSearch
from mtdra.verify.report import CheckResult, Counterexample, Pairs, TraceStep, ViolationKind
from mtdra.verify.valuations import (
    format_valuation,
    part_label,
    satisfying_moves,
)

EXPLICIT_LIMIT = 10_000_000
"""Product states the explicit check explores at most, by default (``--max-states``)."""

Progress = Callable[[int, int, int], None]
"""Called now and then during the search with (states, transitions, depth) so far."""


def check_strategy(data: object, spec: GR1Spec, max_states: int = EXPLICIT_LIMIT,
                   progress: Progress | None = None) -> CheckResult:
    """Verify the strategy ``data`` (parsed strategy.json) against ``spec``.

    Raises InputError (with the JSON key path) if ``data`` is malformed or disagrees with
    ``spec`` on the variables or goals, or if the product has more than ``max_states``
    states; returns a CheckResult otherwise, verified or with a counterexample.
    """
    strategy = read_strategy(data, spec)
    return check_strategy_file(strategy, spec, max_states, progress)


def check_strategy_file(strategy: StrategyFile, spec: GR1Spec,
                        max_states: int = EXPLICIT_LIMIT,
                        progress: Progress | None = None) -> CheckResult:
    """Verify an already-read strategy against ``spec`` (see ``check_strategy``)."""
    if len(strategy.states) > max_states:
        raise _too_large(len(strategy.states), max_states)
    product = _Product(spec, strategy)
    exploration = _Exploration(depth={}, parent={}, edges=[])
    violation = _check_initial(product)
    if violation is None:
        exploration, violation = _explore(product, progress)
    if violation is None:
        violation = _check_liveness(product, exploration)
    return CheckResult(
        counterexample=violation,
        states=len(exploration.depth),
        transitions=len(exploration.edges),
        semantics=strategy.semantics.value,
        init=strategy.init.value,
    )


@dataclass
class _Edge:
    source: int
    target: int
    env_live: int
    """Bit i set: environment liveness part i holds on this transition."""
    sys_live: int
    """Bit j set: system liveness part j holds on this transition."""


@dataclass
class _Exploration:
    depth: dict[int, int]
    parent: dict[int, int | None]
    edges: list[_Edge]


class _Product:
    """The spec's parts and the strategy, prepared for the checks."""

    def __init__(self, spec: GR1Spec, strategy: StrategyFile) -> None:
        self.spec = spec
        self.strategy = strategy
        self.env_names = [v.name for v in spec.env_vars]
        self.names = [v.name for v in spec.variables]
        self.env_init = spec.parts_of(Side.ASSUME, Kind.INIT)
        self.sys_init = spec.parts_of(Side.GUARANTEE, Kind.INIT)
        self.env_safety = spec.parts_of(Side.ASSUME, Kind.SAFETY)
        self.sys_safety = spec.parts_of(Side.GUARANTEE, Kind.SAFETY)
        true = GR1Part(Side.ASSUME, Kind.LIVENESS, "true", BoolConst(True))
        self.env_live = spec.parts_of(Side.ASSUME, Kind.LIVENESS) or (true,)
        self.sys_live = spec.parts_of(Side.GUARANTEE, Kind.LIVENESS)
        # Compiled once: formulas can be large, and hashing one for a cache costs its size.
        self.env_moves = MoveSearch(spec.env_vars, [p.formula for p in self.env_safety])
        self.sys_rule = [_Remembered(p.formula) for p in self.sys_safety]
        self.env_goals = [_Remembered(p.formula) for p in self.env_live]
        self.sys_goals = [_Remembered(p.formula) for p in self.sys_live]

    def label(self, part: GR1Part) -> str:
        return part_label(self.spec, part)

    def env_part(self, values: Valuation) -> dict[str, Value]:
        return {n: values[n] for n in self.env_names}

    def sys_part(self, values: Valuation) -> tuple[Value, ...]:
        return tuple(values[v.name] for v in self.spec.sys_vars)

    def step(self, state: StrategyState) -> TraceStep:
        return TraceStep(state.id, state.memory, tuple((n, state.values[n]) for n in self.names))

    def trace(self, exploration: _Exploration, state_id: int) -> tuple[TraceStep, ...]:
        """The BFS-tree path from an initial state to ``state_id``."""
        path = [state_id]
        previous = exploration.parent[state_id]
        while previous is not None:
            path.append(previous)
            previous = exploration.parent[previous]
        return tuple(self.step(self.strategy.states[s]) for s in reversed(path))

    def env_init_holds(self, env: Valuation) -> GR1Part | None:
        """The first env init part ``env`` violates, None if all hold."""
        return next((p for p in self.env_init if not holds(p.formula, env)), None)

    def sys_init_holds(self, values: Valuation) -> GR1Part | None:
        return next((p for p in self.sys_init if not holds(p.formula, values)), None)

    def legal_moves(self, values: Valuation) -> list[dict[str, Value]]:
        """Every env next valuation allowed by the env safety parts from ``values``."""
        return self.env_moves.moves(values)

    def violated_safety(self, now: Valuation, then: Valuation) -> GR1Part | None:
        """The first system safety part the transition (now, then) breaks, None if none."""
        for part, check in zip(self.sys_safety, self.sys_rule, strict=True):
            if not _truth(check(now, then)):
                return part
        return None


class _Remembered:
    """A formula's exact evaluator, with each value remembered under the current and next
    values of the names the formula reads: a core formula's value depends on nothing else, and
    transitions of a product repeat those few values far more often than whole valuations."""

    def __init__(self, formula: Expr) -> None:
        self.exact = compile_formula(formula)
        now, then = names_read(formula)
        self.now = _reader(now)
        self.then = _reader(then)
        self.values: dict[tuple[object, object], Value] = {}

    def __call__(self, now: Valuation, then: Valuation) -> Value:
        try:
            key = (self.now(now), self.then(then))
        except KeyError:
            return self.exact(now, then)  # raises the evaluator's own error for the name
        value = self.values.get(key)
        if value is None:
            value = self.values[key] = self.exact(now, then)
        return value


def _reader(names: frozenset[str]) -> Callable[[Valuation], object]:
    """A function from a valuation to its values of ``names`` (a fixed order), as a key."""
    if not names:
        return lambda values: ()
    return itemgetter(*sorted(names))


def _pairs(valuation: Valuation, names: Sequence[str]) -> Pairs:
    return tuple((n, valuation[n]) for n in names)


def _check_initial(product: _Product) -> Counterexample | None:
    strategy = product.strategy
    initial = [strategy.states[i] for i in strategy.initial]
    for state in initial:
        for failed, what in (
            (product.env_init_holds(product.env_part(state.values)), "environment"),
            (product.sys_init_holds(state.values), "system"),
        ):
            if failed is not None:
                label = product.label(failed)
                return Counterexample(
                    ViolationKind.INIT, label, 0,
                    f"initial state {state.id} violates {label} ({what} init)",
                    (product.step(state),),
                )
    # Init parts read current values; as Next(...) they can be searched like next values.
    env_allowed = satisfying_moves(
        product.spec.env_vars, [Next(p.formula) for p in product.env_init], {}
    )
    mode = strategy.init

    def uncovered(message: str, env: Valuation | None) -> Counterexample:
        inputs = None if env is None else _pairs(env, product.env_names)
        return Counterexample(ViolationKind.INIT, None, 0, message, (), (), inputs)

    if env_allowed and not initial:
        return uncovered(
            f"no initial states, though the environment init is satisfiable ({mode.value})",
            env_allowed[0],
        )
    if mode is InitMode.EXISTS_EXISTS and not initial:
        return uncovered("no initial states (exists-exists needs one)", None)
    if mode in (InitMode.FORALL_EXISTS, InitMode.EXISTS_FORALL):
        covered = {tuple(s.values[n] for n in product.env_names) for s in initial}
        for env in env_allowed:
            if tuple(env[n] for n in product.env_names) not in covered:
                return uncovered(
                    f"the initial environment valuation {format_valuation(env)} has no "
                    f"initial state ({mode.value})",
                    env,
                )
    if mode is InitMode.EXISTS_FORALL:
        answers = {product.sys_part(s.values) for s in initial}
        if len(answers) > 1:
            first, *rest = initial
            other = next(s for s in rest if product.sys_part(s.values) != product.sys_part(
                first.values))
            return Counterexample(
                ViolationKind.INIT, None, 0,
                f"initial states {first.id} and {other.id} differ in the system's values, "
                "but exists-forall needs one system valuation for every environment start",
                (product.step(first),),
            )
    if mode is InitMode.FORALL_FORALL:
        present = {tuple(s.values[n] for n in product.names) for s in initial}
        sys_init = [Next(p.formula) for p in product.sys_init]
        for env in env_allowed:
            for joint in satisfying_moves(product.spec.sys_vars, sys_init, {}, fixed=env):
                if tuple(joint[n] for n in product.names) not in present:
                    return uncovered(
                        f"the joint initial valuation {format_valuation(joint, product.names)} "
                        "satisfies both init parts but is no initial state (forall-forall)",
                        env,
                    )
    return None


def _too_large(states: int, limit: int) -> InputError:
    # The product's states are the strategy's reachable states: at most those it lists.
    return InputError(
        f"the strategy lists {states} states, more than the explicit check's limit of "
        f"{limit}: check it with --symbolic, or raise the limit with --max-states")


PROGRESS_EVERY = 100_000
"""States between two progress reports."""


def _explore(product: _Product, progress: Progress | None = None
             ) -> tuple[_Exploration, Counterexample | None]:
    """Breadth-first search of the product; the first violation found has a shortest trace."""
    strategy = product.strategy
    exploration = _Exploration(depth={}, parent={}, edges=[])
    queue: list[int] = []
    for state_id in strategy.initial:
        exploration.depth[state_id] = 0
        exploration.parent[state_id] = None
        queue.append(state_id)
    head = 0
    while head < len(queue):
        source = strategy.states[queue[head]]
        head += 1
        depth = exploration.depth[source.id]
        answers: dict[tuple[Value, ...], dict[str, Value]] = {}
        for env in product.legal_moves(source.values):
            inputs = tuple(env[n] for n in product.env_names)
            transition = strategy.transitions.get((source.id, inputs))
            if transition is None:
                return exploration, Counterexample(
                    ViolationKind.DEAD_END, None, depth + 1,
                    f"dead end at step {depth + 1}: state {source.id} has no transition for "
                    f"the legal environment move {format_valuation(env) or '(no inputs)'}",
                    product.trace(exploration, source.id),
                    inputs=_pairs(env, product.env_names),
                )
            target = strategy.states[transition.target]
            part = product.violated_safety(source.values, target.values)
            if part is not None:
                label = product.label(part)
                return exploration, Counterexample(
                    ViolationKind.SAFETY, label, depth + 1,
                    f"{label} violated at step {depth + 1} "
                    f"(transitions[{transition.index}], state {source.id} -> {target.id})",
                    (*product.trace(exploration, source.id), product.step(target)),
                )
            answers.setdefault(product.sys_part(target.values), env)
            exploration.edges.append(_Edge(
                source.id, target.id,
                _mask(product.env_goals, source.values, target.values),
                _mask(product.sys_goals, source.values, target.values),
            ))
            if target.id not in exploration.depth:
                exploration.depth[target.id] = depth + 1
                exploration.parent[target.id] = source.id
                queue.append(target.id)
                if progress is not None and len(queue) % PROGRESS_EVERY == 0:
                    progress(len(queue), len(exploration.edges), depth + 1)
        if strategy.semantics is Semantics.MOORE and len(answers) > 1:
            first, second = list(answers.values())[:2]
            return exploration, Counterexample(
                ViolationKind.MOORE, None, depth + 1,
                f"at step {depth + 1} the system's next values depend on the environment's "
                f"(moore): state {source.id} answers {format_valuation(first)} and "
                f"{format_valuation(second)} differently",
                product.trace(exploration, source.id),
            )
    return exploration, None


def _mask(parts: Sequence[_Remembered], now: Valuation, then: Valuation) -> int:
    return sum(1 << k for k, part in enumerate(parts) if _truth(part(now, then)))


def _truth(value: Value) -> bool:
    if type(value) is not bool:
        raise EvaluationError(f"a formula evaluated to the integer {value}")
    return value


def _check_liveness(product: _Product, exploration: _Exploration) -> Counterexample | None:
    """Find a play meeting every assumption infinitely often but some goal finitely often.

    Why this is exact: an infinite play's transitions taken infinitely often form a strongly
    connected set of edges, all inside one SCC of any subgraph that contains them. A play
    violates goal j (while meeting every assumption) iff from some point on it avoids the
    edges satisfying Js_j and takes edges satisfying each Je_i infinitely often. So remove the
    Js_j edges; if an SCC of what remains has an internal edge satisfying Je_i for every i,
    a closed walk through the SCC that passes one such edge for each i is a violating cycle
    (the SCC is strongly connected, so such a walk exists); conversely a violating play's
    recurring edges lie in one such SCC. Note that the SCCs of the *whole* graph would not do:
    an SCC may contain Js_j edges and still a cycle avoiding them.
    """
    everyone = (1 << len(product.env_live)) - 1
    nodes = sorted(exploration.depth)
    for j, goal in enumerate(product.sys_live):
        edges = [e for e in exploration.edges if not e.sys_live >> j & 1]
        successors: dict[int, list[int]] = {}
        for e in edges:
            successors.setdefault(e.source, []).append(e.target)
        components = strongly_connected_components(nodes, successors)
        member = {node: c for c, component in enumerate(components) for node in component}
        internal: list[list[_Edge]] = [[] for _ in components]
        for e in edges:
            if member[e.source] == member[e.target]:
                internal[member[e.source]].append(e)
        for component, inside in zip(components, internal, strict=True):
            met = 0
            for e in inside:
                met |= e.env_live
            if inside and met == everyone:
                return _lasso(product, exploration, component, inside, goal)
    return None


def _lasso(
    product: _Product,
    exploration: _Exploration,
    component: frozenset[int],
    inside: list[_Edge],
    goal: GR1Part,
) -> Counterexample:
    entry = min(component, key=lambda s: (exploration.depth[s], s))
    stem = product.trace(exploration, entry)
    within: dict[int, list[int]] = {}
    for e in inside:
        within.setdefault(e.source, []).append(e.target)
    walk = [entry]
    for i in range(len(product.env_live)):
        edge = next(e for e in inside if e.env_live >> i & 1)
        walk.extend(_path(walk[-1], edge.source, within)[1:])
        walk.append(edge.target)
    walk.extend(_path(walk[-1], entry, within)[1:])
    states = product.strategy.states
    cycle = tuple(product.step(states[s]) for s in walk[1:])
    label = product.label(goal)
    return Counterexample(
        ViolationKind.LIVENESS, label, None,
        f"liveness: {label} is never met on a cycle that meets every assumption "
        f"(the cycle starts at step {len(stem) - 1})",
        stem, cycle,
    )


def _path(start: int, goal: int, successors: Mapping[int, Sequence[int]]) -> list[int]:
    path = shortest_path([start], successors, lambda node: node == goal)
    assert path is not None, "the nodes lie in one strongly connected component"
    return path
