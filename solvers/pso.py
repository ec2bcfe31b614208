"""``pso``: global-best particle swarm optimisation with pyswarms.

Another heuristic of the paper's section 5: a swarm of candidate natural shapes moves through
the box of turning angles, each particle pulled towards its own best and the swarm's best
position (``pyswarms.single.GlobalBestPSO``). The whole swarm is one batch of forward solves.

pyswarms draws from the global ``numpy.random`` state and reconfigures logging whenever it is
imported or an optimizer is built; this wrapper seeds and restores the former, and points the
``LOG_CFG`` variable at ``pyswarms_logging.yaml`` for the latter.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register

LOGGING_CONFIG = Path(__file__).with_name("pyswarms_logging.yaml")


@contextmanager
def isolated_pyswarms(seed: int) -> Iterator[None]:
    """Seed ``numpy.random`` and hand pyswarms a quiet logging config; restore both after."""
    state = np.random.get_state()  # noqa: NPY002 - pyswarms draws from the legacy global state
    previous = os.environ.get("LOG_CFG")
    os.environ["LOG_CFG"] = str(LOGGING_CONFIG)
    np.random.seed(seed)  # noqa: NPY002
    try:
        yield
    finally:
        np.random.set_state(state)  # noqa: NPY002
        if previous is None:
            del os.environ["LOG_CFG"]
        else:
            os.environ["LOG_CFG"] = previous


@register
class ParticleSwarm(Solver):
    """``GlobalBestPSO`` over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    n_particles : int
        Swarm size (one batch of forward solves per iteration).
    iters : int
        Iterations.
    c1, c2, w : float
        Cognitive and social coefficients and inertia weight.
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    name = "pso"
    family = "heuristic"
    requires = ("pyswarms",)
    parameters: ClassVar[dict[str, Any]] = {
        "n_particles": 40,
        "iters": 500,
        "c1": 0.5,
        "c2": 0.3,
        "w": 0.9,
        "dth_min": -np.pi / 2,
        "dth_max": np.pi / 2,
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        m = problem.n_nodes - 2
        with isolated_pyswarms(int(rng.integers(2**32))):
            from pyswarms.single import GlobalBestPSO

            optimizer = GlobalBestPSO(
                n_particles=int(p["n_particles"]),
                dimensions=m,
                options={"c1": p["c1"], "c2": p["c2"], "w": p["w"]},
                bounds=(np.full(m, p["dth_min"]), np.full(m, p["dth_max"])),
            )
            _, position = optimizer.optimize(objective.batch, iters=int(p["iters"]), verbose=False)
        return np.asarray(position)
