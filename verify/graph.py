"""Strongly connected components and shortest paths on small explicit graphs.

``strongly_connected_components`` is Tarjan's algorithm (Tarjan 1972, "Depth-first search and
linear graph algorithms"), written iteratively so that long paths do not hit Python's recursion
limit. Graphs are given as a node sequence and a successor mapping; results are deterministic
for a given input order.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Mapping, Sequence


def strongly_connected_components(
    nodes: Sequence[int], successors: Mapping[int, Sequence[int]]
) -> list[frozenset[int]]:
    """The SCCs of the graph, each as a frozenset; a node without a self-loop is its own SCC."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    components: list[frozenset[int]] = []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        # Each frame: a node and the position of the next successor to look at.
        frames: list[tuple[int, int]] = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while frames:
            node, position = frames[-1]
            children = successors.get(node, ())
            if position < len(children):
                frames[-1] = (node, position + 1)
                child = children[position]
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    frames.append((child, 0))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            frames.pop()
            if frames:
                parent = frames[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component: set[int] = set()
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.add(member)
                    if member == node:
                        break
                components.append(frozenset(component))
    return components


def shortest_path(
    starts: Iterable[int],
    successors: Mapping[int, Sequence[int]],
    is_goal: Callable[[int], bool],
) -> list[int] | None:
    """A shortest node path from one of ``starts`` to a goal node (a start may be the goal),
    by breadth-first search; None if no goal is reachable."""
    parent: dict[int, int | None] = {}
    queue: deque[int] = deque()
    for start in starts:
        if start not in parent:
            parent[start] = None
            queue.append(start)
    while queue:
        node = queue.popleft()
        if is_goal(node):
            path = [node]
            previous = parent[node]
            while previous is not None:
                path.append(previous)
                previous = parent[previous]
            return path[::-1]
        for child in successors.get(node, ()):
            if child not in parent:
                parent[child] = node
                queue.append(child)
    return None
