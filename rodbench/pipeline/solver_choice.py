"""Which solver a design runs, and with which hyperparameters.

``solver="auto"`` is made concrete from what the closed form found (docs/physics.md, sections
4 and 7): Gauss-Newton where its design holds the target and the rod loaded slowly from it
reaches it, ``closest-stable`` elsewhere; in a scene the closed form of the scene where it
holds the target and its loaded rod reaches it, ``closest-stable`` elsewhere; and
Levenberg-Marquardt over the parameters in a design space, in a scene or not.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from rodbench.benchmark.solver import available_solver, solver_registry
from rodbench.defaults import AUTO_SOLVER, INFEASIBLE_SOLVER, SPACE_SOLVER
from rodbench.pipeline.closed_form import ClosedForm
from rodbench.pipeline.options import DesignOptions

SCENE_SOLVER = "statics"
"""What ``solver="auto"`` runs in a scene where the scene's closed form (docs/physics.md,
section 10; for a rod held at both ends the member of its family the criterion picks) holds
the target and its loaded rod reaches it: no forward solve beyond that check. Elsewhere
``auto`` runs :data:`INFEASIBLE_SOLVER` in the scene."""
DESIGN_SMOOTH = True
"""The ``smooth`` hyperparameter a design passes to a solver that takes it (``closest-stable``):
a design is made, so its closest answer keeps to smooth natural shapes
(:mod:`rodbench.inverse.smoothness`); the benchmark's runs keep the solver's default (off),
which scores the discrete model's closest answer."""


def choose_solver(options: DesignOptions, closed_form: ClosedForm, in_scene: bool,
                  in_space: bool, held: bool = False) -> DesignOptions:
    """``auto`` made concrete: :data:`SPACE_SOLVER` in a design space; else where the
    closed-form design holds the target and its loaded rod reaches it :data:`SCENE_SOLVER` in
    a scene and :data:`AUTO_SOLVER` without one; else :data:`INFEASIBLE_SOLVER`, but for a rod
    ``held`` at both ends, whose family's chosen member (:data:`SCENE_SOLVER`) is the answer:
    the closest-stable search there (its local stage is the clamped-free one's) ends on the
    scenes page's arches further off than the member or with a natural shape that passes
    through itself. A named solver stays."""
    if options.solver is not None:
        return options
    if in_space:
        name = SPACE_SOLVER
    elif held:
        name = SCENE_SOLVER
    elif not (closed_form.stable and closed_form.reached):
        name = INFEASIBLE_SOLVER
    else:
        name = SCENE_SOLVER if in_scene else AUTO_SOLVER
    available_solver(name)
    return replace(options, solver=name, label=name)


def solver_params(options: DesignOptions, resampled: bool, length: float,
                  criterion: str | None, contact_radius: float | None = None,
                  tolerance: float | None = None) -> dict[str, Any]:
    """Hyperparameters for the solver: a preset's, the margin, a held rod's ``criterion``
    where the solver takes one, :data:`DESIGN_SMOOTH` where it takes ``smooth`` and the preset
    does not set it, the rod's radius in units of ``dl`` where it is known and the solver takes
    ``contact_radius`` (so that its answer is clear of self-contact), the design's
    ``tolerance`` (eq. 7 error over ``L``) where the target is not resampled and the solver
    takes one (it stops once its fit is within it), and for a resampled
    polyline the noise level over the rod
    ``length`` (``"auto"``: the solver estimates it). A fitted target is already smooth: its
    noise went into the fit."""
    parameters = solver_registry[options.solver].parameters
    params = dict(options.preset)
    if "margin" in parameters:
        params["margin"] = options.margin
    if criterion is not None and "criterion" in parameters:
        params["criterion"] = criterion
    if "smooth" in parameters:
        params.setdefault("smooth", DESIGN_SMOOTH)
    if contact_radius is not None and "contact_radius" in parameters:
        params.setdefault("contact_radius", contact_radius)
    if tolerance is not None and not resampled and "tolerance" in parameters:
        params.setdefault("tolerance", tolerance)
    if "noise" not in parameters or not resampled:
        return params
    if options.noise is None or options.noise == "auto":
        return {**params, "noise": "auto"}
    return {**params, "noise": float(options.noise) / length}
