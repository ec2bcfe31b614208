"""A design for the rod a person makes: the target read as a smooth curve, designed on discrete
rods clamped at the middle of their first edge, and judged by the continuous rod made from it.

With a material the target's points are samples of a smooth curve that leaves the clamp at the
first point (docs/physics.md, section 13). :func:`run_physical_design`

1. samples that curve on the coarsest of three discrete rods standing for the continuous one
   (:class:`~rodbench.model.continuum.Grid`) and runs the design pipeline on it
   (:func:`rodbench.pipeline.steps.run_design`);
2. where that design is exact for its discrete rod and the closed form made it, designs the
   two finer rods by the closed form as well and extrapolates the natural curve (Richardson,
   second order); else (a search's answer, a rod held at both ends, whose family's member may
   differ from rod to rod) keeps the coarsest rod's design, second order. A held rod's target
   on that rod ends at its own far end, within ``O(dl^2)`` of the support;
3. reads the natural curve at the target's arc lengths (more points where the target's are
   too few for the curve through them to be made as designed), and solves the continuous rod
   made from those points (:func:`rodbench.model.physical.solve_physical`): the design reaches
   its target when that rod lies within the fabrication tolerance of the target's points.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from rodbench.defaults import FABRICATION_TOLERANCE
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.reach import reaches
from rodbench.model.continuum import Grid, SmoothCurve, extrapolate, smooth_curve
from rodbench.model.geometry import turning_to_xy, xy_to_turning
from rodbench.model.physical import PhysicalRod, PhysicalSolve, levels, solve_physical
from rodbench.model.scene import Scene
from rodbench.pipeline.closed_form import check_far_end
from rodbench.pipeline.frame import Shape
from rodbench.pipeline.options import EXACT_TOLERANCE, DesignOptions
from rodbench.pipeline.result import DesignResult
from rodbench.pipeline.steps import DesignRequest, run_design
from rodbench.pipeline.strain import limit_strain
from rodbench.pipeline.verdict import details_of, joined, miss_words, reason_of, worded

MORE_POINTS = (2, 4)
"""The factors by which the natural shape's points are multiplied where the target's are too
few for the curve through them to sag onto the target."""


@dataclass(frozen=True)
class PhysicalTarget:
    """The target as the rod a person makes.

    Attributes
    ----------
    curve : SmoothCurve
        The smooth curve through the target's points, from the clamp.
    lgb : float
        The rod's gravito-bending length ``L_gb`` (paper eq. 5), the target's units.
    scene : Scene or None
        The scene for the target's nodes (as :class:`~rodbench.model.physical.PhysicalRod`
        takes it).
    fabrication_tolerance : float
        Largest distance over ``L`` of the made rod from the target that reaches it.
    """

    curve: SmoothCurve
    lgb: float
    scene: Scene | None
    fabrication_tolerance: float = FABRICATION_TOLERANCE

    def rod(self, natural: SmoothCurve, shape: Shape, every: int = 1) -> PhysicalRod:
        """The continuous rod made with the natural curve ``natural``, read (as
        :func:`rodbench.forward` reads a natural shape) at its own arc lengths of every
        ``every``-th point: those the target's points stand for."""
        return PhysicalRod(natural, shape.origin, self.lgb, self.scene, shape.dl,
                           natural.s[::every])


def grid_shape(curve: SmoothCurve, grid: Grid, clamp_point: np.ndarray, name: str) -> Shape:
    """The discrete rod ``grid`` sampling ``curve``, as a :class:`Shape` in the curve's units:
    its node 0 half an edge inside the clamp, its edges at the curve's tangent angles at their
    midpoints."""
    theta0, turning = grid.turning(curve)
    origin = grid.node_zero(clamp_point, theta0)
    return Shape(xy=turning_to_xy(turning, theta0, grid.dl, (float(origin[0]), float(origin[1]))),
                 origin=origin, theta0=theta0, turning=turning, dl=grid.dl, name=name,
                 rod_length=grid.length)


def _natural_at(natural_turning: np.ndarray, frame: Shape, grid: Grid, clamp_point: np.ndarray,
                s: np.ndarray) -> np.ndarray:
    """The natural curve of a grid's design at arc lengths ``s``."""
    nodes = turning_to_xy(natural_turning, frame.theta0, grid.dl,
                          (float(frame.origin[0]), float(frame.origin[1])))
    return grid.read(nodes, clamp_point, frame.theta0, s)


