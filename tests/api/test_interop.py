"""rodbench problems outside rodbench: :func:`rodbench.blackbox` counts as a run counts, and
the ``ioh`` adapter logs the eq. (7) errors rodbench gives."""

from __future__ import annotations

import importlib.util
import json

import numpy as np
import pytest
from shared_inputs import tiny_problem, unreachable_problem

import rodbench
from rodbench.benchmark.objective import PENALTY, Objective
from rodbench.errors import InputError
from rodbench.interop import IOH_INSTALL, ioh_name, ioh_problem, read_ioh


def candidates(problem, count: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-0.6, 0.6, (count, problem.n_nodes - 2))


def test_blackbox_counts_as_the_runner_does():
    """The same vectors, one by one and as a batch, give the same count and the same best as
    the counted objective every runner task uses."""
    problem = tiny_problem()
    points = candidates(problem, 9)
    box = rodbench.blackbox(problem, budget_evals=100)
    run = Objective(problem, budget_evals=100)
    for x in points[:4]:
        assert box(x) == run(x)
    np.testing.assert_array_equal(box.batch(points[4:]), run.batch(points[4:]))
    assert box.n_evals == run.budget.n_evals == 9
    assert box.best_value == run.best_error
    np.testing.assert_array_equal(box.best_x, run.best_natural)
    assert box.objective.budget.work == run.budget.work


def test_blackbox_describes_the_problem():
    box = rodbench.blackbox(tiny_problem())
    assert box.dimension == 4
    lower, upper = box.bounds
    np.testing.assert_array_equal(lower, np.full(4, -np.pi / 2))
    np.testing.assert_array_equal(upper, np.full(4, np.pi / 2))
    assert box.optimum is None  # tiny_problem does not say whether a rod holds it
    assert rodbench.blackbox(unreachable_problem()).optimum is None
    exact = rodbench.blackbox("random-smooth/00")
    assert exact.optimum == 0.0 and exact(exact.problem.natural) < 1e-12
    assert rodbench.blackbox("infeasible/upright-3").best_known is not None
    with pytest.raises(InputError, match="shape"):
        box(np.zeros(5))


def test_blackbox_budget_ends_like_a_run():
    box = rodbench.blackbox(tiny_problem(), budget_evals=3)
    box.batch(candidates(box.problem, 2))
    with pytest.raises(rodbench.BudgetExhausted):
        box.batch(candidates(box.problem, 2, seed=1))
    assert box.n_evals == 3


def test_ioh_random_search_logs_the_eq7_error_of_its_best_point(tmp_path):
    ioh = pytest.importorskip("ioh")
    problem = unreachable_problem(12)
    f = ioh_problem(problem, budget_evals=200)
    logger = ioh.logger.Analyzer(root=str(tmp_path), folder_name="logs",
                                 algorithm_name="random-search", store_positions=True)
    f.attach_logger(logger)
    rng = np.random.default_rng(3)
    for _ in range(2):
        for _ in range(60):
            f(rng.uniform(f.bounds.lb, f.bounds.ub))
        f.reset()
    logger.close()
    (index,) = (tmp_path / "logs").glob("IOHprofiler_*.json")
    meta = json.loads(index.read_text())
    assert meta["function_name"] == ioh_name(problem)
    runs = meta["scenarios"][0]["runs"]
    assert [r["evals"] for r in runs] == [60, 60]
    for run in runs:
        x = np.array(run["best"]["x"])
        score = problem.score(x)
        error = score.error + (0.0 if score.converged and score.stable else PENALTY)
        assert run["best"]["y"] == pytest.approx(error, rel=1e-12, abs=0)
    table = read_ioh(tmp_path / "logs")
    assert set(table["run"]) == {0, 1}
    for run, logged in table.groupby("run"):
        assert logged["raw_y"].min() == pytest.approx(runs[run]["best"]["y"], rel=1e-9)
        assert logged["evaluations"].is_monotonic_increasing
    assert {f"x{i}" for i in range(10)} <= set(table.columns)


def test_ioh_knows_the_optimum_where_rodbench_does():
    pytest.importorskip("ioh")
    f = ioh_problem("random-smooth/00")
    assert f.optimum.y == 0.0
    assert f.meta_data.n_variables == 92


def test_without_ioh_the_adapter_says_what_to_install(monkeypatch):
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "ioh" else find_spec(name, *a))
    with pytest.raises(InputError) as missing:
        ioh_problem(tiny_problem())
    assert str(missing.value) == IOH_INSTALL


def test_read_ioh_refuses_a_folder_without_a_log(tmp_path):
    with pytest.raises(InputError, match="IOHprofiler"):
        read_ioh(tmp_path)
