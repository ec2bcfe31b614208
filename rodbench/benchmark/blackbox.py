"""A rodbench problem as a black-box function, for optimisers and frameworks outside rodbench.

:func:`blackbox` wraps one problem in a plain callable on a NumPy vector of N - 2 natural
turning angles. Underneath is the counted :class:`~rodbench.benchmark.objective.Objective`
that every solver of a run uses, so a value is what a run's solver sees (the eq. (7) error of
the candidate's equilibrium against the target, docs/physics.md, section 6, plus
:data:`~rodbench.benchmark.objective.PENALTY` where no converged, stable equilibrium holds it),
and evaluations, work and budgets are counted exactly as in a run.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rodbench.benchmark.family import family_registry
from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.suites import get_problem
from rodbench.defaults import NATURAL_BOX
from rodbench.errors import InputError
from rodbench.validation import check_budgets


@dataclass(frozen=True, eq=False)
class BlackBox:
    """One problem as ``f(x) -> float`` over the box ``[lower, upper]^dimension``.

    ``f(x)`` is the counted objective's value of natural turning angles ``x``, shape
    ``(dimension,)``:

        f(x) = (1 / (N L)) sum_i |X_i(x) - Xhat_i|  (+ PENALTY if not converged and stable)

    with ``X_i(x)`` the equilibrium nodes of the rod of natural shape ``x``, ``Xhat_i`` the
    target's and ``L`` its length (eq. (7), docs/physics.md, section 6). The bounds are those
    the box solvers of a run search; points outside them are evaluated as given.

    Attributes
    ----------
    problem : Problem
        The instance.
    objective : Objective
        The counted objective underneath: its budgets stop evaluations (a call past them
        raises :class:`~rodbench.benchmark.objective.BudgetExhausted`), its ``n_evals``,
        ``work``, ``best_error``, ``best_natural`` and ``trace`` are those of a run.
    lower, upper : float
        Bounds of every coordinate, radians.
    """

    problem: Problem
    objective: Objective
    lower: float
    upper: float

    @property
    def dimension(self) -> int:
        """Number of variables, N - 2 natural turning angles."""
        return self.problem.n_nodes - 2

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bound of each variable, two arrays of shape ``(dimension,)``."""
        return np.full(self.dimension, self.lower), np.full(self.dimension, self.upper)

    @property
    def optimum(self) -> float | None:
        """The optimal value where it is known: 0.0 where a rod holds the noiseless target
        stably (``problem.feasible``, no noise), else None."""
        noiseless = self.problem.clean_target is None
        return 0.0 if self.problem.feasible and noiseless else None

    @property
    def best_known(self) -> float | None:
        """The lowest error known for an instance without an exact answer (the family's
        ``best_known``), else None."""
        family = self.problem.family
        if family not in family_registry:
            return None
        known = family_registry[family].best_known.get(self.problem.instance)
        return None if known is None else known[0]

    @property
    def n_evals(self) -> int:
        """Evaluations so far, a batch of P counting P."""
        return self.objective.budget.n_evals

    @property
    def best_value(self) -> float:
        """Lowest value evaluated so far (inf before the first)."""
        return self.objective.best_error

    @property
    def best_x(self) -> np.ndarray | None:
        """The point of :attr:`best_value` (None before the first)."""
        return self.objective.best_natural

    def __call__(self, x: np.ndarray) -> float:
        """Value of one point, shape ``(dimension,)``; counts one evaluation."""
        return self.objective(self._checked(np.asarray(x, dtype=float), 1))

    def batch(self, xs: np.ndarray) -> np.ndarray:
        """Values of P points, shape ``(P, dimension)`` -> ``(P,)``, solved as one batch."""
        return self.objective.batch(self._checked(np.atleast_2d(np.asarray(xs, dtype=float)), 2))

    def _checked(self, x: np.ndarray, ndim: int) -> np.ndarray:
        if x.ndim != ndim or x.shape[-1] != self.dimension:
            want = "(dimension,)" if ndim == 1 else "(P, dimension)"
            raise InputError(f"{self.problem.name} takes points of shape {want} with "
                             f"dimension {self.dimension}, got {x.shape}")
        return x


def blackbox(
    problem: Problem | str,
    *,
    budget_evals: int | None = None,
    budget_work: float | None = None,
    time_limit: float | None = None,
) -> BlackBox:
    """``problem`` as a counted black-box function (:class:`BlackBox`).

    Parameters
    ----------
    problem : Problem or str
        The instance, or its name ``family/instance`` or ``family/instance@seed``.
    budget_evals, budget_work, time_limit : optional
        The objective's budgets, as in a run (forward solves, full-rod solves of work,
        seconds); with none of them, :data:`~rodbench.defaults.BUDGET_WORK` of work.

    Examples
    --------
    >>> import numpy as np, rodbench
    >>> f = rodbench.blackbox("random-smooth/00", budget_evals=10)
    >>> value = f(np.zeros(f.dimension))
    >>> f.n_evals, f.optimum, value > 0
    (1, 0.0, True)
    """
    if isinstance(problem, str):
        problem = get_problem(problem)
    budget_evals, budget_work, time_limit = check_budgets(budget_evals, budget_work, time_limit)
    objective = Objective(problem, budget_evals=budget_evals, time_limit=time_limit,
                          budget_work=budget_work)
    return BlackBox(problem, objective, *NATURAL_BOX)
