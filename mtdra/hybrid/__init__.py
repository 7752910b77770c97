"""From discrete strategy to motion: multi-affine controllers on rectangles, the hybrid
automaton with its synchronized schedule, defender behaviours and the closed loop.

* :mod:`mtdra.hybrid.geometry`: cells as rectangles, facets, path checks;
* :mod:`mtdra.hybrid.fields`: vertex fields (HOLD, EXIT funnel / constant / target) and their
  vertex conditions (Belta & Habets 2006);
* :mod:`mtdra.hybrid.automaton`: ``simulate_paths`` (each vehicle's hybrid automaton on one
  schedule) and ``sample``;
* :mod:`mtdra.hybrid.defenders`, :mod:`mtdra.hybrid.closed_loop`: who moves where, step by step;
* :mod:`mtdra.hybrid.run`: ``run.json`` and ``trajectory.csv``.

The independent run checker is ``mtdra.verify.run_check``; it does not import this package.
"""

from mtdra.hybrid.automaton import (
    ControllerOptions,
    Crossing,
    FieldKind,
    HybridFault,
    HybridRun,
    Samples,
    Schedule,
    VehicleRun,
    plan_schedule,
    sample,
    simulate_paths,
    simulate_vehicle,
)
from mtdra.hybrid.geometry import Facet, Grid, Rect, move_facet

__all__ = [
    "ControllerOptions",
    "Crossing",
    "Facet",
    "FieldKind",
    "Grid",
    "HybridFault",
    "HybridRun",
    "Rect",
    "Samples",
    "Schedule",
    "VehicleRun",
    "move_facet",
    "plan_schedule",
    "sample",
    "simulate_paths",
    "simulate_vehicle",
]
