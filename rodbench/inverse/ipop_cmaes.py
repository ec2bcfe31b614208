"""IPOP-CMA-ES over the natural turning angles: CMA-ES restarted with a larger population.

Hansen's covariance matrix adaptation evolution strategy through the ask/tell interface of the
``cmaes`` package: each generation of ``P`` candidates is sampled whole and evaluated in one
call (one batch of forward solves), then told back. The restart rule is that of IPOP-CMA-ES
(Auger and Hansen 2005):

- a run ends when the package's stopping tests fire (``CMA.should_stop``: the step or the
  spread of the values has collapsed, or the covariance is ill-conditioned), or when the next
  generation would take it past ``run_evals`` evaluations;
- the next run starts at ``restart_mean()`` (default: a point drawn uniformly in the box) with
  the same initial step ``sigma`` and the population ``max(round(P inc_popsize), 2)``, ``P``
  the population of the run that ended;
- each run draws its package seed ``rng.integers(2**31)`` as it starts, and the restart mean
  is drawn (by the default rule) after the run ends, so the draws are: seed, [run], mean,
  seed, [run], ...;
- the search ends when a run evaluates no generation (``run_evals`` smaller than its
  population); otherwise it lasts until the caller stops iterating or the evaluation raises
  (the objective's :class:`~rodbench.benchmark.budget.BudgetExhausted`).

Lives in the library because three searches share it: the ``cma-es`` solver and the global
and polish stages of ``closest-stable``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

Evaluate = Callable[[np.ndarray], np.ndarray]
"""Values of P candidates, shape (P, m) -> (P,), e.g. :meth:`Objective.batch`."""


@dataclass(frozen=True)
class Generation:
    """One evaluated generation: the candidates as told, shape (P, m), and their values (P,)."""

    candidates: np.ndarray
    values: np.ndarray


def ipop_cmaes(
    evaluate: Evaluate,
    mean: np.ndarray,
    sigma: float,
    rng: np.random.Generator,
    box: tuple[float, float],
    *,
    sample_in_box: bool = True,
    population: int | None = None,
    inc_popsize: float = 2.0,
    restart_mean: Callable[[], np.ndarray] | None = None,
    run_evals: int | None = None,
) -> Iterator[Generation]:
    """Generations of IPOP-CMA-ES (the module's restart rule), each evaluated and told.

    Parameters
    ----------
    evaluate : callable
        Values of a generation's candidates, lower is better.
    mean : ndarray, shape (m,)
        Mean of the first run.
    sigma : float
        Initial step of every run, radians.
    rng : numpy.random.Generator
        Source of the runs' seeds and of the default restart means.
    box : (float, float)
        Bounds ``(low, high)`` of every coordinate.
    sample_in_box : bool, default True
        True: the package samples inside the box (``CMA(bounds=...)`` resamples a candidate
        outside it). False: candidates are sampled freely, clipped to the box, and told
        clipped.
    population : int, optional
        Population of the first run; default the package's ``4 + floor(3 ln m)``.
    inc_popsize : float, default 2
        Factor of the population at each restart (1: restarts keep the population).
    restart_mean : callable, optional
        Mean of each restart; default a uniform random point of the box.
    run_evals : int, optional
        Evaluations of each run at most (whole generations only); default no limit.

    Yields
    ------
    Generation
        Each generation after it is told.
    """
    import cmaes

    low, high = box
    m = mean.size
    if restart_mean is None:
        def restart_mean() -> np.ndarray:
            return rng.uniform(low, high, m)

    bounds = np.tile([low, high], (m, 1)) if sample_in_box else None
    while True:
        optimizer = cmaes.CMA(mean=mean, sigma=sigma, bounds=bounds, population_size=population,
                              seed=int(rng.integers(2**31)))
        size, done = optimizer.population_size, 0
        while (run_evals is None or done + size <= run_evals) and not optimizer.should_stop():
            candidates = np.array([optimizer.ask() for _ in range(size)])
            if not sample_in_box:
                candidates = np.clip(candidates, low, high)
            values = evaluate(candidates)
            optimizer.tell(list(zip(candidates, values, strict=True)))
            done += size
            yield Generation(candidates, values)
        if done == 0:
            return
        population = max(round(size * inc_popsize), 2)
        mean = restart_mean()
