"""The ask/tell loop shared by the Optuna solvers (``optuna-tpe``, ``optuna-cmaes``).

Model-based black-box search over the N - 2 natural turning angles: the tree-structured Parzen
estimator (TPE) and the covariance matrix adaptation evolution strategy (CMA-ES, from the
``cmaes`` package), each trial one forward solve. Optuna's logging is silenced for the run.
The trials go on until the budget is spent; a study whose best has not improved for ``stall``
trials is replaced by a fresh one (a restart) and the best trial ever is the answer. A run's
row records the time spent in the sampler apart from the time in forward solves
(``solver_time_s``, ``forward_time_s``): a trial of TPE costs milliseconds, a forward solve
tens of microseconds.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver
from rodbench.benchmark.tuning import quiet_optuna
from rodbench.solvers._box import BOX, box_bounds


class OptunaSampler(Solver):
    """Ask/tell loop of one Optuna sampler over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    n_trials : int or None
        Trials (forward solves); ``None``: until the budget is spent.
    stall : int
        Trials without a better best after which the study restarts.
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    family = "model-based"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    parameters: ClassVar[dict[str, Any]] = {
        **BOX,
        "n_trials": None,
        "stall": 1000,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "stall": Range(50, 5000, log=True, integer=True),
    }

    def sampler(self, optuna: Any, seed: int) -> Any:
        raise NotImplementedError

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        low, high = box_bounds(p)
        n_trials = p["n_trials"]
        with quiet_optuna() as optuna:
            space = {
                f"dth{i}": optuna.distributions.FloatDistribution(low, high)
                for i in range(1, objective.dimension + 1)
            }
            trials, stalled, study = 0, 0, None
            while not objective.solved and (n_trials is None or trials < n_trials):
                if study is None or stalled >= p["stall"]:
                    sampler = self.sampler(optuna, int(rng.integers(2**31)))
                    study = optuna.create_study(direction="minimize", sampler=sampler)
                    stalled = 0
                best = objective.best_error
                trial = study.ask(space)
                study.tell(trial, objective(np.array(list(trial.params.values()))))
                stalled = 0 if objective.best_error < best else stalled + 1
                trials += 1
        return objective.best

