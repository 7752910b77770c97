"""The hybrid automaton of each vehicle and the synchronized schedule.

Each vehicle's discrete state is (step k, mode, cell); the current cell always comes from this
state, never from the position. Step k lasts one period ``τ = Tx + Td`` starting at ``kτ``:

* a move ``cell -> next`` runs the EXIT controller of ``cell`` toward the shared facet; the guard
  is the crossing of that facet (direction-aware); on it the state is snapped onto the facet,
  the cell switches to ``next``, and HOLD runs until the period ends;
* a stay runs HOLD for the whole period.

With the synchronized schedule the EXIT field is rescaled, ``u = (d0/Tx) u0(x) / (n* · u0(x))``
(d0 the distance to the exit facet at the start of the step): the same path, speed still at
most Vm, and every vehicle crosses at exactly ``kτ + Tx``. Without it each vehicle exits at full
speed and crosses whenever it gets there (before ``kτ + Tx``).

Motions are exact closed forms for HOLD (the bilinear HOLD field is affine: each coordinate
decays toward the centre at rate ``2 Vm / diagonal``), the funnel field (normal velocity
constant, lateral offset decaying at rate ``2 Vm sin θ / W``) and the constant field; the
target field is integrated with scipy's ``solve_ivp`` with terminal facet events, the wrong
facets' events offset outward by a tolerance. A wrong facet or a missed deadline raises
:class:`HybridFault`: it is never silent.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Any

from mtdra.errors import InputError
from mtdra.hybrid.fields import (
    VertexField,
    check_speed,
    constant_field,
    exit_margin,
    funnel_field,
    target_field,
)
from mtdra.hybrid.geometry import Facet, Grid, Point, Rect, move_facet
from mtdra.scenario.model import Cell


class HybridFault(RuntimeError):
    """The controller broke its own contract (wrong facet, missed deadline): a bug, not input."""


class FieldKind(Enum):
    FUNNEL = "funnel"
    CONSTANT = "constant"
    TARGET = "target"


@dataclass(frozen=True, slots=True)
class ControllerOptions:
    """``dwell`` None picks the default HOLD dwell (offsets from the centre shrink to a quarter);
    0 means no dwell."""

    field: FieldKind = FieldKind.FUNNEL
    theta: float = math.pi / 4
    synchronized: bool = True
    dwell: float | None = None


@dataclass(frozen=True, slots=True)
class Schedule:
    """``exit_time`` Tx bounds every exit; ``period`` = Tx + ``dwell``."""

    exit_time: float
    dwell: float
    period: float
    synchronized: bool


@dataclass(frozen=True, slots=True)
class AxisMotion:
    """One coordinate in closed form from time t0: ``target + (p0 - target) e^{-rate·s}`` when
    ``rate > 0``, else ``p0 + velocity·s`` (s = t - t0)."""

    p0: float
    velocity: float = 0.0
    rate: float = 0.0
    target: float = 0.0

    def at(self, s: float) -> float:
        if self.rate > 0:
            return self.target + (self.p0 - self.target) * math.exp(-self.rate * s)
        return self.p0 + self.velocity * s

    def derivative(self, s: float) -> float:
        if self.rate > 0:
            return -self.rate * (self.p0 - self.target) * math.exp(-self.rate * s)
        return self.velocity


@dataclass(frozen=True)
class Segment:
    """The motion on ``[t0, t1]`` in one discrete state (step, mode, cell)."""

    step: int
    mode: str
    """"exit" or "hold"."""
    cell: Cell
    t0: float
    t1: float
    axes: tuple[AxisMotion, AxisMotion] | None = None
    numeric: Callable[[float], tuple[Point, Point]] | None = None
    """For integrated motions: t -> (position, control)."""

    def state(self, t: float) -> tuple[Point, Point]:
        """Position and control at ``t`` (clamped to the segment)."""
        t = min(max(t, self.t0), self.t1)
        if self.axes is not None:
            s = t - self.t0
            x, y = self.axes
            return (x.at(s), y.at(s)), (x.derivative(s), y.derivative(s))
        assert self.numeric is not None
        return self.numeric(t)


@dataclass(frozen=True, slots=True)
class Crossing:
    """The vehicle crossed from ``source`` into ``target`` at ``point`` (on the shared facet)."""

    step: int
    time: float
    point: Point
    source: Cell
    target: Cell


@dataclass(frozen=True)
class VehicleRun:
    name: str
    vmax: float
    path: tuple[Cell, ...]
    segments: tuple[Segment, ...]
    crossings: tuple[Crossing, ...]

    def state(self, t: float) -> tuple[Point, Point]:
        """Position and control at ``t``; at a switching instant the new segment's values."""
        starts = [s.t0 for s in self.segments]
        k = max(bisect.bisect_right(starts, t) - 1, 0)
        return self.segments[k].state(t)


