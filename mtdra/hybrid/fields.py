"""Multi-affine (bilinear) vertex controllers on a rectangle, after Belta & Habets,
"Control of a class of nonlinear systems on rectangles", IEEE TAC 51(11), 2006.

A field is given by one velocity per vertex; inside the rectangle it is the bilinear
interpolation ``u(x) = Σ_v λ_v(x) u_v``. The vertex conditions (linear inequalities) are:

* HOLD (invariance, necessary and sufficient): ``n_F · u_v ≤ 0`` for every vertex v and every
  facet F through v;
* EXIT through F* (sufficient): (E1) ``n_F · u_v < 0`` for F ≠ F* through v (strict, so no exit
  at a corner), (E2) ``n* · u_v ≥ δ > 0`` for every v, (E3) ``|u_v| ≤ Vm``. By convexity
  ``|u| ≤ Vm`` and ``n* · u ≥ δ`` in the whole rectangle, and the exit takes at most ``L / δ``
  (L the extent along n*).

Fields built here: :func:`hold_field` (``u_v = Vm (c - v)/|c - v|``), :func:`funnel_field`
(``u_v = Vm (cos θ n* - sin θ s_v e_ℓ)``, s_v = ±1 the vertex's lateral side), the
:func:`constant_field` ``u_v = Vm n*`` (meets E1 only with equality) and :func:`target_field`
(``u_v = Vm (c_next - v)/|c_next - v|`` toward the next cell's centre).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from mtdra.errors import InputError
from mtdra.hybrid.geometry import Facet, Point, Rect

# Facets through each vertex, in Rect.vertices order (x0,y0), (x1,y0), (x0,y1), (x1,y1).
_VERTEX_FACETS = (
    (Facet.WEST, Facet.NORTH), (Facet.EAST, Facet.NORTH),
    (Facet.WEST, Facet.SOUTH), (Facet.EAST, Facet.SOUTH),
)


@dataclass(frozen=True, slots=True)
class VertexField:
    """Velocities at the four vertices of ``rect`` (in ``Rect.vertices`` order)."""

    rect: Rect
    velocities: tuple[Point, Point, Point, Point]

    def __call__(self, p: Point) -> Point:
        """The bilinear interpolation at ``p`` (meaningful for p in the rectangle)."""
        r = self.rect
        s = (p[0] - r.x0) / (r.x1 - r.x0)
        t = (p[1] - r.y0) / (r.y1 - r.y0)
        weights = ((1 - s) * (1 - t), s * (1 - t), (1 - s) * t, s * t)
        ux = sum(w * v[0] for w, v in zip(weights, self.velocities, strict=True))
        uy = sum(w * v[1] for w, v in zip(weights, self.velocities, strict=True))
        return (ux, uy)


def _dot(a: Point, b: Point) -> float:
    return a[0] * b[0] + a[1] * b[1]


def check_speed(vm: float) -> float:
    """``vm`` if it is a positive finite speed; InputError otherwise."""
    if not (math.isfinite(vm) and vm > 0):
        raise InputError(f"the maximum speed must be positive and finite, not {vm}")
    return vm


def hold_field(rect: Rect, vm: float) -> VertexField:
    c = rect.centre
    velocities = []
    for v in rect.vertices:
        d = (c[0] - v[0], c[1] - v[1])
        n = math.hypot(*d)
        velocities.append((vm * d[0] / n, vm * d[1] / n))
    return VertexField(rect, (velocities[0], velocities[1], velocities[2], velocities[3]))


def funnel_field(rect: Rect, facet: Facet, vm: float, theta: float) -> VertexField:
    """Exit through ``facet`` at angle ``theta`` (0 < θ < π/2) from its normal, toward the
    facet's midpoint."""
    if not 0 < theta < math.pi / 2:
        raise InputError(f"the funnel angle must lie strictly between 0 and 90 degrees, "
                         f"not {math.degrees(theta)}")
    n = facet.normal
    lateral = 1 - facet.axis
    c = rect.centre
    velocities = []
    for v in rect.vertices:
        side = 1.0 if v[lateral] > c[lateral] else -1.0
        u = [vm * math.cos(theta) * n[0], vm * math.cos(theta) * n[1]]
        u[lateral] -= vm * math.sin(theta) * side
        velocities.append((u[0], u[1]))
    return VertexField(rect, (velocities[0], velocities[1], velocities[2], velocities[3]))


def constant_field(rect: Rect, facet: Facet, vm: float) -> VertexField:
    n = facet.normal
    u = (vm * n[0], vm * n[1])
    return VertexField(rect, (u, u, u, u))


def target_field(rect: Rect, facet: Facet, next_rect: Rect, vm: float) -> VertexField:
    """Every vertex points at the centre of ``next_rect`` (the cell behind ``facet``)."""
    c = next_rect.centre
    velocities = []
    for v in rect.vertices:
        d = (c[0] - v[0], c[1] - v[1])
        n = math.hypot(*d)
        velocities.append((vm * d[0] / n, vm * d[1] / n))
    return VertexField(rect, (velocities[0], velocities[1], velocities[2], velocities[3]))


def hold_violations(field: VertexField, vm: float, tol: float = 1e-12) -> list[str]:
    """The vertex conditions of HOLD (and ``|u_v| ≤ Vm``) that ``field`` violates."""
    problems = []
    for k, (u, facets) in enumerate(zip(field.velocities, _VERTEX_FACETS, strict=True)):
        for f in facets:
            if _dot(f.normal, u) > tol:
                problems.append(f"vertex {k}: n_{f.name} · u = {_dot(f.normal, u):.3g} > 0")
        if math.hypot(*u) > vm * (1 + tol):
            problems.append(f"vertex {k}: |u| = {math.hypot(*u):.6g} > Vm = {vm}")
    return problems


def exit_margin(field: VertexField, facet: Facet) -> float:
    """δ = min over vertices of ``n* · u_v`` (E2 holds iff it is positive)."""
    return min(_dot(facet.normal, u) for u in field.velocities)


def exit_violations(field: VertexField, facet: Facet, vm: float, tol: float = 1e-12) -> list[str]:
    """The EXIT conditions E1 (strict), E2 and E3 that ``field`` violates."""
    problems = []
    for k, (u, facets) in enumerate(zip(field.velocities, _VERTEX_FACETS, strict=True)):
        for f in facets:
            if f is facet:
                continue
            if _dot(f.normal, u) >= -tol:
                problems.append(f"E1 vertex {k}: n_{f.name} · u = {_dot(f.normal, u):.3g} "
                                "is not negative")
        if math.hypot(*u) > vm * (1 + tol):
            problems.append(f"E3 vertex {k}: |u| = {math.hypot(*u):.6g} > Vm = {vm}")
    if exit_margin(field, facet) <= tol:
        problems.append(f"E2: min n* · u_v = {exit_margin(field, facet):.3g} is not positive")
    return problems
