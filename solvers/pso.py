"""``pso``: global-best particle swarm optimisation with pyswarms.

Another heuristic of the paper's section 5: a swarm of candidate natural shapes moves through
the box of turning angles, each particle pulled towards its own best and the swarm's best
position (``pyswarms.single.GlobalBestPSO``). The whole swarm is one batch of forward solves.
The run lasts until the budget is spent: a swarm whose best improves by less than ``ftol``
(relative) for ``stall`` iterations in a row is replaced by a fresh one (a restart), and the
best position ever evaluated is the answer.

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
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.solvers._box import BOX, box_bounds

LOGGING_CONFIG = Path(__file__).with_name("pyswarms_logging.yaml")
UNBOUNDED = 10**9
"""Iterations of a swarm when only a time limit bounds the run."""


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


@register_solver
class ParticleSwarm(Solver):
    """``GlobalBestPSO`` over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    n_particles : int
        Swarm size (one batch of forward solves per iteration).
    iters : int or None
        Iterations in all, restarts included; ``None``: until the budget is spent.
    c1, c2, w : float
        Cognitive and social coefficients and inertia weight.
    ftol, stall : float, int
        A swarm restarts when its best improves by less than ``ftol`` times its value for
        ``stall`` consecutive iterations (pyswarms' ``ftol`` and ``ftol_iter``).
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    name = "pso"
    family = "heuristic"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    requires = ("pyswarms",)
    parameters: ClassVar[dict[str, Any]] = {
        **BOX,
        "n_particles": 40,
        "iters": None,
        "c1": 0.5,
        "c2": 0.3,
        "w": 0.9,
        "ftol": 1e-6,
        "stall": 100,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "n_particles": Range(10, 300, log=True, integer=True),
        "c1": Range(0.1, 2.5),
        "c2": Range(0.1, 2.5),
        "w": Range(0.3, 1.0),
        "stall": Range(10, 500, log=True, integer=True),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        m = objective.dimension
        low, high = box_bounds(p)
        n_particles = int(p["n_particles"])
        iters_left = p["iters"]
        with isolated_pyswarms(int(rng.integers(2**32))):
            from pyswarms.single import GlobalBestPSO

            while not objective.solved and (iters_left is None or iters_left > 0):
                optimizer = GlobalBestPSO(
                    n_particles=n_particles,
                    dimensions=m,
                    options={"c1": p["c1"], "c2": p["c2"], "w": p["w"]},
                    bounds=(np.full(m, low), np.full(m, high)),
                    ftol=float(p["ftol"]),
                    ftol_iter=int(p["stall"]),
                )
                left = objective.budget.evals_left()
                iters = -(-left // n_particles) if left is not None else UNBOUNDED
                if iters_left is not None:
                    iters = min(iters, iters_left)
                optimizer.optimize(objective.batch, iters=max(iters, 1), verbose=False)
                if iters_left is not None:
                    iters_left -= len(optimizer.cost_history)
        return objective.best