@dataclass(frozen=True)
class HybridRun:
    grid: Grid
    schedule: Schedule
    options: ControllerOptions
    vehicles: tuple[VehicleRun, ...]

    @property
    def duration(self) -> float:
        return (len(self.vehicles[0].path) - 1) * self.schedule.period


def _field(kind: FieldKind, rect: Rect, facet: Facet, grid: Grid, vm: float,
           theta: float) -> VertexField:
    if kind is FieldKind.FUNNEL:
        return funnel_field(rect, facet, vm, theta)
    if kind is FieldKind.CONSTANT:
        return constant_field(rect, facet, vm)
    dx, dy = facet.value
    shift = (dx * grid.width, dy * grid.height)
    next_rect = Rect(rect.x0 + shift[0], rect.y0 + shift[1], rect.x1 + shift[0],
                     rect.y1 + shift[1])
    return target_field(rect, facet, next_rect, vm)


def plan_schedule(grid: Grid, vmaxes: Sequence[float], options: ControllerOptions) -> Schedule:
    """Tx = the worst exit bound L/δ over both axes and every vehicle; the default dwell
    ``ln 4 · diagonal / (2 Vm)`` shrinks offsets from the new cell's centre to a quarter."""
    if not vmaxes:
        raise InputError("no vehicles to simulate")
    for vm in vmaxes:
        check_speed(vm)
    reference = grid.rect((1, 1))
    exit_time = 0.0
    for vm in vmaxes:
        for facet in (Facet.EAST, Facet.SOUTH):
            delta = exit_margin(_field(options.field, reference, facet, grid, vm,
                                       options.theta), facet)
            exit_time = max(exit_time, reference.extent(facet.axis) / delta)
    if options.dwell is None:
        dwell = math.log(4.0) * reference.diagonal / (2 * min(vmaxes))
    elif math.isfinite(options.dwell) and options.dwell >= 0:
        dwell = options.dwell
    else:
        raise InputError(f"the dwell must be a non-negative time, not {options.dwell}")
    return Schedule(exit_time, dwell, exit_time + dwell, options.synchronized)


def _hold(step: int, cell: Cell, rect: Rect, p: Point, t0: float, t1: float,
          vm: float) -> Segment:
    rate = 2 * vm / rect.diagonal
    c = rect.centre
    return Segment(step, "hold", cell, t0, t1,
                   (AxisMotion(p[0], rate=rate, target=c[0]),
                    AxisMotion(p[1], rate=rate, target=c[1])))


