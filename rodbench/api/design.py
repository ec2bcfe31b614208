"""``rodbench.design``: the natural shape that sags under gravity into a target shape.

The function behind ``rodbench design``. It reads the target (a CSV path or an array), puts it
in the models' frame (units of ``dl``, node 0 at the origin), runs a registered solver on it
through the counted objective, and returns the design in the target's units and frame as a
:class:`DesignResult`. Its steps are small functions so that options slot in: checking
(:func:`_options`), choosing the solver's parameters (:func:`_solver_params`), and measuring the
design (:func:`_measure`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from rodbench.api.material import RodLike, resolve_dl_over_lgb
from rodbench.api.shapes import Shape, ShapeSource, load_points, load_shape, shape_from_fit
from rodbench.benchmark.presets import resolve_preset
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult, available_solver, registry, run_solver
from rodbench.defaults import DESIGN_TIME_LIMIT_S, MARGIN
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.inverse.margin import check_margin, perturbed_dl_over_lgb
from rodbench.inverse.measured import MeasuredFit, fit_measured
from rodbench.model.geometry import turning_to_xy
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import error_eq7
from rodbench.validation import check_budgets, check_count, check_real

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

AUTO_SOLVER = "gauss-newton"
"""What ``solver="auto"`` runs where a rod holds the (fitted) target: Levenberg-Marquardt with
the exact Jacobian from the closed-form start, round-off accuracy in a few forward solves (on
a resampled polyline it also smooths to the noise level it estimates). Where no rod holds the
target, ``auto`` runs :data:`INFEASIBLE_SOLVER`."""
INFEASIBLE_SOLVER = "closest-stable"
"""What ``solver="auto"`` runs where no rod holds the target: the closest design that still
holds with the stiffness margin."""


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
    stable_target : bool
        Some natural shape holds the target as a stable equilibrium (the closed form's
        certificate, docs/physics.md, section 4). When false the design is the closest one found.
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
    stable_target: bool
    margin: float
    margin_held: bool
    margin_error: float
    n_evals: int
    wall_time_s: float
    solver: str
    status: str
    message: str
    measurement: dict[str, Any] = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return self.target.shape[0]

    def to_dict(self) -> dict[str, Any]:
        """The summary that ``rodbench design --json`` prints, as plain Python values."""
        return {
            "solver": self.solver,
            "status": self.status,
            "n_nodes": self.n_nodes,
            "dl_over_lgb": self.dl_over_lgb,
            "error": self.error,
            "max_deviation": self.max_deviation,
            "stable_target": self.stable_target,
            "margin": self.margin,
            "margin_held": self.margin_held,
            "margin_error": self.margin_error,
            "n_evals": self.n_evals,
            "wall_time_s": self.wall_time_s,
            "message": self.message,
            **self.measurement,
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


def _resolve_solver(options: DesignOptions, stable_target: bool) -> DesignOptions:
    """``auto`` made concrete: :data:`AUTO_SOLVER` or :data:`INFEASIBLE_SOLVER`."""
    if options.solver is not None:
        return options
    name = AUTO_SOLVER if stable_target else INFEASIBLE_SOLVER
    available_solver(name)
    return replace(options, solver=name, label=name)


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
    (:func:`rodbench.inverse.margin.check_margin`), and its largest eq. (7) error against the
    target at ``E`` and ``E (1 -+ margin)``."""

    def solve(natural: np.ndarray, dl_over_lgb: float):
        return solve_static(natural, dl_over_lgb, problem.theta0)

    check = check_margin(natural, problem.dl_over_lgb, margin, solve)
    perturbed = check.perturbed
    if not perturbed and margin > 0.0:  # the nominal solve failed: the check stopped there
        perturbed = tuple(solve(natural, r)
                          for r in perturbed_dl_over_lgb(problem.dl_over_lgb, margin))
    error = max(error_eq7(eq.xy + problem.target[0], problem.target)
                for eq in (check.nominal, *perturbed))
    return check.holds, error


def _measure(
    shape: Shape, problem: Problem, solved: SolveResult, options: DesignOptions,
    stable_target: bool, fit: MeasuredFit | None,
) -> DesignResult:
    """The design in the target's frame, its deformed shape and the summary numbers."""
    deformed = solve_static(solved.natural, problem.dl_over_lgb, problem.theta0)
    margin_held, margin_error = _margin(solved.natural, problem, options.margin)
    return DesignResult(
        natural_xy=shape.to_frame(turning_to_xy(solved.natural, shape.theta0)),
        deformed=shape.to_frame(deformed.xy),
        target=shape.xy,
        natural_turning=solved.natural,
        target_turning=shape.turning,
        deformed_turning=deformed.turning,
        dl_over_lgb=problem.dl_over_lgb,
        error=solved.score.error,
        max_deviation=solved.score.max_deviation,
        stable_target=stable_target,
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
) -> DesignResult:
    """The natural shape whose static equilibrium under gravity is the target shape.

    The target's points are observations of the rod (:func:`rodbench.inverse.measured.
    fit_measured`): points about one edge apart are matched node to node, a dense or irregular
    polyline by each point's distance to the rod's curve, with the clamp, the length and the
    noise fitted or estimated unless given (an exactly equally spaced target is used as it
    is). Where a rod holds the fitted shape, Gauss-Newton from the closed form designs it to
    round-off; where none does, ``closest-stable`` finds the closest design that still holds
    with the stiffness ``margin``.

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
        target, :data:`INFEASIBLE_SOLVER` where none does.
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
        Nodes of the rod; default one per point.
    length : float, optional
        Rod length, the target's units; fitted when not given.
    clamp_point : (float, float), optional
        Clamp position, the target's units; fitted when not given (never read off the first
        noisy point).
    clamp_angle : float, optional
        Clamp angle in radians; fitted when not given.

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
    >>> result.solver, result.stable_target, bool(result.error < 1e-12)
    ('gauss-newton', True, True)
    >>> bool(np.abs(result.natural_xy - natural).max() < 1e-12)
    True
    """
    options = _options(solver, noise, margin, budget_evals, budget_work, time_limit, seed)
    fit = None
    if resample is None:
        fit = fit_measured(load_points(target), n_nodes=n_nodes, length=length,
                           clamp_point=clamp_point, clamp_angle=clamp_angle,
                           noise=None if options.noise == "auto" else options.noise)
        shape = shape_from_fit(fit, target)
    else:
        shape = load_shape(target, resample)
    ratio = resolve_dl_over_lgb(dl_over_lgb, rod, shape.dl)
    problem = Problem(family="design", instance=shape.name, seed=options.seed,
                      target=shape.in_dl, dl_over_lgb=ratio)
    stable_target = natural_from_target(problem.target, ratio).stable
    options = _resolve_solver(options, stable_target)
    solved = run_solver(
        options.solver,
        problem,
        params=_solver_params(options, shape, measured=resample is not None),
        seed=options.seed,
        budget_evals=options.budget_evals,
        budget_work=options.budget_work,
        time_limit=options.time_limit,
    )
    return _measure(shape, problem, solved, options, stable_target, fit)
