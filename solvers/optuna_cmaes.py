"""``optuna-cmaes``: Optuna's CMA-ES sampler (the ``cmaes`` package), one forward solve a trial.

Optuna 4.4 dropped the sampler's own restarts; the study restarts when it stalls
(:class:`~rodbench.solvers._optuna.OptunaSampler`). ``cma-es`` is the same method on the
``cmaes`` package directly, with IPOP restarts and a generation per batch, without Optuna's
per-trial bookkeeping.
"""

from __future__ import annotations

from typing import Any

from rodbench.benchmark.solver import register_solver
from rodbench.solvers._optuna import OptunaSampler


@register_solver
class OptunaCMAES(OptunaSampler):
    """Optuna's CMA-ES sampler (the ``cmaes`` package)."""

    name = "optuna-cmaes"
    requires = ("optuna", "cmaes")

    def sampler(self, optuna: Any, seed: int) -> Any:
        return optuna.samplers.CmaEsSampler(seed=seed)
