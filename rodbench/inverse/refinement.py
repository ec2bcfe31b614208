"""The closed form refined by Levenberg-Marquardt where it does not reproduce the target.

The closed-form natural shape (docs/physics.md, section 4) holds the target exactly when the
target is a stable equilibrium of it. Where it is not (no rod holds the target, section 4.1),
or where the loaded rod reaches another equilibrium, the unregularised fit of the target's
nodes (:class:`~rodbench.inverse.levenberg_marquardt.LevenbergMarquardt`) accepts only
stable forward solves and so ends at a stable design close to the target: from the closed
form, and from the target's own turning angles, then from the best fit perturbed, while the
budget lasts.
"""

from __future__ import annotations

import numpy as np

from rodbench.inverse.closed_form import InverseResult, natural_from_turning
from rodbench.inverse.held import held_family
from rodbench.inverse.levenberg_marquardt import (
    LM_ITERATIONS,
    LevenbergMarquardt,
    NaturalFit,
    clip_natural,
)
from rodbench.inverse.protocol import TurningObjective
from rodbench.model.geometry import clamp_angle, xy_to_turning
from rodbench.model.scene import Scene

EXACT_RMS = 1e-9
"""RMS node residual over ``L`` above which the closed-form start did not reproduce the target."""
RESTART_SPREAD = 0.1
"""Standard deviation of the perturbation of a further start, radians."""


def closed_form(target: np.ndarray, dl_over_lgb: float,
                scene: Scene | None = None) -> InverseResult:
    """The closed-form natural shape of the target's nodes ``target`` (units of ``dl``, the
    first edge the clamp) and its stability certificate, in ``scene`` (None: the default)."""
    return natural_from_turning(xy_to_turning(target)[1], dl_over_lgb, clamp_angle(target),
                                scene=scene)


def scene_start(target: np.ndarray, dl_over_lgb: float, scene: Scene | None) -> np.ndarray:
    """The natural shape a fit of the target's nodes starts from: the closed form, and for a
    rod held at both ends the least-stress member of its family of exact designs
    (:func:`rodbench.inverse.held.held_family`, the least-squares optimum of its criterion,
    no forward solve)."""
    if scene is None or scene.support == "clamped-free":
        return closed_form(target, dl_over_lgb, scene).natural
    theta0, turning, _ = xy_to_turning(target)
    family = held_family(turning, theta0, dl_over_lgb, scene)
    matrix, rhs = family.criterion("least-stress")
    return family.natural(np.linalg.lstsq(matrix, rhs, rcond=None)[0])


def unheld_message(inverse: InverseResult) -> str:
    """What a solver says when the certificate of ``inverse`` fails and it refines."""
    return (
        "no rod holds the target: it is not a stable equilibrium of its closed-form natural "
        f"shape (smallest pivot {inverse.smallest_pivot:.3g}); answered the closest stable "
        "design found by refinement"
    )


def fit_from_closed_form(lm: LevenbergMarquardt) -> NaturalFit:
    """Unregularised fit from the closed form in the objective's scene (:func:`scene_start`);
    where it misses the target (RMS above :data:`EXACT_RMS`), also from the target's turning
    angles, the better of the two."""
    start = scene_start(lm.target, lm.dl_over_lgb, lm.objective.scene)
    fit = lm.run(lm.evaluate(clip_natural(start), 0.0), 0.0)
    if fit.rms > EXACT_RMS:
        other = lm.run(lm.evaluate(clip_natural(xy_to_turning(lm.target)[1]), 0.0), 0.0)
        fit = min(fit, other, key=_cost)
    return fit


def restart(
    lm: LevenbergMarquardt,
    fit: NaturalFit,
    rng: np.random.Generator,
    spread: float = RESTART_SPREAD,
    starts: int | None = None,
) -> tuple[NaturalFit, int]:
    """Unregularised runs from ``fit`` perturbed by ``N(0, spread^2)`` radians, each from the
    best fit so far, until the objective counts the target met, the best fit is exact
    (``lm.exact_rms``) or ``starts`` runs (``None``: until the budget ends them). Returns the
    best fit and the number of runs."""
    runs = 0
    while (not lm.objective.solved and fit.rms > lm.exact_rms
           and (starts is None or runs < starts)):
        start = clip_natural(fit.natural + rng.normal(0.0, spread, fit.natural.size))
        fit = min(fit, lm.run(lm.evaluate(start, 0.0), 0.0), key=_cost)
        runs += 1
    return fit, runs


def refine(
    objective: TurningObjective,
    target: np.ndarray,
    dl_over_lgb: float,
    rng: np.random.Generator,
    max_iter: int = LM_ITERATIONS,
) -> np.ndarray:
    """The closest stable design the refinement of the target's nodes ``target`` reaches, in
    the objective's scene: :func:`fit_from_closed_form`, then :func:`restart` until the target
    is met or the budget ends it."""
    lm = LevenbergMarquardt(objective, target, dl_over_lgb, max_iter)
    return restart(lm, fit_from_closed_form(lm), rng)[0].natural


def _cost(fit: NaturalFit) -> float:
    return fit.cost
