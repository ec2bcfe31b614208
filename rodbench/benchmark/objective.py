"""The counted objective: the only way a solver runs the forward model.

It counts forward solves (a batch of P shapes counts P, a sub-rod solve counts one) and their
work (a solve of an n-node rod costs n / N of a full solve), enforces the evaluation, work and
wall-time budgets, times the forward solves apart from the solver's own work, and records an
anytime trace of the best error so far. A solver that runs in stages hands each a share of
what is left (:meth:`Objective.share`): a counted view that ends earlier.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import TracebackType
from typing import Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.defaults import BUDGET_WORK as DEFAULT_BUDGET_WORK
from rodbench.model._metrics_kernels import distance_sum
from rodbench.model.der import paper_equilibrium, simulate_der
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inextensible import solve_static, solve_static_batch
from rodbench.model.metrics import node_residuals, rod_length
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

PENALTY = 1.0
"""Added to the error of a candidate whose forward solve is not a converged, stable
equilibrium, so that a solver never prefers a shape no rod can hold. Eq. (7) errors of
sensible candidates are well below 1."""


SOLVED = 1e-12
"""Eq. (7) error at which a run counts as solved: a solver may stop there with budget left;
elsewhere it spends its budget (restarting) or stops at a stationary point and says so."""


class BudgetExhausted(Exception):
    """Raised by the objective once the evaluation, work or time budget is spent."""


class ShareSpent(BudgetExhausted):
    """Raised by a share (:meth:`Objective.share`) once its own part is spent while its
    parent still has budget; the ``with`` block of the share ends there.

    Attributes
    ----------
    share : Objective
        The share whose part is spent.
    """

    def __init__(self, message: str, share: Objective) -> None:
        super().__init__(message)
        self.share = share


@dataclass(frozen=True)
class TracePoint:
    """Best error after ``n_evals`` forward solves, ``work`` full-rod equivalents and
    ``seconds`` of wall time."""

    n_evals: int
    seconds: float
    best_error: float
    work: float


@dataclass
class _Totals:
    """What a run has spent and found so far, shared by an objective and its shares."""

    start: float
    n_evals: int = 0
    n_node_evals: int = 0
    forward_seconds: float = 0.0
    best_error: float = math.inf
    best_natural: np.ndarray | None = None
    trace: list[TracePoint] = field(default_factory=list)
    next_log: int = 1


class Objective:
    """Counted forward model for one problem.

    Parameters
    ----------
    problem : Problem
        The instance; its target is what candidates are compared with.
    budget_evals : int, optional
        Largest number of forward solves. A call that would exceed it raises
        :class:`BudgetExhausted`; a batch first runs the candidates that still fit.
    time_limit : float, optional
        Wall-time budget in seconds, checked before each call. With none of the three budgets
        given, ``budget_work`` is :data:`DEFAULT_BUDGET_WORK`.
    budget_work : float, optional
        Largest work in full-rod equivalents: a solve of an n-node rod (a sub-rod of
        :meth:`subrod`) costs ``n / N``, a full-rod solve 1. Enforced like ``budget_evals``.
    model : {"static", "der"}, default "static"
        Forward model of every evaluation: rodbench's inextensible static solver
        (:func:`~rodbench.model.inextensible.solve_static`), or the paper's dynamic DER model
        (:func:`~rodbench.model.der.simulate_der`: extensible, relaxed until the free end is slower
        than a threshold), as in the paper's own searches. Only the objective changes; the
        reported error (:meth:`Problem.score`) always uses the static model.
    der_options : dict, optional
        Keyword arguments of :func:`~rodbench.model.der.simulate_der` for the DER model
        (``radius_over_dl``, default 0.1, the paper's 1 mm / 1 cm; ``tip_speed_tol``...);
        unused by the static model. With the DER model a relaxation counts as converged and
        stable by the paper's rule alone (:func:`~rodbench.model.der.paper_equilibrium`).

    Notes
    -----
    The value of a candidate is its eq. (7) error against the target, plus :data:`PENALTY`
    when its forward solve is not converged and stable. The best candidate so far (lowest
    value over full-rod evaluations) is kept in ``best_natural``; the trace records
    ``(n_evals, seconds, best_error, work)`` on every improvement and at log-spaced counts.
    ``forward_seconds`` is the wall time spent inside forward solves.

    Budgets and totals are those of the whole run: ``budget_evals``, ``budget_work`` and
    ``time_limit`` are the ``n_evals``, ``work`` and ``elapsed`` at which calls stop. A share
    (:meth:`share`) reads the same totals as its parent, so its budgets are where those totals
    end for it.
    """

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
        self.model = model
        self._der_options = dict(der_options or {})
        self._solve, self._solve_batch = _forward_model(model, self._der_options, problem.scene)
        if budget_evals is None and budget_work is None and time_limit is None:
            budget_work = DEFAULT_BUDGET_WORK
        self.budget_evals = budget_evals
        self.time_limit = time_limit
        self.budget_work = budget_work
        self._norm = problem.n_nodes * rod_length(problem.target)
        self._offset_target = np.ascontiguousarray(problem.target - problem.target[0], dtype=float)
        self._tails: dict[int, tuple[np.ndarray, float, float, Forward]] = {}
        self._parent: Objective | None = None
        self._totals = _Totals(start=time.perf_counter())

    # -- totals of the run --------------------------------------------------------------
    @property
    def n_evals(self) -> int:
        """Forward solves so far (a batch of P counts P)."""
        return self._totals.n_evals

    @property
    def n_node_evals(self) -> int:
        """Nodes of the forward solves so far (a solve of an n-node rod counts n)."""
        return self._totals.n_node_evals

    @property
    def forward_seconds(self) -> float:
        """Wall time spent inside forward solves."""
        return self._totals.forward_seconds

    @property
    def best_error(self) -> float:
        """Lowest value of a full-rod candidate so far (inf before the first)."""
        return self._totals.best_error

    @property
    def best_natural(self) -> np.ndarray | None:
        """The candidate of :attr:`best_error` (None before the first)."""
        return self._totals.best_natural

    @property
    def trace(self) -> list[TracePoint]:
        """Anytime trace of the best error, see the class notes."""
        return self._totals.trace

    # -- budget -------------------------------------------------------------------------
    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self._totals.start

    @property
    def deadline(self) -> float:
        """End of the time budget as a ``time.perf_counter()`` value (inf without one), for
        work that runs no forward solve and so must stop on its own."""
        if self.time_limit is None:
            return math.inf
        return time.perf_counter() + (self.time_limit - self.elapsed)

    @property
    def work(self) -> float:
        """Work so far in full-rod equivalents: node solves over ``N``."""
        return self.n_node_evals / self.problem.n_nodes

    def evals_left(self, nodes: int | None = None) -> int | None:
        """Solves of ``nodes`` nodes (default ``N``) that the evaluation and work budgets still
        allow; ``None`` when neither is set."""
        nodes = self.problem.n_nodes if nodes is None else nodes
        left = []
        if self.budget_evals is not None:
            left.append(self.budget_evals - self.n_evals)
        if self.budget_work is not None:
            spare = self.budget_work * self.problem.n_nodes - self.n_node_evals
            left.append(math.floor(spare / nodes + 1e-9))
        return max(min(left), 0) if left else None

    @property
    def spent(self) -> bool:
        """The next full-rod solve would raise :class:`BudgetExhausted`: the time is over or
        no solve is left."""
        return self._time_over() or self.evals_left() == 0

    @property
    def solved(self) -> bool:
        """The best full-rod candidate so far has an eq. (7) error of at most :data:`SOLVED`."""
        return self.best_error <= SOLVED

    def share(self, fraction: float, time_fraction: float | None = None) -> Objective:
        """A counted view that may spend ``fraction`` of what is left of this objective.

        Every call through the share is a call of this objective: it counts on the same totals
        (``n_evals``, ``work``, ``elapsed``, ``best_natural``, the trace) and runs the same
        forward model. Its budgets end earlier: of the evaluations, work and time left now,
        it may spend ``fraction`` (of the time ``time_fraction``, default ``fraction``)::

            budget_evals = n_evals + floor(fraction (budget_evals - n_evals))
            budget_work  = work + fraction (budget_work - work)
            time_limit   = elapsed + time_fraction (time_limit - elapsed)

        each only where this objective has that budget, so a share never exceeds its parent.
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
        time_fraction = fraction if time_fraction is None else time_fraction
        for name, value in (("fraction", fraction), ("time_fraction", time_fraction)):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {value:g}")
        part = copy.copy(self)  # shallow: the share holds the same totals and forward model
        part._parent = self
        if self.budget_evals is not None:
            left = max(self.budget_evals - self.n_evals, 0)
            part.budget_evals = self.n_evals + math.floor(fraction * left + 1e-9)
        if self.budget_work is not None:
            part.budget_work = self.work + fraction * max(self.budget_work - self.work, 0.0)
        if self.time_limit is not None:
            elapsed = self.elapsed
            part.time_limit = elapsed + time_fraction * max(self.time_limit - elapsed, 0.0)
        return part

    def __enter__(self) -> Objective:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> bool:
        """End the block quietly when this share's own part is spent."""
        return isinstance(error, ShareSpent) and error.share is self

    def _time_over(self) -> bool:
        return self.time_limit is not None and self.elapsed > self.time_limit

    def _charge(self, count: int, nodes: int) -> int:
        """Charge up to ``count`` solves of ``nodes`` nodes; returns how many fit (at least 1).

        Raises :class:`BudgetExhausted` when none fits or the time is spent.
        """
        if self._time_over():
            raise self._exhausted(f"time limit of {self.time_limit:g} s spent", nodes)
        left = self.evals_left(nodes)
        fits = count if left is None else min(count, left)
        if fits < 1:
            raise self._exhausted(self._spent_message(), nodes)
        self._totals.n_evals += fits
        self._totals.n_node_evals += fits * nodes
        return fits

    def _exhausted(self, message: str, nodes: int) -> BudgetExhausted:
        """The error of a spent budget: :class:`ShareSpent` when only this share is spent."""
        parent = self._parent
        if parent is None:
            return BudgetExhausted(message)
        if parent._time_over():
            return parent._exhausted(f"time limit of {parent.time_limit:g} s spent", nodes)
        if parent.evals_left(nodes) == 0:
            return parent._exhausted(parent._spent_message(), nodes)
        return ShareSpent(f"share spent: {message}", self)

    def _spent_message(self) -> str:
        if self.budget_evals is not None and self.n_evals >= self.budget_evals:
            return f"evaluation budget of {self.budget_evals} spent"
        return f"work budget of {self.budget_work:g} full-rod solves spent"

    def _record(self, values: np.ndarray, naturals: np.ndarray) -> None:
        i = int(np.argmin(values))
        self._record_one(float(values[i]), naturals[i])

    def _record_one(self, value: float, natural: np.ndarray) -> None:
        totals = self._totals
        improved = value < totals.best_error
        if improved:
            totals.best_error = value
            totals.best_natural = np.array(natural, dtype=float)
        if improved or totals.n_evals >= totals.next_log:
            totals.trace.append(TracePoint(totals.n_evals, self.elapsed, totals.best_error,
                                           self.work))
            while totals.next_log <= totals.n_evals:
                totals.next_log = max(totals.next_log + 1, int(totals.next_log * 1.25))

    def _value(self, eq: Equilibrium) -> float:
        """Eq. (7) against the target (``_norm`` is ``N L``), plus the penalty.

        ``eq.xy`` comes from the forward model with the target's shape, node 0 at the origin;
        the target is held shifted the same way, so the kernel needs no checks.
        """
        error = distance_sum(eq.xy, self._offset_target) / self._norm
        return error if eq.ok else error + PENALTY

    def _forward(self, solve: Callable[..., Any], *args: Any) -> Any:
        """Run one forward (or batch) solve, adding its wall time to ``forward_seconds``."""
        start = time.perf_counter()
        try:
            return solve(*args)
        finally:
            self._totals.forward_seconds += time.perf_counter() - start

    # -- evaluations --------------------------------------------------------------------
    def _evaluate(self, natural_turning: np.ndarray,
                  solve: Forward | None = None) -> tuple[Equilibrium, float]:
        natural = np.asarray(natural_turning, dtype=float)
        self._charge(1, self.problem.n_nodes)
        eq = self._forward(self._solve if solve is None else solve, natural,
                           self.problem.dl_over_lgb, self.problem.theta0)
        value = self._value(eq)
        self._record_one(value, natural)
        return eq, value

    def evaluate_in(self, natural_turning: np.ndarray,
                    scene: Scene) -> tuple[Equilibrium, float]:
        """Forward-solve one candidate in ``scene`` instead of the problem's (counts one) and
        return the equilibrium and its value, recorded as any full-rod candidate: for a
        design space whose parameters set the scene (the ``thickness`` space,
        docs/physics.md, section 12)."""
        return self._evaluate(natural_turning,
                              _forward_model(self.model, self._der_options, scene)[0])

    def equilibrium(self, natural_turning: np.ndarray) -> Equilibrium:
        """Forward-solve one candidate (counts one evaluation) and return the equilibrium."""
        return self._evaluate(natural_turning)[0]

    def equilibrium_at(self, natural_turning: np.ndarray, dl_over_lgb: float,
                       theta0: float | None = None) -> Equilibrium:
        """Forward-solve one candidate at another ``dl_over_lgb`` or clamp angle ``theta0``
        (default the problem's; counts one evaluation).

        For tests of a design's stiffness margin (:mod:`rodbench.inverse.margin`) and of a
        design with its own clamp (:class:`~rodbench.benchmark.problem.ClampedDesign`); the
        result is not compared with the target and does not update ``best_natural``.
        """
        natural = np.asarray(natural_turning, dtype=float)
        self._charge(1, self.problem.n_nodes)
        angle = self.problem.theta0 if theta0 is None else float(theta0)
        return self._forward(self._solve, natural, float(dl_over_lgb), angle)

    def __call__(self, natural_turning: np.ndarray) -> float:
        """Value (eq. 7 error, plus the penalty if not converged and stable) of one candidate."""
        return self._evaluate(natural_turning)[1]

    def batch(self, natural_turning: np.ndarray) -> np.ndarray:
        """Values of P candidates, shape (P,), solved in one parallel batch (counts P).

        When fewer than P solves are left in the budget, the candidates that fit are solved
        and recorded, then :class:`BudgetExhausted` is raised.
        """
        naturals = np.atleast_2d(np.asarray(natural_turning, dtype=float))
        fits = self._charge(naturals.shape[0], self.problem.n_nodes)
        solved = naturals[:fits]
        eqs = self._forward(
            self._solve_batch, solved, self.problem.dl_over_lgb, self.problem.theta0
        )
        values = np.array([self._value(eq) for eq in eqs])
        self._record(values, solved)
        if fits < naturals.shape[0]:
            raise self._exhausted(self._spent_message(), self.problem.n_nodes)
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
        target = self.problem.target
        n_tail = target.shape[0] - first_edge
        natural = np.asarray(natural_tail, dtype=float)
        if natural.shape != (n_tail - 2,):
            raise ValueError(f"sub-rod from edge {first_edge} needs {n_tail - 2} angles")
        self._charge(1, n_tail)
        offset, norm, angle, solve = self._tail(first_edge)
        eq = self._forward(solve, natural, self.problem.dl_over_lgb, angle)
        error = distance_sum(eq.xy, offset) / norm  # eq. (7) against the target's tail
        return error if eq.ok else error + PENALTY

    def _tail(self, first_edge: int) -> tuple[np.ndarray, float, float, Forward]:
        """The target's nodes from ``first_edge`` on, shifted to start at the origin, the
        norm ``n L`` of eq. (7) over them, the clamp angle of the sub-rod (the target's edge
        ``first_edge``) and its forward solve (in a scene, the sub-rod carries the loads
        beyond its clamp); computed once per edge."""
        if first_edge not in self._tails:
            tail = self.problem.target[first_edge:]
            d = tail[1] - tail[0]
            scene = self.problem.scene
            solve = self._solve if scene is None else _forward_model(
                self.model, self._der_options, scene.tail(first_edge, self.problem.n_nodes))[0]
            self._tails[first_edge] = (np.ascontiguousarray(tail - tail[0], dtype=float),
                                       tail.shape[0] * rod_length(tail),
                                       math.atan2(d[1], d[0]), solve)
        return self._tails[first_edge]


# -- forward models -----------------------------------------------------------------------
Forward = Callable[[np.ndarray, float, float], Equilibrium]
ForwardBatch = Callable[[np.ndarray, float, float], list[Equilibrium]]
FORWARD_MODELS = ("static", "der")
"""Names accepted by the ``model`` keyword of :class:`Objective`."""


def _scene_forward(scene: Scene) -> tuple[Forward, ForwardBatch]:
    """Single and batch static solves ``(natural, dl_over_lgb, theta0)`` in ``scene``."""

    def solve(natural: np.ndarray, dl_over_lgb: float, theta0: float) -> Equilibrium:
        return solve_scene(natural, dl_over_lgb, theta0, scene)

    def solve_batch(naturals: np.ndarray, dl_over_lgb: float, theta0: float) -> list:
        return [solve(natural, dl_over_lgb, theta0) for natural in naturals]

    return solve, solve_batch


def _forward_model(model: str, der_options: dict[str, Any],
                   scene: Scene | None = None) -> tuple[Forward, ForwardBatch]:
    """Single and batch forward solves ``(natural, dl_over_lgb, theta0)`` of ``model``, in
    ``scene`` (None: the default scene, whose static solves are :func:`solve_static`'s; the
    DER model runs every scene, held far ends included)."""
    if model == "static":
        return (solve_static, solve_static_batch) if scene is None else _scene_forward(scene)
    if model == "der":

        def der(natural: np.ndarray, dl_over_lgb: float, theta0: float) -> Equilibrium:
            return paper_equilibrium(simulate_der(natural, dl_over_lgb, theta0, scene=scene,
                                                  **der_options))

        def der_batch(naturals: np.ndarray, dl_over_lgb: float, theta0: float) -> list:
            return [der(natural, dl_over_lgb, theta0) for natural in naturals]

        return der, der_batch
    raise ValueError(f"forward model must be one of {', '.join(FORWARD_MODELS)}, got {model!r}")
