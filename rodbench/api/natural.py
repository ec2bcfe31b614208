"""``rodbench.design``: the natural shape that sags under gravity into a target shape.

The API's part of a design: it reads the target (a CSV path or an array), fits or resamples
it, reads the material and the scene in the user's units and makes one call into the design
pipeline (:func:`~rodbench.pipeline.steps.run_design`, or with a material
:func:`~rodbench.pipeline.physical.design_made_rod`), which answers in the target's units.
"""

from __future__ import annotations

from rodbench.api.material import RodLike, as_rod, contact_radius, resolve_dl_over_lgb
from rodbench.api.scenes import SceneLike, resolve_scene
from rodbench.api.shapes import (
    SAMPLE_SPREAD,
    ShapeSource,
    load_points,
    load_shape,
    physical_shape,
    shape_from_fit,
)
from rodbench.defaults import MARGIN
from rodbench.errors import InputError
from rodbench.inverse.held import CRITERIA
from rodbench.inverse.measured import fit_measured
from rodbench.inverse.reach import given_precision
from rodbench.model.geometry import SPACING_RTOL, edge_lengths, spacing_spread
from rodbench.pipeline.options import design_options
from rodbench.pipeline.physical import FABRICATION_TOLERANCE, design_made_rod
from rodbench.pipeline.result import DesignResult
from rodbench.pipeline.steps import DesignRequest, run_design
from rodbench.pipeline.thickness import (
    THICKNESS_SPACE,
    ThicknessDesign,
    thickness_design,
    thickness_material,
)
from rodbench.validation import check_real


