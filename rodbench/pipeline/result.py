"""The answer of a design, and the step that measures it: its deformed shape, its error, the
stiffness margin and the verdict, in the target's units and frame.

:func:`measure` turns a solver's natural turning angles (units of ``dl``) into a
:class:`DesignResult`: it solves the design's loaded rod once, checks the stiffness margin
(docs/physics.md, section 9) and words the verdict (:mod:`rodbench.pipeline.verdict`).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult
from rodbench.inverse.margin import assess_margin, perturbed_dl_over_lgb
from rodbench.inverse.measured import MeasuredFit
from rodbench.inverse.reach import reaches
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import error_eq7, max_deviation
from rodbench.model.scene_static import solve_scene
from rodbench.pipeline.closed_form import ClosedForm
from rodbench.pipeline.contact import DesignContact
from rodbench.pipeline.deformed import loading_sentence
from rodbench.pipeline.frame import Shape
from rodbench.pipeline.options import MEASURE_TOL, DesignOptions
from rodbench.pipeline.verdict import joined, verdict_of

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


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
        it, the budget was spent, or the solver stopped short
        (:func:`rodbench.pipeline.verdict.verdict_of`).
    margin : float
        The relative change of Young's modulus asked for (``dl_over_lgb`` scales as
        ``E^(-1/3)``).
    holds_margin : bool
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
        rod's radius (:mod:`rodbench.pipeline.contact`, docs/physics.md, section 11).
    physical : dict
        With a material, the made rod's numbers: ``discretisation_error`` (over ``L``) and
        ``discretisation_error_units`` of the continuous rod's sag, the
        ``fabrication_tolerance``, the discrete rods solved (``rod_nodes``), whether the
        natural curve was ``extrapolated`` and the ``natural_points`` written
        (:mod:`rodbench.pipeline.physical`); empty for the paper's discrete rod.
    space : dict
        For a design in a design space (``space=``): ``space``, its ``parameters`` by name
        and, for ``arcs:K``, ``arcs`` (each arc's start, length, curvature and radius in the
        target's units; :mod:`rodbench.pipeline.space`); empty otherwise.
    max_strain : float or None
        The loaded rod's largest bending strain ``r |kappa - kappabar|``
        (:func:`rodbench.model.metrics.bending_strain`) where the radius is known (a rod, or
        ``radius_over_dl``); None otherwise. Above the rod's ``yield_strain`` the design is
        not ``reached`` (:mod:`rodbench.pipeline.strain`).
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
    holds_margin: bool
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
    physical: dict[str, Any] = field(default_factory=dict)
    max_strain: float | None = None

    @property
    def n_nodes(self) -> int:
        return self.target.shape[0]

    @property
    def margin_held(self) -> bool:
        """Deprecated name of :attr:`holds_margin` (the design holds with the stiffness
        margin; "held" now means a rod held at both ends only)."""
        warnings.warn("DesignResult.margin_held is deprecated; use holds_margin",
                      DeprecationWarning, stacklevel=2)
        return self.holds_margin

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
            "holds_margin": self.holds_margin,
            "margin_held": self.holds_margin,
            "margin_error": self.margin_error,
            "max_strain": self.max_strain,
            "n_evals": self.n_evals,
            "wall_time_s": self.wall_time_s,
            "message": self.message,
            **self.measurement,
            **({"held": self.held} if self.held else {}),
            **({} if self.contact is None else self.contact.to_dict()),
            **self.space,
            **self.physical,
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
        from rodbench.pipeline.figures import design_figure

        return design_figure(self, ax)


def margin_check(natural: np.ndarray, problem: Problem, margin: float,
                 nominal: Equilibrium | None = None) -> tuple[bool, float]:
    """Whether the design holds with the stiffness margin
    (:func:`rodbench.inverse.margin.assess_margin`), and its largest eq. (7) error against the
    target at ``E`` and ``E (1 -+ margin)``; ``nominal`` is the design's equilibrium at ``E``
    where it is already solved."""

    def solve(natural: np.ndarray, dl_over_lgb: float):
        if nominal is not None and dl_over_lgb == problem.dl_over_lgb:
            return nominal
        return solve_scene(natural, dl_over_lgb, problem.theta0, problem.scene)

    check = assess_margin(natural, problem.dl_over_lgb, margin, solve)
    perturbed = check.perturbed
    if not perturbed and margin > 0.0:  # the nominal solve failed: the check stopped there
        perturbed = tuple(solve(natural, r)
                          for r in perturbed_dl_over_lgb(problem.dl_over_lgb, margin))
    error = max(error_eq7(eq.xy + problem.target[0], problem.target)
                for eq in (check.nominal, *perturbed))
    return check.holds, error


def measure(
    shape: Shape, problem: Problem, solved: SolveResult, options: DesignOptions,
    closed_form: ClosedForm, tolerance: float, fit: MeasuredFit | None,
) -> DesignResult:
    """The design in the target's frame, its deformed shape, the summary numbers and the
    verdict."""
    deformed = solve_scene(solved.natural, problem.dl_over_lgb, problem.theta0, problem.scene,
                           tol=MEASURE_TOL)
    holds_margin, margin_error = margin_check(solved.natural, problem, options.margin, deformed)
    xy = deformed.xy + problem.target[0]
    error, deviation = error_eq7(xy, problem.target), max_deviation(xy, problem.target)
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
        reached=reaches(error, tolerance, deformed.ok),
        tolerance=tolerance,
        closed_form=closed_form,
        verdict=with_fold(verdict_of(error, deviation, tolerance, closed_form, solved,
                                     problem.dl_over_lgb, deformed.ok), deformed),
        margin=options.margin,
        holds_margin=holds_margin,
        margin_error=margin_error,
        n_evals=solved.n_evals,
        wall_time_s=solved.wall_time_s,
        solver=options.label,
        status=solved.status,
        message=solved.message,
        measurement={} if fit is None else measurement_summary(fit),
    )


def with_fold(verdict: str, deformed: Equilibrium) -> str:
    """``verdict`` and, where the design's loaded rod folds, at what part of the load and that
    its deformed shape and score are those the fold leaves (:func:`~rodbench.pipeline.
    deformed.loading_sentence`)."""
    if not deformed.fold:
        return verdict
    return joined(verdict, f"the design under load: {loading_sentence(deformed)} (the deformed "
                           "shape and the score are that shape's)")


def measurement_summary(fit: MeasuredFit) -> dict[str, Any]:
    return {
        "noise": float(fit.noise),
        "noise_estimated": bool(fit.noise_estimated),
        "clamp_point": [float(v) for v in fit.clamp_point],
        "clamp_angle": float(fit.clamp_angle),
        "clamp_fitted": bool(fit.clamp_point_fitted or fit.clamp_angle_fitted),
        "node_to_node": bool(fit.node_to_node),
        "alpha": float(fit.alpha),
    }
