"""The checked options of one design, and the tolerance rule a design is judged by.

:func:`design_options` checks what a user asked for (solver or ``SOLVER:PRESET``, noise,
stiffness margin, budgets, seed) once, before any solve; :func:`tolerance` is the eq. (7)
tolerance of the rule by which a design reaches its target (:mod:`rodbench.inverse.reach`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from rodbench.benchmark.presets import resolve_preset
from rodbench.benchmark.solver import available_solver
from rodbench.defaults import DESIGN_TIME_LIMIT_S
from rodbench.errors import InputError
from rodbench.inverse.reach import EXACT_TOLERANCE, NOISE_TOLERANCE, reach_tolerance
from rodbench.inverse.regularisation import estimate_noise
from rodbench.validation import check_budgets, check_count, check_real

MEASURE_TOL = 1e-13
"""Convergence tolerance of the forward solves that judge a design (the closed form's loaded
rod and the answer's): the default 1e-11 leaves a node error of about the residual over the
smallest pivot, so near a soft mode (pivot 5e-3 on a hair-like strand) a closed form that is
exact lands 1.8e-9 from its target, over the exact tolerance; one more Newton step takes it to
round-off (5e-17)."""


@dataclass(frozen=True)
class DesignOptions:
    """The checked options of one design run (see :func:`rodbench.design` for their meaning).

    ``solver`` is None for ``"auto"`` until :func:`rodbench.pipeline.solver_choice.choose_solver`
    makes it concrete; ``label`` is the name the answer reports (``SOLVER:PRESET`` as given).
    ``started`` is when the options were checked (``time.perf_counter``): the time limit is the
    whole design's, its loading, fit and resampling included (:func:`remaining_time`).
    """

    solver: str | None
    label: str
    preset: dict[str, Any]
    noise: float | str | None
    margin: float
    budget_evals: int | None
    budget_work: float | None
    time_limit: float | None
    seed: int
    started: float = field(default_factory=time.perf_counter)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(
        value, bool
    )


def design_options(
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


def tolerance(options: DesignOptions, target: np.ndarray, length: float,
              fitted_noise: float | None, precision: float = 0.0) -> float:
    """Eq. (7) error within which a design reaches the target
    (:func:`rodbench.inverse.reach.reach_tolerance`): the stated tolerance,
    :data:`NOISE_TOLERANCE` times the noise ``sigma / L`` of a measured target
    (``fitted_noise``, the target's units, where the points were fitted; else the noise
    stated, else for a resampled polyline the noise
    :func:`rodbench.inverse.regularisation.estimate_noise` finds in ``target``, units of
    ``dl``), at least :data:`EXACT_TOLERANCE`; or the ``precision`` of the numbers given (the
    target's units) added up along the rod, whichever is larger.

    ``length`` is the rod length in the target's units.
    """
    if fitted_noise is not None:
        noise = fitted_noise / length
    elif options.noise not in (None, "auto"):
        noise = float(options.noise) / length
    else:
        noise = estimate_noise(target)
    return reach_tolerance(max(EXACT_TOLERANCE, NOISE_TOLERANCE * noise), precision,
                           target.shape[0], length)


SOLVER_TIME_FLOOR_S = 0.05
"""The least time a solver is given, where loading, fitting and the closed form spent the time
limit: time for the solver to answer its start, not to search."""


def remaining_time(options: DesignOptions) -> DesignOptions:
    """``options`` with the time limit the solver has left: the design's limit less the time
    since the options were checked, at least :data:`SOLVER_TIME_FLOOR_S` (no limit: as is)."""
    if options.time_limit is None:
        return options
    spent = time.perf_counter() - options.started
    return replace(options, time_limit=max(options.time_limit - spent, SOLVER_TIME_FLOOR_S))