def _grid_request(request: DesignRequest, target: PhysicalTarget, grid: Grid) -> DesignRequest:
    shape = request.shape
    frame = grid_shape(target.curve, grid, shape.origin, shape.name)
    made = target.rod(target.curve, shape)
    scene = made.scene_on(grid, frame.theta0)
    if request.held:  # the grid's target ends where its support is: the true one to O(dl^2)
        end = (frame.xy[-1] - frame.origin) / ((grid.n_nodes - 1) * grid.dl)
        angle = frame.theta0 + float(np.sum(frame.turning))
        scene = replace(scene, far_end=(float(end[0]), float(end[1]), *(
            (angle,) if scene.support == "clamped-clamped" else ())))
    return replace(request, shape=frame, dl_over_lgb=made.dl_over_lgb(grid), scene=scene,
                   yield_strain=None)


def _extrapolated_natural(request: DesignRequest, target: PhysicalTarget, grids: list[Grid],
                          coarse: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The natural curve at ``s`` extrapolated from the closed-form designs of the two finer
    grids (the coarsest's design ``coarse`` already at ``s``)."""
    read = [coarse]
    for grid in grids[1:]:
        posed = _grid_request(request, target, grid)
        inverse = natural_from_turning(posed.shape.turning, posed.dl_over_lgb,
                                       posed.shape.theta0, scene=posed.scene)
        read.append(_natural_at(inverse.natural, posed.shape, grid, request.shape.origin, s))
    return extrapolate(read[1], read[2], grids[1].dl / grids[2].dl)


def _samples(curve: SmoothCurve, factor: int) -> np.ndarray:
    """Arc lengths of the target's points, each interval cut into ``factor``."""
    steps = np.arange((curve.s.size - 1) * factor + 1) / factor
    return np.interp(steps, np.arange(curve.s.size), curve.s)


def run_physical_design(request: DesignRequest, options: DesignOptions,
                        target: PhysicalTarget) -> DesignResult:
    """The design of ``request`` for the rod a person makes (this module's docstring).

    Raises
    ------
    InputError
        A rod held at both ends whose target ends further than the fabrication tolerance
        from the far support.
    """
    shape = request.shape
    if request.held:
        check_far_end(shape, request.scene, target.fabrication_tolerance)
    grids = [Grid(n, target.curve.length, target.scene is not None
                  and target.scene.support == "clamped-clamped")
             for n in levels(shape.n_nodes)]
    posed = _grid_request(request, target, grids[0])
    discrete = run_design(posed, options)
    exact = (discrete.reached and discrete.error <= EXACT_TOLERANCE and not request.held
             and request.space is None and discrete.solver in ("gauss-newton", "statics"))
    made = None
    for factor in (1, *MORE_POINTS):
        s = _samples(target.curve, factor)
        natural = _natural_at(discrete.natural_turning, posed.shape, grids[0], shape.origin, s)
        if exact:
            natural = _extrapolated_natural(request, target, grids, natural, s)
        try:
            solved = solve_physical(target.rod(smooth_curve(natural), shape, factor))
        except InputError:  # the curve turns by half a turn within an edge of a finer rod
            if exact or discrete.closed_form.natural_turning is None:
                raise
            discrete = _closed_form_instead(discrete)
            natural = _natural_at(discrete.natural_turning, posed.shape, grids[0],
                                  shape.origin, s)
            solved = solve_physical(target.rod(smooth_curve(natural), shape, factor))
        made = (natural, solved, factor)
        if not exact or _distances(solved.xy, shape).max() <= target.fabrication_tolerance:
            break
    natural, solved, factor = made
    if not exact:
        discrete, natural, solved, factor = _closer_of_closed_form(
            discrete, (natural, solved, factor), target, posed.shape, grids[0], shape)
    closed = discrete.closed_form
    closed = replace(closed, natural_xy=grids[0].read(
        closed.natural_xy, shape.origin, posed.shape.theta0, target.curve.s))
    made_rod = _as_made(replace(discrete, closed_form=closed), shape, target, natural, solved,
                        factor, exact)
    return limit_strain(made_rod, request.radius, request.yield_strain, request.scene)


def _closer_of_closed_form(discrete: DesignResult, made: tuple[np.ndarray, PhysicalSolve, int],
                           target: PhysicalTarget, frame: Shape, grid: Grid, shape: Shape
                           ) -> tuple[DesignResult, np.ndarray, PhysicalSolve, int]:
    """A search's design and its made rod ``made`` (natural points, solve, factor), or the
    closed form's where its made rod lands closer to the target: the coarsest rod's search
    is not refined for the finer ones, and near a fold they can settle elsewhere."""
    turning = discrete.closed_form.natural_turning
    solved = made[1]
    if turning is None or np.array_equal(turning, discrete.natural_turning):
        return (discrete, *made)
    s = _samples(target.curve, 1)
    other_natural = _natural_at(turning, frame, grid, shape.origin, s)
    try:
        other = solve_physical(target.rod(smooth_curve(other_natural), shape))
    except InputError:
        return (discrete, *made)
    miss, other_miss = (_distances(x.xy, shape).max() for x in (solved, other))
    if not other.ok or (solved.ok and miss <= other_miss):
        return (discrete, *made)
    note = (f"the made rod of the search's design lands {miss:.3g} L from the target, the "
            f"closed form's {other_miss:.3g} L: answered the closed form")
    return (replace(discrete, natural_turning=turning, verdict=joined(discrete.verdict, note)),
            other_natural, other, 1)


def _closed_form_instead(discrete: DesignResult) -> DesignResult:
    """The coarsest rod's design with the closed form's natural shape in place of a search's
    whose curve the finer rods cannot take (it turns by half a turn within one of their
    edges), and the sentence that says so."""
    note = ("the search's design turns by more than half a turn within an edge of the finer "
            "rods that stand for the made rod, so it cannot be made: answered the closed form")
    return replace(discrete, natural_turning=discrete.closed_form.natural_turning,
                   verdict=joined(discrete.verdict, note))


def _as_made(discrete: DesignResult, shape: Shape, target: PhysicalTarget, natural: np.ndarray,
             solved: PhysicalSolve, factor: int, extrapolated: bool) -> DesignResult:
    """The grid's design turned into the made rod's: the natural points, the continuous rod's
    sag at the target's points, and the verdict by the fabrication tolerance."""
    deformed = solved.xy
    distances = _distances(deformed, shape)
    deviation = float(distances.max())
    reached = reaches(deviation, target.fabrication_tolerance, solved.ok)
    verdict = discrete.verdict
    if not reached:
        if not solved.ok:
            reason, why = "its forward solve failed", solved.message
        elif discrete.verdict:
            reason = reason_of(discrete.verdict)
            why = f"on the discrete rod, {details_of(discrete.verdict)}"
        elif extrapolated:
            reason = "the discretisation error"
            why = (f"its discrete rods are exact; the made rod's estimated discretisation "
                   f"error is {solved.discretisation_error:.2g} L")
        else:
            reason = why = "the search's design on the coarsest rod, not refined"
        verdict = worded(f"the made rod {miss_words(deviation, shape.length)}: {reason}",
                         f"fabrication tolerance {target.fabrication_tolerance:.3g} L: {why}")
    if factor > 1:
        verdict = joined(verdict, f"the natural shape is written at {natural.shape[0]} points, "
                         f"{factor} to each of the target's edges, for the curve through them "
                         "to sag onto the target",
                         f"the natural shape is written at {natural.shape[0]} points")
    return replace(
        discrete,
        natural_xy=natural,
        deformed=deformed,
        target=shape.xy,
        natural_turning=xy_to_turning(natural)[1],
        target_turning=shape.turning,
        deformed_turning=xy_to_turning(deformed)[1],
        dl_over_lgb=shape.dl / target.lgb,
        error=float(distances.mean()),
        max_deviation=deviation,
        length=shape.length,
        reached=reached,
        tolerance=target.fabrication_tolerance,
        verdict=verdict,
        physical={
            "discretisation_error": solved.discretisation_error,
            "discretisation_error_units": solved.discretisation_error * shape.length,
            "fabrication_tolerance": target.fabrication_tolerance,
            "rod_nodes": list(solved.n_nodes),
            "extrapolated": extrapolated,
            "natural_points": int(natural.shape[0]),
        },
    )


def _distances(xy: np.ndarray, shape: Shape) -> np.ndarray:
    """Each point's distance from the target's, over the rod's length ``L`` (the mean is
    paper eq. 7, the largest the deviation)."""
    return np.hypot(*(xy - shape.xy).T) / shape.length


def design_made_rod(request: DesignRequest, options: DesignOptions, lgb: float,
                    tolerance: float, clamp_angle: float | None) -> DesignResult:
    """A design with a material, for the rod a person makes (:func:`run_physical_design`): the
    target's points (as given, fitted or resampled) read as samples of its smooth curve,
    leaving the clamp at ``clamp_angle`` where given. ``lgb`` is the rod's gravito-bending
    length and ``tolerance`` the fabrication tolerance over ``L``."""
    if request.space is not None and request.space.startswith("magnetisation"):
        raise InputError("the magnetisation space designs the discrete rod: give dl_over_lgb "
                         "and the magnetoelastic_number's field (the made rod's reading of a "
                         "designed magnetisation is not there yet)")
    made = PhysicalTarget(smooth_curve(request.shape.xy, clamp_angle), lgb, request.scene,
                          tolerance)
    return run_physical_design(request, options, made)
