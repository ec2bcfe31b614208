"""``optuna-tpe``: Optuna's tree-structured Parzen estimator, one forward solve a trial."""

from __future__ import annotations

from typing import Any

from rodbench.benchmark.solver import register_solver
from rodbench.solvers._optuna import OptunaSampler


@register_solver
class OptunaTPE(OptunaSampler):
    """Optuna's tree-structured Parzen estimator (multivariate)."""

    name = "optuna-tpe"
    requires = ("optuna",)

    def sampler(self, optuna: Any, seed: int) -> Any:
        return optuna.samplers.TPESampler(seed=seed)
