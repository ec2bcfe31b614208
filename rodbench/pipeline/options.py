"""The checked options of one design, and the tolerance rule a design is judged by.

:func:`design_options` checks what a user asked for (solver or ``SOLVER:PRESET``, noise,
stiffness margin, budgets, seed) once, before any solve; :func:`tolerance` states when a
design reaches its target: the eq. (7) error within :data:`EXACT_TOLERANCE` for an exact
target, within :data:`NOISE_TOLERANCE` times the noise for a measured one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.benchmark.presets import resolve_preset
from rodbench.benchmark.solver import available_solver
from rodbench.defaults import DESIGN_TIME_LIMIT_S
from rodbench.errors import InputError
from rodbench.inverse.regularisation import estimate_noise
from rodbench.validation import check_budgets, check_count, check_real

EXACT_TOLERANCE = 1e-9
"""Eq. (7) error within which a design reaches an exact (noise-free) target."""
MEASURE_TOL = 1e-13
"""Convergence tolerance of the forward solves that judge a design (the closed form's loaded
rod and the answer's): the default 1e-11 leaves a node error of about the residual over the
smallest pivot, so near a soft mode (pivot 5e-3 on a hair-like strand) a closed form that is
exact lands 1.8e-9 from its target, over the exact tolerance; one more Newton step takes it to
round-off (5e-17)."""
NOISE_TOLERANCE = 2.0
"""A measured target's tolerance in units of its noise ``sigma`` (per coordinate, over ``L``):
points off the rod by ``sigma`` per coordinate lie ``sqrt(pi / 2) sigma = 1.25 sigma`` from it on
average (eq. 7), so a design within twice the noise is one the points cannot tell from exact."""


@dataclass(frozen=True)
class DesignOptions:
    """The checked options of one design run (see :func:`rodbench.design` for their meaning).

    ``solver`` is None for ``"auto"`` until :func:`rodbench.pipeline.solver_choice.choose_solver`
    makes it concrete; ``label`` is the name the answer reports (``SOLVER:PRESET`` as given).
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
              fitted_noise: float | None) -> float:
    """Eq. (7) error within which a design reaches the target: :data:`NOISE_TOLERANCE` times
    the noise ``sigma / L`` of a measured target (``fitted_noise``, the target's units, where
    the points were fitted; else the noise stated, else for a resampled polyline the noise
    :func:`rodbench.inverse.regularisation.estimate_noise` finds in ``target``, units of
    ``dl``), at least :data:`EXACT_TOLERANCE`.

    ``length`` is the rod length in the target's units.
    """
    if fitted_noise is not None:
        noise = fitted_noise / length
    elif options.noise not in (None, "auto"):
        noise = float(options.noise) / length
    else:
        noise = estimate_noise(target)
    return max(EXACT_TOLERANCE, NOISE_TOLERANCE * noise)
