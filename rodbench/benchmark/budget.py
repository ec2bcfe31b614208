"""The budget of a run: what it may spend, what it has spent, and the best it has found.

A :class:`Budget` counts forward solves (a batch of P shapes counts P, a sub-rod solve counts
one) and their work (a solve of an n-node rod costs n / N of a full solve), enforces the
evaluation, work and wall-time limits, times the forward solves apart from the solver's own
work, and records an anytime trace of the best error so far. A share (:meth:`Budget.share`)
reads and adds to the same totals and ends earlier. The counted
:class:`~rodbench.benchmark.objective.Objective` charges its budget before every forward solve.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rodbench.defaults import BUDGET_WORK as DEFAULT_BUDGET_WORK

SOLVED = 1e-12
"""Eq. (7) error at which a run counts as solved: a solver may stop there with budget left;
elsewhere it spends its budget (restarting) or stops at a stationary point and says so."""


class BudgetExhausted(Exception):
    """Raised by the objective once the evaluation, work or time budget is spent."""


class ShareSpent(BudgetExhausted):
    """Raised by a share (:meth:`Budget.share`) once its own part is spent while its parent
    still has budget; the ``with`` block of the share ends there.

    Attributes
    ----------
    share : Budget
        The budget of the share whose part is spent.
    """

    def __init__(self, message: str, share: Budget) -> None:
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
    """What a run has spent and found so far, shared by a budget and its shares."""

    start: float
    n_evals: int = 0
    n_node_evals: int = 0
    forward_seconds: float = 0.0
    best_error: float = math.inf
    best_natural: np.ndarray | None = None
    trace: list[TracePoint] = field(default_factory=list)
    next_log: int = 1


class Budget:
    """Limits and totals of one run on an N-node rod.

    Parameters
    ----------
    n_nodes : int
        Nodes N of the full rod: a solve of N nodes costs one unit of work.
    budget_evals : int, optional
        Largest number of forward solves. A charge that would exceed it raises
        :class:`BudgetExhausted`; a batch first runs the candidates that still fit.
    time_limit : float, optional
        Wall-time budget in seconds, checked before each charge. With none of the three
        limits given, ``budget_work`` is :data:`~rodbench.defaults.BUDGET_WORK`.
    budget_work : float, optional
        Largest work in full-rod equivalents: a solve of an n-node rod costs ``n / N``.

    Notes
    -----
    Limits and totals are those of the whole run: ``budget_evals``, ``budget_work`` and
    ``time_limit`` are the ``n_evals``, ``work`` and ``elapsed`` at which charges stop. A
    share (:meth:`share`) reads the same totals as its parent, so its limits are where those
    totals end for it. The best full-rod candidate so far is ``best_natural`` (its value
    ``best_error``); the trace records ``(n_evals, seconds, best_error, work)`` on every
    improvement and at log-spaced counts; ``forward_seconds`` is the wall time spent inside
    forward solves.
    """

    def __init__(self, n_nodes: int, budget_evals: int | None = None,
                 time_limit: float | None = None, budget_work: float | None = None) -> None:
        if budget_evals is None and budget_work is None and time_limit is None:
            budget_work = DEFAULT_BUDGET_WORK
        self.n_nodes = n_nodes
        self.budget_evals = budget_evals
        self.time_limit = time_limit
        self.budget_work = budget_work
        self._parent: Budget | None = None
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
    def work(self) -> float:
        """Work so far in full-rod equivalents: node solves over ``N``."""
        return self.n_node_evals / self.n_nodes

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
        """The natural turning angles of :attr:`best_error` (None before the first)."""
        return self._totals.best_natural

    @property
    def solved(self) -> bool:
        """The best full-rod candidate so far has an eq. (7) error of at most :data:`SOLVED`."""
        return self.best_error <= SOLVED

    @property
    def trace(self) -> list[TracePoint]:
        """Anytime trace of the best error, see the class notes."""
        return self._totals.trace

    # -- limits -------------------------------------------------------------------------
    @property
    def elapsed(self) -> float:
        """Wall time since the run began, seconds."""
        return time.perf_counter() - self._totals.start

    @property
    def deadline(self) -> float:
        """End of the time budget as a ``time.perf_counter()`` value (inf without one), for
        work that runs no forward solve and so must stop on its own."""
        if self.time_limit is None:
            return math.inf
        return time.perf_counter() + (self.time_limit - self.elapsed)

    def evals_left(self, nodes: int | None = None) -> int | None:
        """Solves of ``nodes`` nodes (default ``N``) that the evaluation and work limits still
        allow; ``None`` when neither is set."""
        nodes = self.n_nodes if nodes is None else nodes
        left = []
        if self.budget_evals is not None:
            left.append(self.budget_evals - self.n_evals)
        if self.budget_work is not None:
            spare = self.budget_work * self.n_nodes - self.n_node_evals
            left.append(math.floor(spare / nodes + 1e-9))
        return max(min(left), 0) if left else None

    @property
    def spent(self) -> bool:
        """The next full-rod solve would raise :class:`BudgetExhausted`: the time is over or
        no solve is left."""
        return self._time_over() or self.evals_left() == 0

    def share(self, fraction: float, time_fraction: float | None = None) -> Budget:
        """A budget that may spend ``fraction`` of what is left of this one.

        The share counts on the same totals (``n_evals``, ``work``, ``elapsed``,
        ``best_natural``, the trace). Its limits end earlier: of the evaluations, work and
        time left now, it may spend ``fraction`` (of the time ``time_fraction``, default
        ``fraction``)::

            budget_evals = n_evals + floor(fraction (budget_evals - n_evals))
            budget_work  = work + fraction (budget_work - work)
            time_limit   = elapsed + time_fraction (time_limit - elapsed)

        each only where this budget has that limit, so a share never exceeds its parent.
        Once its part is spent a charge raises :class:`ShareSpent` (or
        :class:`BudgetExhausted` when the parent is spent too).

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
        part = copy.copy(self)  # shallow: the share holds the same totals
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

    # -- charging and recording ---------------------------------------------------------
    def charge(self, count: int, nodes: int) -> int:
        """Charge up to ``count`` solves of ``nodes`` nodes; returns how many fit (at least 1).

        Raises :class:`BudgetExhausted` (:class:`ShareSpent` where only this share is spent)
        when none fits or the time is spent.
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

    def exhausted(self, nodes: int) -> BudgetExhausted:
        """The error to raise once a charge of solves of ``nodes`` nodes fitted only in part."""
        return self._exhausted(self._spent_message(), nodes)

    def record(self, value: float, natural: np.ndarray) -> None:
        """Record the value of one full-rod candidate: the best so far and the trace."""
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

    def timed(self, solve: Callable[..., Any], *args: Any) -> Any:
        """Run one forward (or batch) solve, adding its wall time to ``forward_seconds``."""
        start = time.perf_counter()
        try:
            return solve(*args)
        finally:
            self._totals.forward_seconds += time.perf_counter() - start

    def _time_over(self) -> bool:
        return self.time_limit is not None and self.elapsed > self.time_limit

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
