"""The counted objective: the only way a solver runs the forward model.

:class:`Objective` composes a :class:`~rodbench.benchmark.budget.Budget` (counts, limits,
shares, deadline, trace) and a :class:`~rodbench.benchmark.forward_model.ForwardModel`
(static or DER solves, scenes, sub-rod tails): each evaluation charges the budget, runs the
model and records its value. It tells a solver what it searches, as Nevergrad's
parametrization does: :attr:`Objective.dimension`, :attr:`Objective.bounds` and the best point
so far, :attr:`Objective.best`. A solver that runs in stages hands each a share of what is
left (:meth:`Objective.share`): a counted view that ends earlier.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Mapping
from types import TracebackType
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.budget import (
    SOLVED,
    Budget,
    BudgetExhausted,
    ShareSpent,
    TracePoint,
)
from rodbench.benchmark.forward_model import (
    FORWARD_MODELS,
    PENALTY,
    Forward,
    ForwardBatch,
    ForwardModel,
)
from rodbench.benchmark.problem import Problem
from rodbench.model.design_space import MAX_TURNING
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.metrics import node_residuals
from rodbench.model.scene import Scene

__all__ = ["FORWARD_MODELS", "MOVED_TO_BUDGET", "PENALTY", "SOLVED", "Budget", "BudgetExhausted",
           "CountedObjective", "Forward", "ForwardBatch", "ForwardModel", "Objective",
           "ShareSpent", "TracePoint"]

MOVED_TO_BUDGET = frozenset({"n_evals", "n_node_evals", "forward_seconds", "trace", "elapsed",
                             "deadline", "work", "evals_left", "spent", "budget_evals",
                             "time_limit", "budget_work"})
"""Members that moved from the objective to its budget, still read through the objective with
a :class:`DeprecationWarning`."""


class CountedObjective:
    """What every counted objective tells a solver beside its own unknowns
    (``dimension``, ``bounds``, ``best``): its :attr:`budget` and the best value so far.

    Attributes
    ----------
    budget : Budget
        What the run may spend and has spent (``n_evals``, ``work``, ``trace``,
        ``evals_left()``, ``spent``, ``deadline``...).
    """

    budget: Budget
    _renamed: ClassVar[Mapping[str, str]] = {}
    """Deprecated member names of the class -> the members that replace them."""

    @property
    def best_error(self) -> float:
        """Lowest value of a full-rod candidate so far (inf before the first)."""
        return self.budget.best_error

    @property
    def solved(self) -> bool:
        """The best full-rod candidate so far has an eq. (7) error of at most :data:`SOLVED`."""
        return self.budget.solved

    def __getattr__(self, name: str) -> Any:
        """The deprecated members: the budget's (:data:`MOVED_TO_BUDGET`) and the renamed."""
        owner = type(self).__name__
        if name in MOVED_TO_BUDGET:
            warnings.warn(f"{owner}.{name} is deprecated; read {owner}.budget.{name}",
                          DeprecationWarning, stacklevel=2)
            return getattr(self.budget, name)
        if name in type(self)._renamed:
            new = type(self)._renamed[name]
            warnings.warn(f"{owner}.{name} is deprecated; use {owner}.{new}",
                          DeprecationWarning, stacklevel=2)
            return getattr(self, new)
        raise AttributeError(f"{owner!r} object has no attribute {name!r}")


