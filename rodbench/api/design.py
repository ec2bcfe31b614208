"""``rodbench.design``: the natural shape that sags under gravity into a target shape.

The function behind ``rodbench design``. It reads the target (a CSV path or an array), puts it
in the models' frame (units of ``dl``, node 0 at the origin), runs a registered solver on it
through the counted objective, and returns the design in the target's units and frame as a
:class:`DesignResult`. Its steps are small functions so that options slot in: checking
(:func:`_options`), loading the closed-form design (:func:`_closed_form`), choosing the solver
(:func:`_resolve_solver`) and its parameters (:func:`_solver_params`), measuring the design
(:func:`_measure`) and saying why it misses the target, when it does (:func:`_verdict`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from rodbench.api.material import RodLike, as_rod, resolve_dl_over_lgb
from rodbench.api.scenes import SCENE_SOLVER, SceneLike, resolve_scene, scene_nodes
from rodbench.api.self_contact import DesignContact, contact_radius, settle_contact
from rodbench.api.shapes import Shape, ShapeSource, load_points, load_shape, shape_from_fit
from rodbench.api.space_design import SPACE_SOLVER, space_summary
from rodbench.benchmark.presets import resolve_preset
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult, available_solver, registry, run_solver
from rodbench.benchmark.space import parse_space
from rodbench.defaults import DESIGN_TIME_LIMIT_S, MARGIN
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.inverse.held import (
    CRITERIA,
    FAR_END_TOL,
    HeldDesign,
    design_held,
    far_end_miss,
)
from rodbench.inverse.margin import assess_margin, perturbed_dl_over_lgb
from rodbench.inverse.measured import MeasuredFit, fit_measured
from rodbench.inverse.regularisation import estimate_noise
from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import error_eq7, max_deviation
from rodbench.model.scene_static import solve_scene
from rodbench.validation import check_budgets, check_count, check_real

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

AUTO_SOLVER = "gauss-newton"
"""What ``solver="auto"`` runs where the closed-form design holds the (fitted) target and the
rod loaded slowly from it reaches the target: Levenberg-Marquardt with the exact Jacobian from
the closed-form start, round-off accuracy in a few forward solves (on a resampled polyline it
also smooths to the noise level it estimates). Elsewhere ``auto`` runs
:data:`INFEASIBLE_SOLVER`."""
INFEASIBLE_SOLVER = "closest-stable"
"""What ``solver="auto"`` runs where no rod holds the target, or where the closed-form design
holds it but the loaded rod settles on another branch (docs/physics.md, section 7): the
closest design whose loaded path reaches a stable shape with the stiffness margin."""
EXACT_TOLERANCE = 1e-9
"""Eq. (7) error within which a design reaches an exact (noise-free) target."""
NOISE_TOLERANCE = 2.0
"""A measured target's tolerance in units of its noise ``sigma`` (per coordinate, over ``L``):
points off the rod by ``sigma`` per coordinate lie ``sqrt(pi / 2) sigma = 1.25 sigma`` from it on
average (eq. 7), so a design within twice the noise is one the points cannot tell from exact."""
UNITS_HINT_DL_OVER_LGB = 1.0
"""``dl / L_gb`` above which the verdict asks whether the shape's units are the material's: a
rod whose every edge is longer than its gravito-bending length holds almost no shape but a
hanging one (docs/physics.md, section 2)."""


@dataclass(frozen=True)
class DesignOptions:
    """The checked options of one design run (see :func:`design` for their meaning)."""

    solver: str | None
    label: str
    preset: dict[str, Any]
    noise: float | str | None
    margin: float
    budget_evals: int | None
    budget_work: float | None
    time_limit: float | None
    seed: int


@dataclass(frozen=True)
class ClosedForm:
    """The closed-form design of a target (docs/physics.md, section 4) and where the rod
    loaded slowly from its natural state settles (the branch, docs/physics.md, section 7).

    Attributes
    ----------
    natural_xy : ndarray, shape (N, 2)
        The natural shape for which the target is an equilibrium, in the target's units and
        frame.
    stable : bool
        That equilibrium is stable (every LDL^T pivot of the Hessian positive).
    smallest_pivot : float
        The smallest pivot, units of ``EI / dl``.
    reached : bool
        The forward solve of the natural shape (loaded slowly from zero gravity) converges to
        the target: eq. (7) error within the target's tolerance.
    distance : float
        Largest node distance between that forward solve and the target, over ``L``.
    length : float
        Rod length ``L``, the target's units.
    """

    natural_xy: np.ndarray
    stable: bool
    smallest_pivot: float
    reached: bool
    distance: float
    length: float

    @property
    def note(self) -> str:
        """The sentence on a stable target the loaded rod does not reach; empty otherwise."""
        if not self.stable or self.reached:
            return ""
        return (f"the closed-form design holds the target if placed in it by hand; left to sag "
                f"from its natural shape it settles {self.distance * self.length:.3g} away in "
                f"the target's units ({self.distance:.3g} L)")

    def to_dict(self) -> dict[str, Any]:
        return {
            "stable": self.stable,
            "smallest_pivot": self.smallest_pivot,
            "reached": self.reached,
            "distance": self.distance,
            "distance_units": self.distance * self.length,
            "note": self.note,
        }


@dataclass(frozen=True, repr=False)
class DesignResult:
    """A natural shape designed for a target, in the target's units and frame.

    Attributes
    ----------
    natural_xy : ndarray, shape (N, 2)
        The design: the natural (undeformed) shape, same node 0 and clamped first edge as the
        target.
    deformed : ndarray, shape (N, 2)
        The design's static equilibrium under gravity, to compare with ``target``.
    target : ndarray, shape (N, 2)
        The target as designed for (after resampling).
    natural_turning : ndarray, shape (N-2,)
        The design's natural turning angles, radians.
    target_turning : ndarray, shape (N-2,)
        The target's turning angles, radians.
    deformed_turning : ndarray, shape (N-2,)
        The deformed design's turning angles, radians.
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    error : float
        Paper eq. (7) between the deformed design and the target, over the rod length.
    max_deviation : float
        Largest node distance between them, over the rod length.
    length : float
        The rod length ``L``, the target's units.
    stable_target : bool
        Some natural shape holds the target as a stable equilibrium (the closed form's
        certificate, docs/physics.md, section 4). When false the design is the closest one found.
    reached : bool
        The design, loaded slowly from its natural state (the forward solve), settles on the
        target: a converged equilibrium within ``tolerance`` (eq. 7). A stable target need not
        be reached: the loaded rod can settle on another branch.
    tolerance : float
        Eq. (7) error within which the design counts as reaching the target:
        :data:`EXACT_TOLERANCE` for an exact target, :data:`NOISE_TOLERANCE` times the noise
        (over ``L``) for a measured one.
    closed_form : ClosedForm
        The closed-form design and where its loaded rod settles; ``closed_form.note`` is the
        sentence on a stable target that it does not reach.
    verdict : str
        Empty when the design reaches the target; else how far it misses (in the target's
        units and over ``L``) and why: no rod holds the target, the loaded rod does not reach
        it, the budget was spent, or the solver stopped short (:func:`_verdict`).
    margin : float
        The relative change of Young's modulus asked for (``dl_over_lgb`` scales as
        ``E^(-1/3)``).
    margin_held : bool
        The design's forward solve (the loading branch from the natural shape) is a
        converged, stable equilibrium at the nominal modulus and at ``E (1 - margin)`` and
        ``E (1 + margin)``.
    margin_error : float
        The largest eq. (7) error against the target over those moduli: near ``error`` when
        the design stays on its branch, far above it when the rod snaps to another shape.
    measurement : dict
        How the target's points were fitted as measurements
        (:func:`rodbench.inverse.measured.fit_measured`): ``noise`` (per coordinate, the
        target's units) and ``noise_estimated``, ``clamp_point``, ``clamp_angle`` and
        ``clamp_fitted``, ``node_to_node`` and the regularisation weight ``alpha``; empty for a
        resampled target.
    held : dict
        For a rod held at both ends (docs/physics.md, section 10): ``family_dimension`` (3
        clamped, 2 pinned), the ``criterion`` used, the ``reaction`` chosen (the far
        support's force ``reaction``, units ``EI / dl^2``, ``moment`` where clamped, the
        criterion's ``value``, whether it is ``stable``, ``reached`` and ``margin_held``),
        ``members_tried`` and the ``members`` reported (each criterion's best kept member);
        empty otherwise.
    contact : DesignContact
        Where the natural, the deformed and the target shape pass through themselves at the
        rod's radius (:mod:`rodbench.api.self_contact`, docs/physics.md, section 11).
    space : dict
        For a design in a design space (``space=``): ``space``, its ``parameters`` by name
        and, for ``arcs:K``, ``arcs`` (each arc's start, length, curvature and radius in the
        target's units; :mod:`rodbench.api.space_design`); empty otherwise.
    n_evals : int
        Forward solves the solver used.
    wall_time_s : float
        Wall time of the solve, seconds.
    solver : str
        Registered name of the solver that ran.
    status : str
        ``"done"``, or ``"budget"`` when the budget stopped the solver (its best design is
        then the answer).
    message : str
        The solver's notes (e.g. that no rod holds the target); empty when none.
    """

    natural_xy: np.ndarray
    deformed: np.ndarray
    target: np.ndarray
    natural_turning: np.ndarray
    target_turning: np.ndarray
    deformed_turning: np.ndarray
    dl_over_lgb: float
    error: float
    max_deviation: float
    length: float
    stable_target: bool
    reached: bool
    tolerance: float
    closed_form: ClosedForm
    verdict: str
    margin: float
    margin_held: bool
    margin_error: float
    n_evals: int
    wall_time_s: float
    solver: str
    status: str
    message: str
    measurement: dict[str, Any] = field(default_factory=dict)
    contact: DesignContact | None = None
    held: dict[str, Any] = field(default_factory=dict)
    space: dict[str, Any] = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return self.target.shape[0]

    @property
    def natural_self_contact(self) -> bool:
        """The natural shape passes through itself at the rod's radius."""
        return self.contact is not None and self.contact.natural.found

    @property
    def deformed_self_contact(self) -> bool:
        """The deformed shape passes through itself at the rod's radius."""
        return self.contact is not None and self.contact.deformed.found

    def to_dict(self) -> dict[str, Any]:
        """The summary that ``rodbench design --json`` prints, as plain Python values."""
        return {
            "solver": self.solver,
            "status": self.status,
            "n_nodes": self.n_nodes,
            "dl_over_lgb": self.dl_over_lgb,
            "error": self.error,
            "max_deviation": self.max_deviation,
            "length": self.length,
            "stable_target": self.stable_target,
            "reached": self.reached,
            "reach_distance": None if self.reached else self.max_deviation,
            "reach_distance_units": None if self.reached else self.max_deviation * self.length,
            "tolerance": self.tolerance,
            "closed_form": self.closed_form.to_dict(),
            "verdict": self.verdict,
            "margin": self.margin,
            "margin_held": self.margin_held,
            "margin_error": self.margin_error,
            "n_evals": self.n_evals,
            "wall_time_s": self.wall_time_s,
            "message": self.message,
            **self.measurement,
            **({"held": self.held} if self.held else {}),
            **({} if self.contact is None else self.contact.to_dict()),
            **self.space,
        }

    def __repr__(self) -> str:
        return f"DesignResult({self})"

    def __str__(self) -> str:
        return (
            f"{self.n_nodes} nodes, dl/L_gb = {self.dl_over_lgb:.4g}, solver {self.solver}, "
            f"error {self.error:.3g} (eq. 7), max deviation {self.max_deviation:.3g} L, "
            f"{self.n_evals} forward solves, {self.wall_time_s:.3g} s"
        )

    def plot(self, ax: Axes | Sequence[Axes] | None = None) -> Figure:
        """The figure of ``rodbench design --plot``: shapes and turning angles along the rod.

        Parameters
        ----------
        ax : Axes or pair of Axes, optional
            Where to draw: one Axes gets the shapes, a pair the shapes and the turning angles;
            without one, a new two-panel figure.

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on (save it with ``savefig``).
        """
        from rodbench.api.figures import design_figure

        return design_figure(self, ax)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(
        value, bool
    )


def _options(
    solver: str, noise: float | str | None, margin: float, budget_evals: int | None,
    budget_work: float | None, time_limit: float | None, seed: int,
) -> DesignOptions:
    """Check the options; an unknown or unavailable solver or preset is an :class:`InputError`.

    With no budget at all the design gets :data:`~rodbench.defaults.DESIGN_TIME_LIMIT_S` seconds.
    """
    budget_evals, budget_work, time_limit = check_budgets(budget_evals, budget_work, time_limit)
    if (budget_evals, budget_work, time_limit) == (None, None, None):
        time_limit = DESIGN_TIME_LIMIT_S
    seed = check_count("seed", seed, 0)
    if not (_is_number(margin) and 0.0 <= margin < 1.0):
        raise InputError(f"margin must be a number from 0 up to (not including) 1, got {margin}")
    if noise is not None and noise != "auto":
        noise = check_real("noise", noise, "nonnegative")
    if solver == "auto":
        return DesignOptions(None, "auto", {}, noise, float(margin), budget_evals, budget_work,
                             time_limit, seed)
    name, preset = resolve_preset(solver)
    available_solver(name)
    return DesignOptions(name, solver, dict(preset["params"]) if preset else {}, noise,
                         float(margin), budget_evals, budget_work, time_limit, seed)


def _resolve_solver(options: DesignOptions, closed_form: ClosedForm,
                    in_space: bool = False) -> DesignOptions:
    """``auto`` made concrete: in a design space :data:`~rodbench.api.space_design.SPACE_SOLVER`;
    else :data:`AUTO_SOLVER` where the closed-form design holds the target and its loaded rod
    reaches it, else :data:`INFEASIBLE_SOLVER`."""
    if options.solver is not None:
        return options
    if in_space:
        name = SPACE_SOLVER
    else:
        name = AUTO_SOLVER if closed_form.stable and closed_form.reached else INFEASIBLE_SOLVER
    available_solver(name)
    return replace(options, solver=name, label=name)


def _tolerance(options: DesignOptions, shape: Shape, problem: Problem,
               fit: MeasuredFit | None) -> float:
    """Eq. (7) error within which a design reaches the target: :data:`NOISE_TOLERANCE` times
    the noise ``sigma / L`` of a measured target (fitted, stated or, for a resampled polyline,
    estimated, :func:`rodbench.inverse.regularisation.estimate_noise`), at least
    :data:`EXACT_TOLERANCE`."""
    if fit is not None:
        noise = fit.noise / shape.length
    elif options.noise not in (None, "auto"):
        noise = float(options.noise) / shape.length
    else:
        noise = estimate_noise(problem.target)
    return max(EXACT_TOLERANCE, NOISE_TOLERANCE * noise)


def _closed_form(shape: Shape, problem: Problem, tolerance: float) -> ClosedForm:
    """The closed-form design (docs/physics.md, section 4) and its forward solve: the rod
    loaded slowly from the natural state, which reaches the target or settles elsewhere."""
    inverse = natural_from_target(problem.target, problem.dl_over_lgb, scene=problem.scene)
    eq = solve_scene(inverse.natural, problem.dl_over_lgb, problem.theta0, problem.scene)
    reached = bool(inverse.stable and eq.ok and error_eq7(eq.xy, problem.target) <= tolerance)
    return ClosedForm(
        natural_xy=shape.to_frame(turning_to_xy(inverse.natural, shape.theta0)),
        stable=bool(inverse.stable),
        smallest_pivot=float(inverse.smallest_pivot),
        reached=reached,
        distance=max_deviation(eq.xy, problem.target),
        length=shape.length,
    )


def _held_closed_form(shape: Shape, problem: Problem, tolerance: float, criterion: str,
                      margin: float) -> tuple[ClosedForm, HeldDesign]:
    """The design of a target held at both ends (:func:`rodbench.inverse.held.design_held`:
    the member of the family of exact designs that ``criterion`` picks among those stable,
    reached and holding the ``margin``), as a :class:`ClosedForm`."""
    theta = problem.theta0 + np.concatenate(([0.0], np.cumsum(problem.target_turning)))
    if far_end_miss(theta, problem.scene) > FAR_END_TOL:
        raise InputError("the target's far end is not at the far support (--far-end): no rod "
                         "held there takes that shape")
    held = design_held(problem.target_turning, problem.theta0,
                       problem.target - problem.target[0], problem.dl_over_lgb,
                       problem.scene, criterion, margin, tolerance)
    eq = solve_scene(held.chosen.natural, problem.dl_over_lgb, problem.theta0, problem.scene)
    closed_form = ClosedForm(
        natural_xy=shape.to_frame(turning_to_xy(held.chosen.natural, shape.theta0)),
        stable=held.chosen.stable, smallest_pivot=float("nan"), reached=held.chosen.reached,
        distance=max_deviation(eq.xy, problem.target), length=shape.length)
    return closed_form, held


def _solver_params(options: DesignOptions, shape: Shape, measured: bool) -> dict[str, Any]:
    """Hyperparameters for the solver: a preset's, the margin, and for a resampled polyline
    (``measured``) the noise level over ``L`` (``"auto"``: the solver estimates it). A fitted
    target is already smooth: its noise went into the fit."""
    parameters = registry[options.solver].parameters
    params = dict(options.preset)
    if "margin" in parameters:
        params["margin"] = options.margin
    if "noise" not in parameters or not measured:
        return params
    if options.noise is None or options.noise == "auto":
        return {**params, "noise": "auto"}
    return {**params, "noise": float(options.noise) / (shape.dl * (shape.n_nodes - 1))}


def _margin(natural: np.ndarray, problem: Problem, margin: float) -> tuple[bool, float]:
    """Whether the design holds with the stiffness margin
    (:func:`rodbench.inverse.margin.assess_margin`), and its largest eq. (7) error against the
    target at ``E`` and ``E (1 -+ margin)``."""

    def solve(natural: np.ndarray, dl_over_lgb: float):
        return solve_scene(natural, dl_over_lgb, problem.theta0, problem.scene)

    check = assess_margin(natural, problem.dl_over_lgb, margin, solve)
    perturbed = check.perturbed
    if not perturbed and margin > 0.0:  # the nominal solve failed: the check stopped there
        perturbed = tuple(solve(natural, r)
                          for r in perturbed_dl_over_lgb(problem.dl_over_lgb, margin))
    error = max(error_eq7(eq.xy + problem.target[0], problem.target)
                for eq in (check.nominal, *perturbed))
    return check.holds, error


def _verdict(error: float, deviation: float, tolerance: float, closed_form: ClosedForm,
             solved: SolveResult, dl_over_lgb: float) -> str:
    """Empty when the design reaches the target (eq. 7 error within ``tolerance``); else the
    miss (largest node distance ``deviation`` over ``L``, and in the target's units) and why:
    no rod holds the target, the loaded rod settles elsewhere (``closed_form.note``), the
    budget was spent, or the solver stopped short. Above :data:`UNITS_HINT_DL_OVER_LGB` it asks
    whether the shape's units are the material's."""
    if error <= tolerance:
        return ""
    notes = f" ({solved.message})" if solved.message else ""
    if not closed_form.stable:
        why = f"no rod can hold it as a stable equilibrium at dl/L_gb = {dl_over_lgb:.4g}"
    elif not closed_form.reached:
        why = f"not reached: {closed_form.note}"
    elif solved.status == "budget":
        why = "the budget was spent" + notes
    else:
        why = "the solver stopped short" + notes
    if dl_over_lgb > UNITS_HINT_DL_OVER_LGB:
        why += (f"; dl/L_gb = {dl_over_lgb:.4g} is more than a rod of this length holds: are "
                "the shape's units those of the material (a shape drawn in millimetres with "
                "an SI material makes dl 1000 times too long)?")
    return (f"misses the target by {deviation * closed_form.length:.3g} in its units "
            f"({deviation:.3g} L; eq. 7 error {error:.3g}, tolerance {tolerance:.3g}): {why}")


def _measure(
    shape: Shape, problem: Problem, solved: SolveResult, options: DesignOptions,
    closed_form: ClosedForm, tolerance: float, fit: MeasuredFit | None,
) -> DesignResult:
    """The design in the target's frame, its deformed shape, the summary numbers and the
    verdict."""
    deformed = solve_scene(solved.natural, problem.dl_over_lgb, problem.theta0, problem.scene)
    margin_held, margin_error = _margin(solved.natural, problem, options.margin)
    error, deviation = solved.score.error, solved.score.max_deviation
    return DesignResult(
        natural_xy=shape.to_frame(turning_to_xy(solved.natural, shape.theta0)),
        deformed=shape.to_frame(deformed.xy),
        target=shape.xy,
        natural_turning=solved.natural,
        target_turning=shape.turning,
        deformed_turning=deformed.turning,
        dl_over_lgb=problem.dl_over_lgb,
        error=error,
        max_deviation=deviation,
        length=shape.length,
        stable_target=closed_form.stable,
        reached=bool(deformed.ok and error <= tolerance),
        tolerance=tolerance,
        closed_form=closed_form,
        verdict=_verdict(error, deviation, tolerance, closed_form, solved, problem.dl_over_lgb),
        margin=options.margin,
        margin_held=margin_held,
        margin_error=margin_error,
        n_evals=solved.n_evals,
        wall_time_s=solved.wall_time_s,
        solver=options.label,
        status=solved.status,
        message=solved.message,
        measurement={} if fit is None else _measurement(fit),
    )


def _measurement(fit: MeasuredFit) -> dict[str, Any]:
    return {
        "noise": float(fit.noise),
        "noise_estimated": bool(fit.noise_estimated),
        "clamp_point": [float(v) for v in fit.clamp_point],
        "clamp_angle": float(fit.clamp_angle),
        "clamp_fitted": bool(fit.clamp_point_fitted or fit.clamp_angle_fitted),
        "node_to_node": bool(fit.node_to_node),
        "alpha": float(fit.alpha),
    }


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
) -> DesignResult:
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
    (:func:`rodbench.api.self_contact.settle_contact`, docs/physics.md, section 11).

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
        written by ``rodbench tune``; ``"auto"``: :data:`AUTO_SOLVER` where a rod holds the
        target and the loaded rod reaches it, :data:`INFEASIBLE_SOLVER` elsewhere.
    noise : float or "auto", optional
        Standard deviation of the measurement noise on each coordinate, in the target's units.
        Stated, the fit's regularisation weight follows the discrepancy principle; not stated
        (or ``"auto"``), generalised cross-validation chooses it and estimates the noise. With
        ``resample`` it goes to a solver with a ``noise`` parameter instead.
    margin : float, default 0.01
        Relative change of Young's modulus, both ways, under which the design must still hold
        (converged, stable and within 0.02 L of its nominal shape): ``closest-stable`` searches
        for such a design; ``margin_held`` says whether the answer holds, ``margin_error``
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
        :func:`rodbench.forward`; a profile fixes ``n_nodes``. ``"auto"`` runs
        :data:`~rodbench.api.scenes.SCENE_SOLVER` in a scene. With ``far_end`` the rod is
        held at both ends and its exact designs form a family (docs/physics.md, section 10).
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

    Returns
    -------
    DesignResult
        The natural shape in the target's units and frame, its deformed shape, the errors
        (paper eq. 7) and flags, ``to_dict()`` and ``plot()``.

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
    options = _options(solver, noise, margin, budget_evals, budget_work, time_limit, seed)
    if criterion not in CRITERIA:
        raise InputError(f"criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")
    fit = None
    if n_nodes is None and resample is None:
        n_nodes = scene_nodes(scene)
    if resample is None:
        fit = fit_measured(load_points(target), n_nodes=n_nodes, length=length,
                           clamp_point=clamp_point, clamp_angle=clamp_angle,
                           noise=None if options.noise == "auto" else options.noise)
        shape = shape_from_fit(fit, target)
    else:
        shape = load_shape(target, resample)
    ratio = resolve_dl_over_lgb(dl_over_lgb, rod, shape.dl)
    radius = contact_radius(rod, radius_over_dl, shape.dl)
    problem = Problem(family="design", instance=shape.name, seed=options.seed,
                      target=shape.in_dl, dl_over_lgb=ratio,
                      scene=resolve_scene(scene, None if rod is None else as_rod(rod), shape))
    tolerance = _tolerance(options, shape, problem, fit)
    held = problem.scene is not None and problem.scene.support != "clamped-free"
    if held:
        closed_form, family = _held_closed_form(shape, problem, tolerance, criterion,
                                                options.margin)
    else:
        closed_form = _closed_form(shape, problem, tolerance)
    if space is not None and problem.scene is not None:
        raise InputError("a design space is for a uniform rod under its own weight only: "
                         "give a space or a scene, not both")
    design_space = None if space is None else parse_space(space, problem.n_nodes)
    if design_space is not None and design_space.designs_scene:
        raise InputError(f"{space} sets a radius per edge, not a natural shape: design it "
                         "with design --space thickness (design_thickness_profile)")
    if problem.scene is not None and options.solver is None:
        options = replace(options, solver=SCENE_SOLVER, label=SCENE_SOLVER)
    options = _resolve_solver(options, closed_form, design_space is not None)
    params = _solver_params(options, shape, measured=resample is not None)
    held_solver = held and "criterion" in registry[options.solver].parameters
    solved = run_solver(
        options.solver,
        problem,
        params={**params, "criterion": criterion} if held_solver else params,
        seed=options.seed,
        budget_evals=options.budget_evals,
        budget_work=options.budget_work,
        time_limit=options.time_limit,
        space=design_space,
    )
    result = _measure(shape, problem, solved, options, closed_form, tolerance, fit)
    if held:
        result = replace(result, held=family.to_dict())
    if design_space is not None:
        result = replace(result, space=space_summary(design_space, solved.parameters,
                                                     shape.length))

    def remeasure(natural: np.ndarray) -> DesignResult:
        return _measure(shape, problem, replace(solved, natural=natural,
                                                score=problem.score(natural)),
                        options, closed_form, tolerance, fit)

    return settle_contact(result, problem, radius, options.margin, remeasure,
                          avoid=design_space is None)
