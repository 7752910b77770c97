"""The continuous grid: cells as axis-aligned rectangles, facets, and checks of discrete paths.

Coordinates: ``x`` runs along the columns, ``y`` along the rows, so cell ``(i, j)`` (1-based,
as in :mod:`mtdra.scenario.model`) is ``[(j-1) w, j w] x [(i-1) h, i h]`` with ``w`` the cell
width and ``h`` the cell height. Row 1 is at ``y = 0`` (figures invert the y axis so that row 1
is drawn at the top, as the paper's cell labels read).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

from mtdra.errors import InputError
from mtdra.scenario.model import Cell, cell_label

Point = tuple[float, float]


class Facet(Enum):
    """A facet of a cell, named by its outward normal ``(nx, ny)``."""

    EAST = (1, 0)
    WEST = (-1, 0)
    SOUTH = (0, 1)
    NORTH = (0, -1)

    @property
    def normal(self) -> Point:
        return (float(self.value[0]), float(self.value[1]))

    @property
    def axis(self) -> int:
        """0 when the normal is along x, 1 when along y."""
        return 0 if self in (Facet.EAST, Facet.WEST) else 1

    @property
    def sign(self) -> int:
        return self.value[self.axis]


@dataclass(frozen=True, slots=True)
class Rect:
    """The closed rectangle ``[x0, x1] x [y0, y1]``."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def centre(self) -> Point:
        return ((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)

    def extent(self, axis: int) -> float:
        return self.x1 - self.x0 if axis == 0 else self.y1 - self.y0

    def low(self, axis: int) -> float:
        return self.x0 if axis == 0 else self.y0

    def high(self, axis: int) -> float:
        return self.x1 if axis == 0 else self.y1

    def facet_coordinate(self, facet: Facet) -> float:
        """The coordinate (along the facet's axis) of the facet's line."""
        return self.high(facet.axis) if facet.sign > 0 else self.low(facet.axis)

    @property
    def vertices(self) -> tuple[Point, Point, Point, Point]:
        """In the order (x0, y0), (x1, y0), (x0, y1), (x1, y1)."""
        return ((self.x0, self.y0), (self.x1, self.y0), (self.x0, self.y1), (self.x1, self.y1))

    @property
    def diagonal(self) -> float:
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)

    def strictly_inside(self, p: Point) -> bool:
        return self.x0 < p[0] < self.x1 and self.y0 < p[1] < self.y1


@dataclass(frozen=True, slots=True)
class Grid:
    """A ``rows x cols`` grid of ``width x height`` cells; obstacle cells may not be entered.

    Raises InputError for an empty grid or a cell size that is not positive and finite.
    """

    rows: int
    cols: int
    width: float = 1.0
    height: float = 1.0
    obstacles: frozenset[Cell] = frozenset()

    def __post_init__(self) -> None:
        if self.rows < 1 or self.cols < 1:
            raise InputError(f"the grid must have at least one cell, not {self.rows} x {self.cols}")
        for name, value in (("width", self.width), ("height", self.height)):
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"degenerate cells: the cell {name} must be positive and "
                                 f"finite, not {value}")

    def inside(self, cell: Cell) -> bool:
        return 1 <= cell[0] <= self.rows and 1 <= cell[1] <= self.cols

    def rect(self, cell: Cell) -> Rect:
        i, j = cell
        return Rect((j - 1) * self.width, (i - 1) * self.height, j * self.width, i * self.height)

    @property
    def bounds(self) -> Rect:
        return Rect(0.0, 0.0, self.cols * self.width, self.rows * self.height)

    def check_path(self, path: Sequence[Cell], who: str = "path") -> None:
        """Raise InputError unless ``path`` is non-empty, inside the grid, off the obstacles,
        and every step stays or moves to an edge-adjacent cell."""
        if not path:
            raise InputError(f"{who}: the path is empty")
        for k, cell in enumerate(path):
            if not self.inside(cell):
                raise InputError(f"{who}[{k}]: {cell_label(cell)} is outside the "
                                 f"{self.rows} x {self.cols} grid")
            if cell in self.obstacles:
                raise InputError(f"{who}[{k}]: {cell_label(cell)} is an obstacle")
        for k in range(1, len(path)):
            if move_facet(path[k - 1], path[k]) is None and path[k] != path[k - 1]:
                raise InputError(f"{who}[{k}]: {cell_label(path[k - 1])} -> "
                                 f"{cell_label(path[k])} is not a move to an edge-adjacent cell")


def move_facet(source: Cell, target: Cell) -> Facet | None:
    """The facet of ``source`` shared with the edge-adjacent ``target``; None otherwise."""
    di, dj = target[0] - source[0], target[1] - source[1]
    for facet in Facet:
        if (dj, di) == facet.value:
            return facet
    return None