def _exit_closed(step: int, cell: Cell, rect: Rect, facet: Facet, p: Point, t0: float,
                 vm: float, options: ControllerOptions, schedule: Schedule) -> Segment:
    a, lateral = facet.axis, 1 - facet.axis
    d0 = facet.sign * (rect.facet_coordinate(facet) - p[a])
    if options.field is FieldKind.FUNNEL:
        normal_speed = vm * math.cos(options.theta)
        lateral_rate = 2 * vm * math.sin(options.theta) / rect.extent(lateral)
    else:
        normal_speed, lateral_rate = vm, 0.0
    if schedule.synchronized:
        scale = d0 / (schedule.exit_time * normal_speed)
        duration = schedule.exit_time
    else:
        scale, duration = 1.0, d0 / normal_speed
    motions = [AxisMotion(0.0), AxisMotion(0.0)]
    motions[a] = AxisMotion(p[a], velocity=facet.sign * normal_speed * scale)
    if lateral_rate > 0 and scale > 0:
        motions[lateral] = AxisMotion(p[lateral], rate=lateral_rate * scale,
                                      target=rect.centre[lateral])
    else:
        motions[lateral] = AxisMotion(p[lateral])
    return Segment(step, "exit", cell, t0, t0 + duration, (motions[0], motions[1]))


def _exit_numeric(step: int, cell: Cell, rect: Rect, facet: Facet, p: Point, t0: float,
                  vm: float, grid: Grid, options: ControllerOptions,
                  schedule: Schedule) -> Segment:
    # Here only: scipy is slow to import, and only the target field is integrated numerically.
    from scipy.integrate import solve_ivp  # type: ignore[import-untyped]

    field = _field(options.field, rect, facet, grid, vm, options.theta)
    n = facet.normal
    a = facet.axis
    d0 = facet.sign * (rect.facet_coordinate(facet) - p[a])

    def control(q: Point) -> Point:
        u = field(q)
        if not schedule.synchronized:
            return u
        gain = d0 / (schedule.exit_time * (n[0] * u[0] + n[1] * u[1]))
        return (gain * u[0], gain * u[1])

    def rhs(_t: float, q: Any) -> list[float]:
        u = control((float(q[0]), float(q[1])))
        return [u[0], u[1]]

    tol = 1e-9 * min(grid.width, grid.height)

    def facet_event(f: Facet, offset: float) -> Callable[[float, Any], float]:
        coordinate = rect.facet_coordinate(f)

        def event(_t: float, q: Any) -> float:
            return float(f.sign * (q[f.axis] - coordinate) - offset)

        event.terminal = True  # type: ignore[attr-defined]
        event.direction = 1  # type: ignore[attr-defined]
        return event

    events = [facet_event(facet, 0.0)] + [facet_event(f, tol) for f in Facet if f is not facet]
    horizon = schedule.exit_time * (1 + 1e-6)
    solution = solve_ivp(rhs, (t0, t0 + horizon), [p[0], p[1]], events=events,
                         dense_output=True, rtol=1e-11, atol=1e-13)
    if len(solution.t_events[0]) == 0:
        wrong = [f.name for f, times in zip([f for f in Facet if f is not facet],
                                            solution.t_events[1:], strict=True) if len(times)]
        if wrong:
            raise HybridFault(f"step {step}: left cell {cell} through the wrong facet {wrong[0]}")
        raise HybridFault(f"step {step}: missed the exit deadline {schedule.exit_time:.6g}")
    t1 = float(solution.t_events[0][0])
    dense = solution.sol

    def numeric(t: float) -> tuple[Point, Point]:
        q = dense(t)
        point = (float(q[0]), float(q[1]))
        return point, control(point)

    return Segment(step, "exit", cell, t0, t1, None, numeric)


def _snap(point: Point, rect: Rect, facet: Facet) -> Point:
    q = list(point)
    q[facet.axis] = rect.facet_coordinate(facet)
    return (q[0], q[1])


