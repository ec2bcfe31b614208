"""Small problems, a slow run and the plug-in solvers' registration for the runner and report
tests.

The solvers themselves live in :mod:`runner_plugins`; :func:`plugin_solvers` registers them for
the duration of a block. :func:`slow_run` is what the resume test runs in a subprocess and kills
mid-way.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import register_solver, solver_registry
from rodbench.model.inextensible import solve_static
from rodbench.runner import make_tasks, run_tasks


@contextmanager
def plugin_solvers() -> Iterator[None]:
    """Register the test solvers of :mod:`runner_plugins` inside the block, remove them after."""
    plugins = importlib.import_module("runner_plugins")
    for cls in plugins.SOLVERS:
        register_solver(cls)
    try:
        yield
    finally:
        for cls in plugins.SOLVERS:
            solver_registry.unregister(cls.name)


def make_problems(count: int, seed: int = 0) -> list[Problem]:
    """Small feasible problems: smooth random natural shapes, forward-solved, two families."""
    rng = np.random.default_rng(seed)
    problems = []
    for i in range(count):
        n_nodes = int(rng.integers(12, 20))
        knots = rng.uniform(-np.pi / 5, np.pi / 5, size=4)
        natural = np.interp(np.linspace(0, 3, n_nodes - 2), np.arange(4), knots)
        dl_over_lgb = float(rng.uniform(0.05, 0.15))
        target = solve_static(natural, dl_over_lgb).xy
        family = ("test-a", "test-b")[i % 2]
        problems.append(Problem(family, f"p{i}", seed, target, dl_over_lgb, natural=natural,
                                feasible=True, description="smooth random test shape"))
    return problems


def slow_run(directory: str) -> None:
    """Twelve tasks of about half a second each, two workers."""
    with plugin_solvers():
        tasks = make_tasks(make_problems(6), ["test-search"], seeds=2,
                           params={"test-search": {"delay": 0.06}})
        run_tasks(tasks, directory, workers=2)
