"""Fig. 1 (the scenario's grid) and Fig. 3 (the continuous trajectories of a run)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from mtdra.hybrid.run import SavedRun
from mtdra.plot.common import ATTACKER, DEFENDER, draw_grid, new_figure, save_png

_COLOURS = [ATTACKER, DEFENDER, "#8c2ec8", "#2e8c3c", "#c87a1e"]


def figure1(scenario: Mapping[str, Any], path: Path) -> Path:
    """The grid with cell labels, targets in order, starts and obstacles."""
    fig, ax = new_figure(scenario)
    draw_grid(ax, scenario)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.01), ncol=2, frameon=False,
              fontsize=8)
    ax.set_title(f"{scenario['name']}: {scenario['rows']} x {scenario['cols']} grid, "
                 f"targets in order T1..T{len(scenario['targets'])}", fontsize=10)
    return save_png(fig, path)


def figure3(run: SavedRun, path: Path, title: str | None = None) -> Path:
    """Both vehicles' sampled trajectories over the grid; crossing points marked with the
    number of the step whose move they end (1 = the first move)."""
    scenario = run.data["scenario"]
    fig, ax = new_figure(scenario)
    draw_grid(ax, scenario, alpha=0.9)
    for k, name in enumerate(run.names):
        colour = _COLOURS[min(k, len(_COLOURS) - 1)]
        xs, ys = run.xy(name)
        role = "attacker" if k == 0 else f"defender {name}"
        ax.plot(xs, ys, color=colour, linewidth=1.6, zorder=4, label=role)
        ax.plot([xs[-1]], [ys[-1]], marker="*", markersize=12, color=colour, zorder=5,
                linestyle="none")
        for c in (c for c in run.data["crossings"] if c["vehicle"] == name):
            ax.plot([c["x"]], [c["y"]], marker="o", markersize=4, color=colour, zorder=5,
                    markeredgecolor="black", markeredgewidth=0.4, linestyle="none")
            shift = 0.12 * scenario["cell_width"] * (1 if k == 0 else -1)
            ax.text(c["x"] + shift, c["y"] + shift, str(c["step"] + 1), fontsize=7,
                    color=colour, ha="center", va="center", zorder=6, weight="bold")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.01), ncol=4, frameon=False,
              fontsize=8)
    paths = " | ".join(str(v["labels"]) for v in run.data["vehicles"])
    ax.set_title(title or f"{run.data['outcome']}: {paths}", fontsize=8)
    return save_png(fig, path)