def simulate_vehicle(grid: Grid, name: str, path: Sequence[Cell], vm: float,
                     options: ControllerOptions, schedule: Schedule,
                     start: Point | None = None) -> VehicleRun:
    """Drive one vehicle along ``path`` (checked first: InputError on a bad path)."""
    check_speed(vm)
    grid.check_path(path, name)
    first = grid.rect(path[0])
    p = first.centre if start is None else start
    if not first.strictly_inside(p):
        raise InputError(f"{name}: the start {p} is not strictly inside its cell {path[0]}")
    segments: list[Segment] = []
    crossings: list[Crossing] = []
    tau = schedule.period
    for k in range(len(path) - 1):
        t_step, t_end = k * tau, (k + 1) * tau
        cell, nxt = path[k], path[k + 1]
        rect = grid.rect(cell)
        facet = move_facet(cell, nxt)
        if facet is None:
            segments.append(_hold(k, cell, rect, p, t_step, t_end, vm))
            p = segments[-1].state(t_end)[0]
            continue
        if options.field is FieldKind.TARGET:
            exit_segment = _exit_numeric(k, cell, rect, facet, p, t_step, vm, grid, options,
                                         schedule)
        else:
            exit_segment = _exit_closed(k, cell, rect, facet, p, t_step, vm, options, schedule)
        t_cross = exit_segment.t1
        if t_cross > t_step + schedule.exit_time * (1 + 1e-9):
            raise HybridFault(f"{name} step {k}: crossing at {t_cross:.9g} misses the deadline")
        hit = exit_segment.state(t_cross)[0]
        lateral = 1 - facet.axis
        # Strict fields never exit at a corner; the constant field (E1 only with equality)
        # may, and is simulated as it is so that the run checker can reject it.
        strict = options.field is not FieldKind.CONSTANT
        inside = rect.low(lateral) < hit[lateral] < rect.high(lateral)
        if strict and not inside:
            raise HybridFault(f"{name} step {k}: the exit point {hit} is not inside the facet")
        crossing_point = _snap(hit, rect, facet)
        segments.append(exit_segment)
        crossings.append(Crossing(k, t_cross, crossing_point, cell, nxt))
        segments.append(_hold(k, nxt, grid.rect(nxt), crossing_point, t_cross, t_end, vm))
        p = segments[-1].state(t_end)[0]
    if not segments:
        segments.append(_hold(0, path[0], first, p, 0.0, 0.0, vm))
    return VehicleRun(name, vm, tuple(path), tuple(segments), tuple(crossings))


def simulate_paths(grid: Grid, paths: Sequence[tuple[str, Sequence[Cell], float]],
                   options: ControllerOptions | None = None,
                   starts: Sequence[Point | None] | None = None) -> HybridRun:
    """Drive every vehicle ``(name, path, Vm)`` on one shared schedule. All paths have the same
    number of steps (one discrete step = one period)."""
    options = options or ControllerOptions()
    if not paths:
        raise InputError("no vehicles to simulate")
    if len({len(p) for _, p, _ in paths}) != 1:
        raise InputError("every vehicle's path must have the same number of steps")
    schedule = plan_schedule(grid, [vm for _, _, vm in paths], options)
    starts = starts or [None] * len(paths)
    vehicles = tuple(simulate_vehicle(grid, name, path, vm, options, schedule, start)
                     for (name, path, vm), start in zip(paths, starts, strict=True))
    return HybridRun(grid, schedule, options, vehicles)


@dataclass(frozen=True)
class Samples:
    """``times`` ascending; ``positions[v][n]`` and ``controls[v][n]`` for vehicle v."""

    names: tuple[str, ...]
    times: tuple[float, ...]
    positions: tuple[tuple[Point, ...], ...]
    controls: tuple[tuple[Point, ...], ...]


def sample(run: HybridRun, per_step: int = 24) -> Samples:
    """Sample every vehicle at ``per_step`` instants per period plus every crossing instant."""
    if per_step < 1:
        raise InputError("at least one sample per step is needed")
    steps = len(run.vehicles[0].path) - 1
    tau = run.schedule.period
    times = {k * tau / per_step for k in range(steps * per_step + 1)}
    times |= {c.time for v in run.vehicles for c in v.crossings}
    ordered = tuple(sorted(times))
    positions = []
    controls = []
    for vehicle in run.vehicles:
        states = [vehicle.state(t) for t in ordered]
        positions.append(tuple(s[0] for s in states))
        controls.append(tuple(s[1] for s in states))
    return Samples(tuple(v.name for v in run.vehicles), ordered, tuple(positions),
                   tuple(controls))
