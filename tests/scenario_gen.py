"""Hypothesis strategies for random grid scenarios (``mtdra.scenario.model.Scenario``).

Grids of 1..5 x 1..5 cells with at least two free cells, 0..3 obstacles, 1..3 distinct targets
on free cells, one defender (sometimes two on grids of at most 9 cells), every start on a free
cell, the attacker not on a defender (it may start on a target, defenders may share a cell);
random rules and semantics. Optimal rules are always off.
"""

from __future__ import annotations

from hypothesis import assume
from hypothesis import strategies as st

from mtdra.scenario.model import Capture, Cell, Rules, Scenario
from mtdra.spec.gr1spec import Semantics


def rules(captures: tuple[Capture, ...] = tuple(Capture)) -> st.SearchStrategy[Rules]:
    """Random rules with a capture rule among ``captures``."""
    return st.builds(
        Rules,
        defender_may_stay=st.booleans(),
        attacker_may_stay=st.booleans(),
        capture=st.sampled_from(captures),
        neighbourhood=st.sampled_from((4, 8)),
    )


@st.composite
def scenarios(
    draw: st.DrawFn,
    *,
    max_rows: int = 5,
    max_cols: int = 5,
    max_targets: int = 3,
    captures: tuple[Capture, ...] = tuple(Capture),
    semantics: Semantics | None = None,
    both_may_stay: bool = False,
) -> Scenario:
    """A random valid scenario (see the module docstring); ``semantics`` fixes the semantics,
    ``both_may_stay`` lets both sides stay."""
    rows = draw(st.integers(1, max_rows))
    cols = draw(st.integers(1, max_cols))
    every = [(i, j) for i in range(1, rows + 1) for j in range(1, cols + 1)]
    assume(len(every) >= 2)
    obstacles = frozenset(draw(st.lists(st.sampled_from(every), max_size=3, unique=True)))
    free = [c for c in every if c not in obstacles]
    assume(len(free) >= 2)
    count = min(len(free), draw(st.integers(1, max_targets)))
    targets = tuple(draw(st.lists(st.sampled_from(free), min_size=count, max_size=count,
                                  unique=True)))
    two = len(every) <= 9 and draw(st.integers(0, 3)) == 0
    defenders: tuple[Cell, ...] = tuple(
        draw(st.lists(st.sampled_from(free), min_size=1 + two, max_size=1 + two)))
    attacker_cells = [c for c in free if c not in defenders]
    assume(attacker_cells)
    attacker = draw(st.sampled_from(attacker_cells))
    chosen = semantics if semantics is not None else draw(st.sampled_from(list(Semantics)))
    drawn = draw(rules(captures))
    if both_may_stay:
        drawn = Rules(True, True, drawn.capture, drawn.neighbourhood)
    return Scenario(
        name="random",
        rows=rows,
        cols=cols,
        targets=targets,
        attacker=attacker,
        defenders=defenders,
        obstacles=obstacles,
        rules=drawn,
        semantics=chosen,
    )
