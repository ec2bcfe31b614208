"""The edge sample of ``bench branch`` (:mod:`rodbench.studies.branch_edge`): solver answers
where branches part, and ``solve_static`` against plain continuations on them."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rodbench.benchmark.suites import get_problem
from rodbench.inverse.closed_form import natural_from_target
from rodbench.studies import SampledRod
from rodbench.studies.branch_edge import (
    EDGE_FAMILIES,
    SEARCH_TARGETS,
    EdgeRod,
    reference_rods,
    save_edge_rods,
    search_problem,
)

ROOT = Path(__file__).resolve().parents[1]


def test_reference_rods_are_the_committed_answers_on_their_problems():
    rods = reference_rods(ROOT / "reports")
    assert {r.family for r in rods} <= set(EDGE_FAMILIES)
    assert {"infeasible", "tendril-sweep"} <= {r.family for r in rods}
    for r in rods[::25]:
        problem = get_problem(r.problem)
        assert r.rod.n_nodes == problem.n_nodes and np.all(np.isfinite(r.rod.natural))
        assert r.rod.dl_over_lgb == problem.dl_over_lgb and r.rod.theta0 == problem.theta0
    keys = [(r.problem, r.solver, r.rod.natural.tobytes()) for r in rods]
    assert len(set(keys)) == len(keys)


def test_search_targets_are_held_by_no_rod():
    for name, (n_nodes, length, theta0, _) in SEARCH_TARGETS.items():
        problem = search_problem(name)
        assert problem.n_nodes == n_nodes and problem.theta0 == theta0
        assert abs(problem.dl_over_lgb * (n_nodes - 1) - length) < 1e-12
        assert not natural_from_target(problem.target, problem.dl_over_lgb).stable


def test_saved_edge_rods_pad_with_nan_and_keep_the_provenance(tmp_path):
    rods = [EdgeRod(SampledRod(np.full(n - 2, 0.1 * n), 0.5, 0.3 * n), "fresh", "unreached",
                    f"unreached/x{n}@0", "cma-es", n, "budget_work=1", "done") for n in (4, 6)]
    xy = [np.arange(2.0 * r.rod.n_nodes).reshape(-1, 2) for r in rods]
    save_edge_rods(tmp_path / "edge.npz", rods, xy, [True, False])
    data = np.load(tmp_path / "edge.npz")
    assert data["natural"].shape == (2, 4) and data["reference_xy"].shape == (2, 6, 2)
    assert np.all(data["natural"][0, :2] == 0.4) and np.all(np.isnan(data["natural"][0, 2:]))
    assert np.array_equal(data["reference_xy"][1], xy[1])
    assert np.all(np.isnan(data["reference_xy"][0, 4:]))
    assert list(data["n_nodes"]) == [4, 6] and list(data["seed"]) == [4, 6]
    assert np.allclose(data["theta0"], [1.2, 1.8])
    assert list(data["reference_reached"]) == [True, False]
    assert list(data["problem"]) == ["unreached/x4@0", "unreached/x6@0"]
