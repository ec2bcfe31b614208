"""The ask/tell loop shared by the Optuna solvers (``optuna-tpe``, ``optuna-cmaes``).

Model-based black-box search over the N - 2 natural turning angles: the tree-structured Parzen
estimator (TPE) and the covariance matrix adaptation evolution strategy (CMA-ES, from the
``cmaes`` package), each trial one forward solve. Optuna's logging is silenced for the run.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver


@contextmanager
def quiet_optuna() -> Iterator[Any]:
    """Import optuna with its logging at WARNING; restore the former verbosity after."""
    import optuna

    verbosity = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        yield optuna
    finally:
        optuna.logging.set_verbosity(verbosity)


class OptunaSampler(Solver):
    """Ask/tell loop of one Optuna sampler over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    n_trials : int
        Trials (forward solves).
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    family = "model-based"
    parameters: ClassVar[dict[str, Any]] = {
        "n_trials": 500,
        "dth_min": -np.pi / 2,
        "dth_max": np.pi / 2,
    }

    def sampler(self, optuna: Any, seed: int) -> Any:
        raise NotImplementedError

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        with quiet_optuna() as optuna:
            space = {
                f"dth{i}": optuna.distributions.FloatDistribution(p["dth_min"], p["dth_max"])
                for i in range(1, problem.n_nodes - 1)
            }
            study = optuna.create_study(
                direction="minimize", sampler=self.sampler(optuna, int(rng.integers(2**31)))
            )
            for _ in range(int(p["n_trials"])):
                trial = study.ask(space)
                study.tell(trial, objective(np.array(list(trial.params.values()))))
            return np.array(list(study.best_params.values()))

