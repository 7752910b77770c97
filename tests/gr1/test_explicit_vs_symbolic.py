"""The symbolic solver against the brute-force explicit one, on random small specs.

For every random spec, semantics and BDD backend: the verdicts agree for all four init modes,
the winning regions agree (when the symbolic solve ran to completion), and every synthesized
strategy passes the independent check of ``mtdra.verify.strategy_check``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any
from unittest.mock import patch

import pytest
from gen import gr1_specs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples

from mtdra.gr1 import Products, Solution, SolverOptions, solve, synthesize
from mtdra.gr1.solver import _Fixpoint
from mtdra.spec.ast import BoolConst
from mtdra.spec.gr1spec import GR1Spec, InitMode, Semantics
from mtdra.verify.evaluate import holds
from mtdra.verify.explicit_solver import explicit_solve
from mtdra.verify.report import ViolationKind
from mtdra.verify.strategy_check import check_strategy

BACKENDS = ("cudd", "autoref")


def _compare(spec: GR1Spec, semantics: Semantics, backend: str) -> None:
    oracle = explicit_solve(spec, semantics)
    for init in InitMode:
        expected = oracle.realizable(init)
        solution = solve(spec, SolverOptions(semantics=semantics, init=init, backend=backend))
        assert solution.realizable == expected, (init, spec)
        if solution.complete:
            table, true = solution.game.table, solution.game.manager.true
            symbolic = {
                s for s in range(oracle.game.state_count)
                if table.restrict(solution.winning, oracle.game.valuation(s)) == true
            }
            assert symbolic == oracle.winning, (init, spec)
        strategy = synthesize(spec, SolverOptions(semantics=semantics, init=init, backend=backend),
                              Products(strategy=True)).explicit()
        assert (strategy is not None) == expected, (init, spec)
        if strategy is not None:
            result = check_strategy(json.loads(strategy.to_json()), spec)
            assert result.ok, (init, result.report(), spec)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
@settings(max_examples=examples(600), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_solvers_agree(data: st.DataObject, semantics: Semantics, backend: str) -> None:
    spec = data.draw(gr1_specs(moore=semantics is Semantics.MOORE), label="spec")
    _compare(spec, semantics, backend)


def _states(solution: Solution, node: Any) -> frozenset[tuple[tuple[str, bool], ...]]:
    """The assignments of the current digits in ``node``, to compare BDDs of two managers."""
    game = solution.game
    care = game.digits(game.spec.variables, False)
    return frozenset(tuple(sorted(bits.items()))
                     for bits in game.manager.pick_iter(node, care_vars=care))


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
@settings(max_examples=examples(300), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_skipping_the_repeated_z_iteration_changes_nothing(
    data: st.DataObject, semantics: Semantics
) -> None:
    spec = data.draw(gr1_specs(moore=semantics is Semantics.MOORE), label="spec")
    fast = solve(spec, SolverOptions(semantics=semantics), early_stop=False)
    with patch.object(_Fixpoint, "repeats", lambda self, new_z: False):
        full = solve(spec, SolverOptions(semantics=semantics), early_stop=False)
    assert fast.stats.z_iterations in (full.stats.z_iterations, full.stats.z_iterations - 1)
    assert _states(fast, fast.winning) == _states(full, full.winning)
    assert [[_states(fast, r) for r in rings] for rings in fast.y] == \
        [[_states(full, r) for r in rings] for rings in full.y]
    assert [[[_states(fast, x) for x in xs] for xs in ring] for ring in fast.x] == \
        [[[_states(full, x) for x in xs] for xs in ring] for ring in full.x]


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
@settings(max_examples=examples(40), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_solvers_agree_on_larger_specs(data: st.DataObject, semantics: Semantics) -> None:
    spec = data.draw(
        gr1_specs(max_env_bits=4, max_sys_bits=4, moore=semantics is Semantics.MOORE),
        label="spec",
    )
    _compare(spec, semantics, "cudd")


def _product_wins(spec: GR1Spec, data: dict[str, Any]) -> bool:
    """Liveness of a strategy by the GR(1) fixpoint on its product graph (the environment
    alone chooses; a state without transitions is won), independently of the checker's SCCs.
    Meaningful only for strategies without safety violations or dead ends."""
    states = {s["id"]: s["values"] for s in data["states"]}
    env_live = spec.env_liveness or (BoolConst(True),)
    sys_live = spec.sys_liveness or (BoolConst(True),)
    edges: dict[int, list[tuple[int, list[bool], list[bool]]]] = {i: [] for i in states}
    for t in data["transitions"]:
        now, then = states[t["from"]], states[t["to"]]
        met_env = [holds(f, now, then) for f in env_live]
        met_sys = [holds(f, now, then) for f in sys_live]
        edges[t["from"]].append((t["to"], met_env, met_sys))

    def pre(target: Callable[[int, list[bool], list[bool]], bool]) -> frozenset[int]:
        return frozenset(s for s in states if all(target(*e) for e in edges[s]))

    z = frozenset(states)
    while True:
        z_next = frozenset(states)
        for j in range(len(sys_live)):
            y: frozenset[int] = frozenset()
            while True:
                y_next: frozenset[int] = frozenset()
                for i in range(len(env_live)):
                    x = frozenset(states)
                    while True:
                        x_new = pre(lambda t, je, js, i=i, j=j, x=x, y=y, z=z:
                                    (js[j] and t in z) or t in y or (not je[i] and t in x))
                        if x_new == x:
                            break
                        x = x_new
                    y_next |= x
                if y_next == y:
                    break
                y = y_next
            z_next &= y
        if z_next == z:
            return set(data["initial"]) <= z
        z = z_next


def _reachable(data: dict[str, Any]) -> set[int]:
    successors: dict[int, list[int]] = {}
    for t in data["transitions"]:
        successors.setdefault(t["from"], []).append(t["to"])
    seen, todo = set(data["initial"]), list(data["initial"])
    while todo:
        for nxt in successors.get(todo.pop(), []):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


@settings(max_examples=examples(500), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_the_checker_on_mutated_strategies(data: st.DataObject) -> None:
    """Mutate synthesized strategies at random (redirect transitions to states holding the same
    inputs, mostly ones that keep the system's safety; drop one; relabel as Moore). Whatever
    the checker accepts keeps every reachable valuation in the brute-force winning region; and
    when it finds no safety-like violation, its liveness verdict is the product fixpoint's."""
    spec = data.draw(gr1_specs(min_sys_liveness=1), label="spec")
    options = SolverOptions(semantics=Semantics.MEALY, init=InitMode.FORALL_EXISTS)
    strategy = synthesize(spec, options, Products(strategy=True)).explicit()
    if strategy is None:
        return
    mutant = json.loads(strategy.to_json())
    values = {s["id"]: s["values"] for s in mutant["states"]}
    env_names = [v.name for v in spec.env_vars]

    def targets(t: dict[str, Any], safe_only: bool) -> list[int]:
        same_inputs = [i for i, v in values.items()
                       if all(v[n] == t["inputs"][n] for n in env_names)]
        safe = [i for i in same_inputs
                if all(holds(f, values[t["from"]], values[i]) for f in spec.sys_safety)]
        return safe if safe_only and safe else same_inputs

    if data.draw(st.booleans(), label="starve a goal"):
        # Redirect every transition that meets goal j, or enters a state where a goal without
        # Next holds, to a safe target that does neither, if there is one.
        goal = data.draw(st.sampled_from(spec.sys_liveness), label="goal")

        def feeds(source: int, target: int) -> bool:
            return holds(goal, values[source], values[target]) or holds(
                goal, values[target], values[target])

        for t in mutant["transitions"]:
            if feeds(t["from"], t["to"]):
                others = [i for i in targets(t, True) if not feeds(t["from"], i)]
                if others:
                    t["to"] = data.draw(st.sampled_from(others), label="target")
    for _ in range(data.draw(st.integers(0, 3), label="redirects")):
        if not mutant["transitions"]:
            break
        t = data.draw(st.sampled_from(mutant["transitions"]), label="transition")
        safe_only = data.draw(st.integers(0, 3), label="unsafe too") != 0
        t["to"] = data.draw(st.sampled_from(targets(t, safe_only)), label="target")
    if mutant["transitions"] and data.draw(st.integers(0, 3), label="drop one") == 0:
        mutant["transitions"].pop(data.draw(st.integers(0, len(mutant["transitions"]) - 1)))
    if data.draw(st.integers(0, 3), label="moore") == 0:
        mutant["semantics"] = "moore"
    result = check_strategy(mutant, spec)
    cex = result.counterexample
    if cex is None or cex.kind is ViolationKind.LIVENESS:
        assert result.ok == _product_wins(spec, mutant), result.report()
    if result.ok:
        oracle = explicit_solve(spec, Semantics(mutant["semantics"]))
        assert all(oracle.is_winning(values[s]) for s in _reachable(mutant)), result.report()