class Objective(CountedObjective):
    """Counted forward model for one problem.

    Parameters
    ----------
    problem : Problem
        The instance; its target is what candidates are compared with.
    budget_evals, time_limit, budget_work : optional
        The limits of its :class:`~rodbench.benchmark.budget.Budget`: forward solves,
        wall-time seconds, and work in full-rod equivalents (a solve of an n-node rod, a
        sub-rod of :meth:`subrod`, costs ``n / N``). With none of the three given,
        ``budget_work`` is :data:`~rodbench.defaults.BUDGET_WORK`. A call that would exceed
        one raises :class:`BudgetExhausted`; a batch first runs the candidates that still fit.
    model : {"static", "der"}, default "static"
        Forward model of every evaluation (:class:`~rodbench.benchmark.forward_model.
        ForwardModel`). Only the objective changes; the reported error
        (:meth:`Problem.score`) always uses the static model.
    der_options : dict, optional
        Keyword arguments of :func:`~rodbench.model.der.simulate_der` for the DER model.

    Attributes
    ----------
    problem : Problem
        The instance.
    budget : Budget
        What the run may spend and has spent: ``n_evals``, ``work``, ``trace``,
        ``evals_left()``, ``spent``, ``deadline``...
    model : ForwardModel
        The forward model (``model.name`` is ``"static"`` or ``"der"``).

    Notes
    -----
    The value of a candidate is its eq. (7) error against the target, plus :data:`PENALTY`
    when its forward solve is not converged and stable. The best candidate so far (lowest
    value over full-rod evaluations) is :attr:`best_natural`. The members that read the
    budget (``n_evals``, ``work``, ``trace``, ``evals_left()``...) moved to
    :attr:`budget`; reading them on the objective still works, with a
    :class:`DeprecationWarning`.
    """

    _renamed: ClassVar[Mapping[str, str]] = {"evaluate_in": "evaluate"}

    def __init__(
        self,
        problem: Problem,
        budget_evals: int | None = None,
        time_limit: float | None = None,
        *,
        budget_work: float | None = None,
        model: str = "static",
        der_options: Mapping[str, Any] | None = None,
    ) -> None:
        self.problem = problem
        self.model = ForwardModel(problem, model, der_options)
        self.budget = Budget(problem.n_nodes, budget_evals, time_limit, budget_work)

    # -- what a solver searches ---------------------------------------------------------
    @property
    def dimension(self) -> int:
        """Number of unknowns: the N - 2 natural turning angles."""
        return self.problem.n_nodes - 2

    @property
    def scene(self) -> Scene | None:
        """The problem's scene, the one every candidate is solved in (None: the default)."""
        return self.problem.scene

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of the unknowns, each shape (dimension,): the turning
        angles the forward model takes, ``|dthbar| < pi``."""
        return np.full(self.dimension, -MAX_TURNING), np.full(self.dimension, MAX_TURNING)

    @property
    def best(self) -> np.ndarray | None:
        """The best point so far in the unknowns a solver searches: here
        :attr:`best_natural`."""
        return self.budget.best_natural

    @property
    def best_natural(self) -> np.ndarray | None:
        """Natural turning angles of the best full-rod candidate (None before the first)."""
        return self.budget.best_natural

    # -- shares -------------------------------------------------------------------------
    def share(self, fraction: float, time_fraction: float | None = None) -> Objective:
        """A counted view that may spend ``fraction`` of what is left of this objective.

        Every call through the share is a call of this objective: it counts on the same totals
        and runs the same forward model; its budget is :meth:`Budget.share` of this one's.
        Once its part is spent a call raises :class:`ShareSpent` (or :class:`BudgetExhausted`
        when the parent is spent too). A share is a context manager whose block ends, without
        an error, when its own part is spent::

            with objective.share(0.4) as part:
                search(part)  # stops at 40% of what was left; objective goes on

        Parameters
        ----------
        fraction : float
            Share of the evaluations and work left, in ``[0, 1]``.
        time_fraction : float, optional
            Share of the time left, in ``[0, 1]``; default ``fraction``.
        """
        part = copy.copy(self)  # shallow: the share runs the same forward model
        part.budget = self.budget.share(fraction, time_fraction)
        return part

    def __enter__(self) -> Objective:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> bool:
        """End the block quietly when this share's own part is spent."""
        return isinstance(error, ShareSpent) and error.share is self.budget

    # -- evaluations --------------------------------------------------------------------
    def evaluate(self, natural_turning: np.ndarray,
                 scene: Scene | None = None) -> tuple[Equilibrium, float]:
        """Forward-solve one candidate (counts one) and return its equilibrium and value,
        recorded as the best where it is; in ``scene`` instead of the problem's where given
        (for a design space whose parameters set the scene, the ``thickness`` space,
        docs/physics.md, section 12)."""
        natural = np.asarray(natural_turning, dtype=float)
        problem = self.problem
        self.budget.charge(1, problem.n_nodes)
        solve = self.model.solve if scene is None else self.model.in_scene(scene)
        eq = self.budget.timed(solve, natural, problem.dl_over_lgb, problem.theta0)
        value = self.model.value(eq)
        self.budget.record(value, natural)
        return eq, value

    def equilibrium(self, natural_turning: np.ndarray) -> Equilibrium:
        """Forward-solve one candidate (counts one evaluation) and return the equilibrium."""
        return self.evaluate(natural_turning)[0]

    def equilibrium_at(self, natural_turning: np.ndarray, dl_over_lgb: float,
                       theta0: float | None = None) -> Equilibrium:
        """Forward-solve one candidate at another ``dl_over_lgb`` or clamp angle ``theta0``
        (default the problem's; counts one evaluation).

        For tests of a design's stiffness margin (:mod:`rodbench.inverse.margin`) and of a
        design with its own clamp (:class:`~rodbench.benchmark.problem.ClampedDesign`); the
        result is not compared with the target and does not update ``best_natural``.
        """
        natural = np.asarray(natural_turning, dtype=float)
        self.budget.charge(1, self.problem.n_nodes)
        angle = self.problem.theta0 if theta0 is None else float(theta0)
        return self.budget.timed(self.model.solve, natural, float(dl_over_lgb), angle)

    def __call__(self, natural_turning: np.ndarray) -> float:
        """Value (eq. 7 error, plus the penalty if not converged and stable) of one candidate."""
        return self.evaluate(natural_turning)[1]

    def batch(self, natural_turning: np.ndarray) -> np.ndarray:
        """Values of P candidates, shape (P,), solved in one parallel batch (counts P).

        When fewer than P solves are left in the budget, the candidates that fit are solved
        and recorded, then :class:`BudgetExhausted` is raised.
        """
        naturals = np.atleast_2d(np.asarray(natural_turning, dtype=float))
        problem = self.problem
        fits = self.budget.charge(naturals.shape[0], problem.n_nodes)
        solved = naturals[:fits]
        eqs = self.budget.timed(self.model.solve_batch, solved, problem.dl_over_lgb,
                                problem.theta0)
        values = np.array([self.model.value(eq) for eq in eqs])
        i = int(np.argmin(values))
        self.budget.record(float(values[i]), solved[i])
        if fits < naturals.shape[0]:
            raise self.budget.exhausted(problem.n_nodes)
        return values

    def residuals(self, natural_turning: np.ndarray) -> np.ndarray:
        """Node residuals ``(X_i - Xhat_i) / L`` flattened, shape (2N,) (counts one)."""
        return node_residuals(self.equilibrium(natural_turning).xy, self.problem.target)

    def subrod(self, natural_tail: np.ndarray, first_edge: int) -> float:
        """Eq. (7) error of a sub-rod from edge ``first_edge`` to the free end (counts one).

        The sub-rod is clamped at node ``first_edge`` along the target's edge ``first_edge``
        (paper Fig. 4C) and only it is simulated: ``natural_tail`` holds its N - 2 -
        ``first_edge`` natural turning angles. Its deformed shape is compared with the
        target's nodes from ``first_edge`` on. A sub-rod that is not converged and stable
        gets the penalty. Sub-rod calls do not update ``best_natural``. Its work is
        ``(N - first_edge) / N`` of a full solve.
        """
        n_tail = self.problem.n_nodes - first_edge
        natural = np.asarray(natural_tail, dtype=float)
        if natural.shape != (n_tail - 2,):
            raise ValueError(f"sub-rod from edge {first_edge} needs {n_tail - 2} angles")
        self.budget.charge(1, n_tail)
        rod = self.model.subrod(first_edge)
        eq = self.budget.timed(rod.solve, natural, self.problem.dl_over_lgb, rod.theta0)
        return rod.value(eq)
