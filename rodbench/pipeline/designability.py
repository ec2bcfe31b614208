"""Designability: the range of ``dl/L_gb`` and the materials that make a target (docs/physics.md,
section 11), the search behind :func:`rodbench.designable`.

A target is *designable* at ``dl/L_gb = x`` when its closed-form design (docs/physics.md,
section 4) is a certified stable equilibrium, the rod loaded slowly from that natural shape
reaches the target (:mod:`rodbench.inverse.reach`, the rule of ``design``), the
design holds with the stiffness margin (section 9), neither the natural shape nor the
target passes through itself at the rod's radius (section 11) and, where the material's
elastic-limit strain is given, the loaded rod's largest bending strain ``r |kappa -
kappabar|`` (:func:`rodbench.model.metrics.bending_strain`) is within it. The closed form
is exact and ``O(N)``, so each ``x`` costs three forward solves; :func:`designable` scans
``x`` on a log grid over :data:`~rodbench.defaults.DESIGNABLE_BOUNDS` and bisects each change
between designable and not to the relative tolerance
:data:`~rodbench.defaults.DESIGNABLE_TOLERANCE`. With the material's numbers,
``x = dl (8 rho g / (r^2 E))^(1/3)`` (paper eq. 5) turns the range into the smallest radius of
a material or the smallest Young's modulus at a radius.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from rodbench.defaults import (
    DESIGNABLE_RADIUS_BOUNDS,
    DESIGNABLE_SCAN,
    DESIGNABLE_TOLERANCE,
    MARGIN,
    RADIUS_OVER_DL,
)
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.inverse.margin import assess_margin
from rodbench.inverse.reach import EXACT_TOLERANCE, given_precision, reach_tolerance, reaches
from rodbench.model.contact import self_contact
from rodbench.model.geometry import turning_to_xy
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import error_eq7, max_bending_strain
from rodbench.model.parameters import dl_over_lgb_from_physical
from rodbench.pipeline.frame import Shape

if TYPE_CHECKING:
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class Point:
    """The target at one ``dl/L_gb``: whether it is designable and why not.

    Attributes
    ----------
    dl_over_lgb : float
    stable : bool
        The closed-form design's certificate holds (some rod holds the target).
    reached : bool
        Its slowly loaded rod reaches the target (:func:`rodbench.inverse.reach.reaches`).
    holds_margin : bool
        It holds with the stiffness margin.
    clear : bool
        Neither the natural shape nor the target passes through itself.
    error : float
        Eq. (7) error of the loaded rod against the target (inf where the certificate fails
        or the forward solve does not converge to a stable shape).
    max_strain : float
        The loaded rod's largest bending strain at the rod's radius (inf where there is no
        converged, stable loaded rod).
    strain_ok : bool
        No yield strain was given, or ``max_strain`` is within it.
    """

    dl_over_lgb: float
    stable: bool
    reached: bool
    holds_margin: bool
    clear: bool
    error: float
    max_strain: float = math.inf
    strain_ok: bool = True

    @property
    def margin_held(self) -> bool:
        """Deprecated name of :attr:`holds_margin`."""
        warnings.warn("Point.margin_held is deprecated; use holds_margin", DeprecationWarning,
                      stacklevel=2)
        return self.holds_margin

    @property
    def designable(self) -> bool:
        return (self.stable and self.reached and self.holds_margin and self.clear
                and self.strain_ok)


def evaluate(target: np.ndarray, dl_over_lgb: float, radius_over_dl: float,
             margin: float = MARGIN, yield_strain: float | None = None,
             reach: float = EXACT_TOLERANCE) -> Point:
    """The target (units of ``dl``, node 0 at the origin) at ``dl_over_lgb`` with a rod of
    radius ``radius_over_dl`` dl: the closed form, its loaded rod (reached within the eq. 7
    tolerance ``reach``, :func:`target_reach`), the margin, self-contact and, with
    ``yield_strain``, the elastic limit."""
    inverse = natural_from_target(target, dl_over_lgb)
    theta0 = math.atan2(target[1, 1] - target[0, 1], target[1, 0] - target[0, 0])

    def solve(natural: np.ndarray, ratio: float):
        return solve_static(natural, ratio, theta0)

    if not inverse.stable:
        return Point(dl_over_lgb, False, False, False, False, math.inf,
                     strain_ok=yield_strain is None)
    check = assess_margin(inverse.natural, dl_over_lgb, margin, solve)
    eq = check.nominal
    error = float(error_eq7(eq.xy, target)) if eq.ok else math.inf
    strain = (max_bending_strain(inverse.natural, eq.turning, radius_over_dl) if eq.ok
              else math.inf)
    clear = not (self_contact(turning_to_xy(inverse.natural, theta0), radius_over_dl).found
                 or self_contact(target, radius_over_dl).found)
    return Point(dl_over_lgb, True, reaches(error, reach, eq.ok), bool(check.holds), clear,
                 error, strain, yield_strain is None or strain <= yield_strain)


def target_reach(shape: Shape) -> float:
    """The eq. (7) tolerance within which the loaded rod reaches ``shape``: the rule of
    :mod:`rodbench.inverse.reach`, exact target, the precision of its numbers."""
    return reach_tolerance(EXACT_TOLERANCE, given_precision(shape.xy), shape.n_nodes,
                           shape.length)


def intervals(predicate: Callable[[float], bool], bounds: tuple[float, float],
              n_scan: int = DESIGNABLE_SCAN,
              tolerance: float = DESIGNABLE_TOLERANCE) -> list[tuple[float, float]]:
    """The intervals of ``bounds`` where ``predicate`` holds: a scan of ``n_scan`` points
    uniform in log space, then each change between neighbours bisected (in log space) until
    the bracket's ends are within the relative ``tolerance``. An interval that reaches a scan
    end is cut there.

    Examples
    --------
    >>> [tuple(round(v, 3) for v in i) for i in intervals(lambda x: 0.2 < x < 0.5, (0.01, 1))]
    [(0.2, 0.5)]
    """
    grid = np.geomspace(bounds[0], bounds[1], n_scan)
    flags = [bool(predicate(float(x))) for x in grid]

    def edge(passing: float, failing: float) -> float:
        while abs(math.log(failing / passing)) > math.log1p(tolerance):
            middle = math.sqrt(passing * failing)
            if predicate(middle):
                passing = middle
            else:
                failing = middle
        return passing

    found, start = [], None
    for k, flag in enumerate(flags):
        if flag and start is None:
            start = float(grid[0]) if k == 0 else edge(float(grid[k]), float(grid[k - 1]))
        if not flag and start is not None:
            found.append((start, edge(float(grid[k - 1]), float(grid[k]))))
            start = None
    if start is not None:
        found.append((start, float(grid[-1])))
    return found


@dataclass(frozen=True)
class MaterialAnswer:
    """One material's answer: designable or not, and at what radius or modulus.

    Attributes
    ----------
    name : str
    youngs_modulus, density : float or None
        Pa and kg/m^3, as given.
    radius : float or None
        The radius asked about, m, or the smallest radius at which the material is designable.
    designable : bool
        Designable at ``radius`` (given), or at some radius within the searched bounds.
    smallest : str
        What was searched for: ``"radius"``, ``"youngs_modulus"`` or ``""`` (all given).
    dl_over_lgb : float or None
        dl/L_gb at the answer.
    yield_strain : float or None
        The elastic-limit strain the answer honours (None: not checked).
    source : str
        Where the material's values come from (the packaged table's ``source``), or empty.
    """

    name: str
    youngs_modulus: float | None
    density: float | None
    radius: float | None
    designable: bool
    smallest: str
    dl_over_lgb: float | None
    yield_strain: float | None = None
    source: str = ""

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class Designability:
    """Where a target is designable (:func:`rodbench.designable`).

    Attributes
    ----------
    dl_over_lgb_range : (float, float) or None
        The lowest interval of dl/L_gb in which the target is designable; None when it is
        nowhere in the bounds. Its lower end is the scan's where it reaches it.
    intervals : list of (float, float)
        Every interval found (usually one: small dl/L_gb is a stiff rod that holds its shape).
    radius_over_dl : float
        Radius of the self-contact check in units of dl.
    radius_source : str
        ``"radius"`` (given in m), ``"radius_over_dl"`` (given) or ``"assumed"``
        (:data:`~rodbench.defaults.RADIUS_OVER_DL`).
    target_self_contact : bool
        The target itself passes through itself at that radius (then nothing is designable).
    bounds : (float, float)
        The dl/L_gb scanned.
    tolerance : float
        Relative tolerance of each end.
    dl : float
        The target's edge length, its units (m for the material answers).
    points : list of Point
        The scan, for the figure.
    materials : list of MaterialAnswer
        The material answers asked for.
    yield_strain : float or None
        The elastic-limit strain of the scan at ``radius_over_dl`` (None: not checked).
    reach_tolerance : float
        Eq. (7) error within which a loaded rod reaches the target (:func:`target_reach`).
    """

    dl_over_lgb_range: tuple[float, float] | None
    intervals: list[tuple[float, float]]
    radius_over_dl: float
    radius_source: str
    target_self_contact: bool
    bounds: tuple[float, float]
    tolerance: float
    dl: float
    points: list[Point] = field(repr=False)
    materials: list[MaterialAnswer] = field(default_factory=list)
    yield_strain: float | None = None
    reach_tolerance: float = EXACT_TOLERANCE

    def to_dict(self) -> dict[str, Any]:
        """What ``rodbench designable --json`` prints."""
        return {
            "dl_over_lgb_range": None if self.dl_over_lgb_range is None
            else list(self.dl_over_lgb_range),
            "intervals": [list(i) for i in self.intervals],
            "radius_over_dl": self.radius_over_dl,
            "radius_source": self.radius_source,
            "target_self_contact": self.target_self_contact,
            "bounds": list(self.bounds),
            "tolerance": self.tolerance,
            "dl": self.dl,
            "yield_strain": self.yield_strain,
            "reach_tolerance": self.reach_tolerance,
            "materials": [m.to_dict() for m in self.materials],
        }

    def __str__(self) -> str:
        if self.dl_over_lgb_range is None:
            return (f"not designable for dl/L_gb in [{self.bounds[0]:.3g}, {self.bounds[1]:.3g}]"
                    f" at r = {self.radius_over_dl:.3g} dl")
        low, high = self.dl_over_lgb_range
        span = (f"up to {high:.4g} (the smallest searched is {low:.3g})" if low <= self.bounds[0]
                else f"from {low:.4g} to {high:.4g}")
        return f"designable for dl/L_gb {span} at r = {self.radius_over_dl:.3g} dl"

    def plot(self) -> Figure:
        """Eq. (7) error of the closed-form design's loaded rod against dl/L_gb, the
        designable range shaded (like the paper's Fig. 9B)."""
        return designable_figure(self)


@dataclass(frozen=True)
class MaterialQuestion:
    """One material asked about: ``None`` where the answer is to find it (the smallest
    radius, or the smallest Young's modulus).

    Attributes
    ----------
    name : str
    youngs_modulus, density, radius : float or None
        Pa, kg/m^3 and m.
    yield_strain : float or None
        Its elastic-limit strain, a bound on every design (None: not checked).
    source : str
        Where its values come from, or empty.
    """

    name: str
    youngs_modulus: float | None
    density: float | None
    radius: float | None
    yield_strain: float | None = None
    source: str = ""


def _material_answers(shape: Shape, radius_over_dl: Callable[[float | None], float],
                      range_at: Callable[[float, float | None], tuple[float, float] | None],
                      materials: Sequence[MaterialQuestion],
                      gravity: float, margin: float, tolerance: float) -> list[MaterialAnswer]:
    """Each question: designable at the radius, or the smallest radius (E given), or the
    smallest E (radius given), within its yield strain where it has one."""
    answers = []
    target = shape.in_dl
    for asked in materials:
        name, e, rho, r, limit = (asked.name, asked.youngs_modulus, asked.density,
                                  asked.radius, asked.yield_strain)
        if rho is None:
            raise InputError(f"material {name!r}: give its density")
        if e is not None and r is not None:
            x = dl_over_lgb_from_physical(e, r, rho, shape.dl, gravity)
            ok = evaluate(target, x, radius_over_dl(r), margin, limit,
                          target_reach(shape)).designable
            answer = MaterialAnswer(name, e, rho, r, ok, "", x)
        elif e is not None:
            answer = _smallest_radius(name, e, rho, limit, shape, target, gravity, margin,
                                      tolerance)
        elif r is not None:
            found = range_at(r, limit)
            high = None if found is None else found[1]
            smallest = None if high is None else 8.0 * rho * gravity * (shape.dl / high) ** 3 / r**2
            answer = MaterialAnswer(name, smallest, rho, r, found is not None,
                                    "youngs_modulus", high)
        else:
            raise InputError(f"material {name!r}: give its Young's modulus or its radius")
        answers.append(replace(answer, yield_strain=limit, source=asked.source))
    return answers


def _smallest_radius(name: str, e: float, rho: float, yield_strain: float | None, shape: Shape,
                     target: np.ndarray, gravity: float, margin: float,
                     tolerance: float) -> MaterialAnswer:
    """The smallest radius (over :data:`~rodbench.defaults.DESIGNABLE_RADIUS_BOUNDS` dl) at
    which the material is designable: thicker is stiffer (smaller dl/L_gb, and under its own
    weight a strain that falls as ``1 / r``) but touches itself sooner."""
    reach = target_reach(shape)

    def ok(r_over_dl: float) -> bool:
        x = dl_over_lgb_from_physical(e, r_over_dl * shape.dl, rho, shape.dl, gravity)
        return evaluate(target, x, r_over_dl, margin, yield_strain, reach).designable

    found = intervals(cache(ok), DESIGNABLE_RADIUS_BOUNDS, tolerance=tolerance)
    if not found:
        return MaterialAnswer(name, e, rho, None, False, "radius", None)
    radius = found[0][0] * shape.dl
    return MaterialAnswer(name, e, rho, radius, True, "radius",
                          dl_over_lgb_from_physical(e, radius, rho, shape.dl, gravity))


def designability(shape: Shape, rod_radius_dl: float, radius_source: str,
                  asked: Sequence[MaterialQuestion], gravity: float, margin: float,
                  bounds: tuple[float, float], tolerance: float,
                  yield_strain: float | None = None) -> Designability:
    """Where the target ``shape`` is designable: the scan and bisection of :func:`intervals`
    over ``bounds`` at the radius ``rod_radius_dl`` (units of ``dl``; ``radius_source`` says
    where it comes from) within ``yield_strain`` where given, and the answer to each material
    question of ``asked``. Each ``(dl/L_gb, radius, yield strain)`` is evaluated once."""
    target_dl = shape.in_dl
    reach = target_reach(shape)
    points: dict[tuple[float, float, float | None], Point] = {}

    def at(x: float, r_dl: float, limit: float | None) -> Point:
        if (x, r_dl, limit) not in points:
            points[(x, r_dl, limit)] = evaluate(target_dl, x, r_dl, margin, limit, reach)
        return points[(x, r_dl, limit)]

    def radius_dl(r: float | None) -> float:
        return RADIUS_OVER_DL if r is None else r / shape.dl

    def range_at(r: float, limit: float | None) -> tuple[float, float] | None:
        found = intervals(lambda x: at(x, radius_dl(r), limit).designable, bounds,
                          tolerance=tolerance)
        return found[0] if found else None

    found = intervals(lambda x: at(x, rod_radius_dl, yield_strain).designable, bounds,
                      tolerance=tolerance)
    answers = _material_answers(shape, radius_dl, range_at, asked, gravity, margin, tolerance)
    scan = sorted((p for (x, r, limit), p in points.items()
                   if r == rod_radius_dl and limit == yield_strain),
                  key=lambda p: p.dl_over_lgb)
    return Designability(
        dl_over_lgb_range=found[0] if found else None,
        intervals=found,
        radius_over_dl=rod_radius_dl,
        radius_source=radius_source,
        target_self_contact=self_contact(target_dl, rod_radius_dl).found,
        bounds=bounds,
        tolerance=tolerance,
        dl=shape.dl,
        points=scan,
        materials=answers,
        yield_strain=yield_strain,
        reach_tolerance=reach,
    )


def designable_figure(answer: Designability) -> Figure:
    """The figure of :meth:`Designability.plot`: eq. (7) error against dl/L_gb (log-log), the
    designable range shaded, the points where no rod holds the target marked at the top."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    xs = np.array([p.dl_over_lgb for p in answer.points])
    errors = np.array([p.error for p in answer.points])
    finite = np.isfinite(errors)
    floor = 1e-17
    ax.loglog(xs[finite], np.maximum(errors[finite], floor), "o-", ms=3, color="k",
              label="closed-form design, loaded slowly (eq. 7)")
    top = np.max(errors[finite], initial=1.0) * 10.0
    held = np.array([p.stable for p in answer.points])
    ax.plot(xs[~held], np.full((~held).sum(), top), "x", color="tab:red",
            label="no rod holds the target")
    for k, (low, high) in enumerate(answer.intervals):
        ax.axvspan(low, high, color="tab:green", alpha=0.2,
                   label="designable" if k == 0 else None)
    ax.axhline(answer.reach_tolerance, color="0.5", ls=":", lw=1,
               label="reached (eq. 7 tolerance)")
    ax.set_xlabel("dl / L_gb")
    ax.set_ylabel("eq. 7 error")
    ax.set_title(f"{answer}", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    return fig
