"""Fig. 2: the strategy automaton, near its initial state (networkx drawing) and whole (DOT).

A node is a strategy state, labelled with the attacker's and defenders' cells and the phase;
an edge is labelled with the defenders' next cells (the input it answers). The DOT text is
written by this module (no Graphviz library needed to produce it; ``dot -Tpdf`` renders it).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from mtdra.hybrid.decode import Decoder
from mtdra.plot.common import DEFENDER, save_png
from mtdra.scenario.model import Scenario, cell_label


class _Labels:
    def __init__(self, strategy: Mapping[str, Any], scenario: Scenario) -> None:
        names = [str(v["name"]) for v in strategy["variables"]]
        self.env = [str(v["name"]) for v in strategy["variables"] if v["owner"] == "env"]
        self.decoder = Decoder.for_variables(names, scenario)
        self.values = {int(s["id"]): s["values"] for s in strategy["states"]}

    def state(self, ident: int) -> str:
        p = self.decoder.position(self.values[ident])
        ds = ",".join(cell_label(c) for c in p.defenders)
        return f"q{ident}\\na {cell_label(p.attacker)} d {ds}\\nphase {p.phase}"

    def edge(self, source: int, inputs: Mapping[str, Any]) -> str:
        values = {**self.values[source], **{k: inputs[k] for k in self.env}}
        return "d' " + ",".join(cell_label(c) for c in self.decoder.defenders_of(values))


def strategy_dot(strategy: Mapping[str, Any], scenario: Scenario) -> str:
    """The whole automaton as Graphviz DOT text, states and edges in file order."""
    labels = _Labels(strategy, scenario)
    initial = {int(i) for i in strategy["initial"]}
    lines = ["digraph strategy {", "  rankdir=LR;", '  node [shape=box, fontsize=10];',
             '  start [shape=point];']
    for s in strategy["states"]:
        ident = int(s["id"])
        extra = ", peripheries=2" if ident in initial else ""
        lines.append(f'  q{ident} [label="{labels.state(ident)}"{extra}];')
    for ident in sorted(initial):
        lines.append(f"  start -> q{ident};")
    for t in strategy["transitions"]:
        text = labels.edge(int(t["from"]), t["inputs"])
        lines.append(f'  q{t["from"]} -> q{t["to"]} [label="{text}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def figure2(strategy: Mapping[str, Any], scenario: Scenario, path: Path,
            radius: int = 2) -> Path:
    """The states within ``radius`` transitions of the initial state, layered by distance."""
    # Here only: networkx is slow to import, and a run drawn without a strategy has no Fig. 2.
    import networkx as nx  # type: ignore[import-untyped]

    labels = _Labels(strategy, scenario)
    outgoing: dict[int, list[tuple[int, str]]] = {}
    for t in strategy["transitions"]:
        outgoing.setdefault(int(t["from"]), []).append(
            (int(t["to"]), labels.edge(int(t["from"]), t["inputs"])))
    root = int(strategy["initial"][0])
    depth = {root: 0}
    queue = deque([root])
    graph = nx.DiGraph()
    graph.add_node(root, layer=0)
    while queue:
        node = queue.popleft()
        if depth[node] == radius:
            continue
        for target, text in outgoing.get(node, []):
            if target not in depth:
                depth[target] = depth[node] + 1
                graph.add_node(target, layer=depth[target])
                queue.append(target)
            if graph.has_edge(node, target):
                graph.edges[node, target]["label"] += "\n" + text
            else:
                graph.add_edge(node, target, label=text)
    positions = nx.multipartite_layout(graph, subset_key="layer", align="vertical")
    widest = max(sum(1 for d in depth.values() if d == k) for k in range(radius + 1))
    fig = Figure(figsize=(4.0 + 3.2 * radius, 1.6 + 0.9 * widest))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_axis_off()
    colours = ["#9db8e8" if n == root else "#e8eef8" for n in graph.nodes]
    nx.draw_networkx_nodes(graph, positions, ax=ax, node_color=colours, node_size=2600,
                           node_shape="s", edgecolors="#333333")
    nx.draw_networkx_edges(graph, positions, ax=ax, arrows=True, arrowsize=10,
                           edge_color="#777777", node_size=2600, node_shape="s")
    nx.draw_networkx_labels(graph, positions, ax=ax, font_size=7,
                            labels={n: labels.state(n).replace("\\n", "\n") for n in graph})
    nx.draw_networkx_edge_labels(graph, positions, ax=ax, font_size=6, font_color=DEFENDER,
                                 edge_labels=nx.get_edge_attributes(graph, "label"),
                                 label_pos=0.6)
    ax.set_title(f"strategy automaton: states within {radius} steps of q{root} "
                 f"({len(strategy['states'])} states in all)", fontsize=9)
    return save_png(fig, path)