def design(
    target: ShapeSource,
    *,
    dl_over_lgb: float | None = None,
    rod: RodLike | None = None,
    solver: str = "auto",
    noise: float | str | None = None,
    margin: float = MARGIN,
    budget_evals: int | None = None,
    budget_work: float | None = None,
    time_limit: float | None = None,
    seed: int = 0,
    resample: int | None = None,
    n_nodes: int | None = None,
    length: float | None = None,
    clamp_point: tuple[float, float] | None = None,
    clamp_angle: float | None = None,
    radius_over_dl: float | None = None,
    scene: SceneLike | None = None,
    criterion: str = "least-stress",
    space: str | None = None,
    natural: ShapeSource | None = None,
    radius_range: tuple[float, float] | None = None,
    fabrication_tolerance: float = FABRICATION_TOLERANCE,
) -> DesignResult | ThicknessDesign:
    """The natural shape whose static equilibrium under gravity is the target shape.

    The target's points are observations of the rod (:func:`rodbench.inverse.measured.
    fit_measured`): points about one edge apart are matched node to node, a dense or irregular
    polyline by each point's distance to the rod's curve, with the clamp, the length and the
    noise fitted or estimated unless given (an exactly equally spaced target is used as it
    is). Where the closed-form design holds the fitted shape and the rod loaded slowly from it
    reaches the shape, Gauss-Newton from the closed form designs it to round-off; where no rod
    holds it, or the loaded rod settles on another branch, ``closest-stable`` finds the
    closest design that reaches a stable shape with the stiffness ``margin``. The result's
    ``verdict`` says by how much and why the design misses the target, when it does, and where
    its natural or deformed shape passes through itself (``natural_self_contact``,
    ``deformed_self_contact``); where the radius is known (a ``rod``, or ``radius_over_dl``)
    and it does, the answer is the closest design found free of self-contact
    (:func:`rodbench.pipeline.steps.settle_contact`, docs/physics.md, section 11).

    Parameters
    ----------
    target : path or array_like, shape (M, 2)
        Target deformed shape: a CSV file with header ``x,y`` or point coordinates from the
        clamped end to the free end.
    dl_over_lgb : float, optional
        Edge length over the gravito-bending length (paper eq. 5).
    rod : Rod or mapping, optional
        The rod's material instead of ``dl_over_lgb`` (a :class:`~rodbench.Rod` or a mapping
        of its fields); the edge length is read from the target, in metres.
    solver : str, default "auto"
        A registered solver (``rodbench list solvers``), or ``SOLVER:PRESET`` for a preset
        written by ``rodbench tune``; ``"auto"``:
        :data:`~rodbench.pipeline.solver_choice.AUTO_SOLVER` where a rod holds the target and
        the loaded rod reaches it, :data:`~rodbench.pipeline.solver_choice.INFEASIBLE_SOLVER`
        elsewhere.
    noise : float or "auto", optional
        Standard deviation of the measurement noise on each coordinate, in the target's units.
        Stated, the fit's regularisation weight follows the discrepancy principle; not stated
        (or ``"auto"``), generalised cross-validation chooses it and estimates the noise. With
        ``resample`` it goes to a solver with a ``noise`` parameter instead.
    margin : float, default 0.01
        Relative change of Young's modulus, both ways, under which the design must still hold
        (converged, stable and within 0.02 L of its nominal shape): ``closest-stable`` searches
        for such a design; ``holds_margin`` says whether the answer holds, ``margin_error``
        how far from the target it gets there.
    budget_evals : int, optional
        Largest number of forward solves.
    budget_work : float, optional
        Largest work in full-rod solves (a solve of an n-node sub-rod counts n/N).
    time_limit : float, optional
        Wall-time budget in seconds; :data:`~rodbench.defaults.DESIGN_TIME_LIMIT_S` when no
        budget is given.
    seed : int, default 0
        Seed of randomised solvers.
    resample : int, optional
        Resample the polyline to this many equally spaced nodes instead of fitting it (node 0
        and the first edge are then the clamp).
    n_nodes : int, optional
        Nodes of the rod; default one per point, 101 past 1001 points (at most 3001).
    length : float, optional
        Rod length, the target's units; fitted when not given.
    clamp_point : (float, float), optional
        Clamp position, the target's units; fitted when not given (never read off the first
        noisy point).
    clamp_angle : float, optional
        Clamp angle in radians; fitted when not given.
    radius_over_dl : float, optional
        Rod radius over the edge length for the self-contact check where the material is
        ``dl_over_lgb``; without it the check assumes
        :data:`~rodbench.defaults.RADIUS_OVER_DL` and only reports. A ``rod`` has its radius.
    scene : Scene or mapping, optional
        Loads and a profile beyond the rod's own weight (docs/physics.md, section 10), as for
        :func:`rodbench.forward`; a profile has one value per node of the rod (``n_nodes``'s,
        else the target's: another number is refused). ``"auto"`` runs
        :data:`~rodbench.pipeline.solver_choice.SCENE_SOLVER` in a scene. With ``far_end``
        the rod is held at both ends and its exact designs form a family (docs/physics.md,
        section 10).
    criterion : {"least-stress", "straightest"}
        How a rod held at both ends picks its design in that family: the least sum of squared
        bending moments once assembled, or the natural shape closest to straight (the least
        sum of squared natural curvatures); the result's ``held`` says which and the
        reaction chosen.
    space : str, optional
        A design space the natural shape must lie in (:func:`rodbench.benchmark.space.
        parse_space`): ``"arcs:K"``, K circular arcs, or ``"spline:K"``, a natural curvature
        spline through K values (docs/physics.md, section 12); ``solver="auto"`` then runs
        ``space-lm``, and every whole-vector solver searches the space. Self-contact is
        reported there, not avoided (a design clear of itself would leave the space).
        ``"thickness"``: a radius per edge of a rod of one material on a given natural shape,
        by the bottom-up moment balance (docs/physics.md, section 12); the target in metres,
        ``rod`` a mapping of ``youngs_modulus``, ``density`` (and ``gravity``) without a
        radius, and the answer a :class:`~rodbench.pipeline.thickness.ThicknessDesign`.
    natural : path or array_like, shape (N, 2), optional
        With ``space="thickness"``: the natural shape (only its turning angles count);
        straight when not given.
    radius_range : (r_min, r_max), optional
        With ``space="thickness"``: bounds on every edge's radius, m.
    fabrication_tolerance : float, default 1e-3
        With ``rod``: the largest distance, over ``L``, of the made rod from the target within
        which the design reaches it. A design with the rod's material is for the rod a person
        makes (:mod:`rodbench.pipeline.physical`): the target's points are samples of a smooth
        curve from the clamp, the natural points are that of the curve to make, and
        ``reached``, ``error`` and the verdict are the continuous rod's, solved to second order
        and extrapolated (its ``discretisation_error`` in the result).

    Returns
    -------
    DesignResult or ThicknessDesign
        The natural shape in the target's units and frame, its deformed shape, the errors
        (paper eq. 7) and flags, ``to_dict()`` and ``plot()``; for ``space="thickness"`` the
        radius per edge.

    Raises
    ------
    InputError
        Bad target, material or option, in the sentence ``rodbench design`` prints.

    Examples
    --------
    A 20-node rod sagging under gravity; the design recovers its natural shape:

    >>> import numpy as np
    >>> from rodbench import design, forward, turning_to_xy
    >>> natural = turning_to_xy(0.3 * np.sin(np.linspace(0.0, 3.0, 18)), theta0=0.4, dl=0.01)
    >>> target = forward(natural, dl_over_lgb=0.15).xy
    >>> result = design(target, dl_over_lgb=0.15)
    >>> result.solver, result.stable_target, result.reached, result.verdict
    ('gauss-newton', True, True, '')
    >>> bool(result.error < 1e-12)
    True
    >>> bool(np.abs(result.natural_xy - natural).max() < 1e-12)
    True
    """
    if space == THICKNESS_SPACE:
        return _thickness(target, rod, resample, natural, radius_range,
                          given={"dl_over_lgb": dl_over_lgb, "scene": scene, "n_nodes": n_nodes,
                                 "length": length, "clamp_point": clamp_point,
                                 "clamp_angle": clamp_angle, "noise": noise,
                                 "radius_over_dl": radius_over_dl,
                                 "solver": None if solver == "auto" else solver})
    for name, value in (("natural", natural), ("radius_range", radius_range)):
        if value is not None:
            raise InputError(f"{name} goes with space='thickness' (--space thickness)")
    options = design_options(solver, noise, margin, budget_evals, budget_work, time_limit, seed)
    if criterion not in CRITERIA:
        raise InputError(f"criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")
    points, fit = load_points(target), None
    samples = (rod is not None and resample is None and noise is None and length is None
               and clamp_point is None and n_nodes in (None, len(points))
               and spacing_spread(edge_lengths(points)) <= SAMPLE_SPREAD)
    if samples:
        shape = physical_shape(target)[0]
    elif resample is None:
        fit = fit_measured(points, n_nodes=n_nodes, length=length,
                           clamp_point=clamp_point, clamp_angle=clamp_angle,
                           noise=None if options.noise == "auto" else options.noise)
        shape = shape_from_fit(fit, target)
    else:
        shape = load_shape(target, resample)
    request = DesignRequest(
        shape=shape,
        dl_over_lgb=resolve_dl_over_lgb(dl_over_lgb, rod, shape.dl, shape.length),
        scene=resolve_scene(scene, None if rod is None else as_rod(rod), shape),
        radius=contact_radius(rod, radius_over_dl, shape.dl),
        fit=fit,
        criterion=criterion,
        space=space,
        resampled=resample is not None, precision=given_precision(points),
        yield_strain=None if rod is None else as_rod(rod).yield_strain,
    )
    if rod is None:
        return run_design(request, options)
    tolerance = check_real("fabrication_tolerance", fabrication_tolerance, "positive")
    return design_made_rod(request, options, as_rod(rod).gravito_bending_length, tolerance,
                           clamp_angle)


def _thickness(target: ShapeSource, rod: RodLike | None, resample: int | None,
               natural: ShapeSource | None, radius_range: tuple[float, float] | None,
               given: dict[str, object]) -> ThicknessDesign:
    """``space="thickness"``: the material read from ``rod`` (no radius: the radius is the
    answer), the shapes loaded, and the one call into the pipeline. Options that do not apply
    (``given``, where not None) are refused."""
    youngs_modulus, density, gravity = thickness_material(rod, given)
    points = load_points(target)
    if resample is None and SPACING_RTOL < spacing_spread(edge_lengths(points)) <= SAMPLE_SPREAD:
        resample = len(points)  # samples of a smooth curve: equally spaced for the discrete rod
    shape = load_shape(target, resample)
    turning = None
    if natural is not None:
        turning = load_shape(natural, resample).turning
        if turning.size != shape.turning.size:
            raise InputError(f"the natural shape has {turning.size + 2} nodes and the target "
                             f"{shape.n_nodes}; give both with one number of nodes")
    return thickness_design(shape, turning, youngs_modulus, density, gravity, radius_range)
