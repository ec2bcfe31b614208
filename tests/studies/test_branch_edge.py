"""The edge sample of ``bench branch`` (:mod:`rodbench.studies.branch_edge`): solver answers
where branches part, and ``solve_static`` against plain continuations on them."""

from __future__ import annotations

import numpy as np
import pytest
from shared_inputs import ROOT

from rodbench.benchmark.suites import get_problem
from rodbench.inverse.closed_form import natural_from_target
from rodbench.model.inextensible import follow_load, solve_static
from rodbench.studies import SampledRod
from rodbench.studies.branch_edge import (
    EDGE_FAMILIES,
    SEARCH_TARGETS,
    EdgeRod,
    reference_rods,
    save_edge_rods,
    search_problem,
)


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


# The branch at the stability edge. Two designs of the edge sample of `bench branch`
# on which plain continuations in 400 and 4000 load steps both end in a fold at the same load
# fraction (to 1e-8), while `solve_static`'s careful continuation (run where the fast one stops
# short of full load) stepped over the fold onto another branch and said nothing; the plain
# continuation in equal steps now decides there, and the fold is flagged.
# 1. `cma-es`, seed 1, 10 000 evaluations on edge-search/tilted-1.0 (a straight soft rod
#    pointing up at 1 rad from its clamp, N = 21, L/L_gb = 18, which no rod holds): the
#    continuations fold at load 0.80662; `solve_static` ended 0.027 L from their last stable
#    shape, smallest pivot 0.033, with no fold.
SEARCH_NATURAL = np.array([
    -0.9041579599125603, 0.8360156527894645, 0.1433690072323942, 1.5701841650507629,
    1.0222052118547786, -1.3980188566262586, -1.3286956535832315, -0.6368527426965335,
    -0.7817884832423424, -1.5664974905243987, 1.5694681230646552, -1.5664678521831275,
    -1.1432923448289873, 1.5696936976347562, -1.5685539708887815, -0.19728667740395067,
    -1.560860718961383, 1.569549423845219, 1.569219034480825,
])
SEARCH_RATIO, SEARCH_THETA0 = 0.9, 1.0
# 2. `statics` (seed 3613048882) on infeasible/tilted-34 in reports/reference-infeasible
#    (N = 41, L/L_gb = 4, clamp at 0.6 rad): the continuations fold at load 0.89102;
#    `solve_static` ended 0.45 L away, smallest pivot 6.6e-9, with no fold.
TILTED_NATURAL = np.array([
    -0.25619861959454016, 1.2440955301023164, -1.405105338303365, 1.1089778486503674,
    2.0203970049776934, 3.0934946628687796, 1.5549814077735802, -0.9318512099286546,
    0.29786696416882147, 0.5173178843104798, 0.2751356334776618, -1.1769685669979666,
    1.3209755681237674, -0.500709727712689, 0.4544222908318684, 2.2356934590744917,
    2.5965654422375746, 1.246345846581159, -0.6452411162221421, 0.8273069736913017,
    0.929916051927688, 1.7479399170117405, 2.501440757690096, 1.0965726672046678,
    1.407523199554756, 2.4609666806019908, 1.5635569013022124, 0.5042991865400445,
    0.3299597868807159, 0.08356508324020606, 0.26058756982636727, 0.5754654847069837,
    -0.9450541756465581, -0.463910722225481, 0.14241041598704132, 0.7989300737934997,
    1.916379876263992, 2.239823118028719, -0.10723995489824416,
])
TILTED_RATIO, TILTED_THETA0 = 0.1, 0.6
# 3. `cma-es`, seed 0, 10 000 evaluations on edge-search/tilted-1.2 (N = 21, L/L_gb = 18, clamp
#    at 1.2 rad): the continuations fold at load 0.98294; the fast continuation's long early
#    steps jumped 0.2 L onto another branch at a load of 0.12 (its tangent changed by 1.05 of
#    itself in one step) and it reached full load 0.28 L away, with no fold.
SEARCH_2_NATURAL = np.array([
    0.11133198880747229, -1.5621303773815558, 1.5576221404050707,
    1.2502304195370393, 0.10362421652607434, 1.5655608310490672,
    -0.5721836957794282, -1.5617635670062961, -0.17439405120680881,
    -0.3694383855193059, -1.5541479221200976, 1.5603004771407334,
    -1.563637222329376, -0.0686800084653142, -1.1938894825796162,
    1.52262249454996, -1.5656704723844364, -1.5546931970580649,
    -1.5043143551086982,
])
SEARCH_2_RATIO, SEARCH_2_THETA0 = 0.9, 1.2
EDGE_FOLDS = {
    "search": (SEARCH_NATURAL, SEARCH_RATIO, SEARCH_THETA0, 0.80662),
    "tilted-34": (TILTED_NATURAL, TILTED_RATIO, TILTED_THETA0, 0.89102),
    "search-2": (SEARCH_2_NATURAL, SEARCH_2_RATIO, SEARCH_2_THETA0, 0.98294),
}


def _fold_load(case: str) -> float:
    natural, ratio, theta0, _ = EDGE_FOLDS[case]
    coarse, fine = (follow_load(natural, ratio, theta0, steps=s) for s in (400, 4000))
    assert coarse.fold and fine.fold and abs(coarse.fold_load - fine.fold_load) < 1e-6
    return fine.fold_load


@pytest.mark.parametrize("case", list(EDGE_FOLDS))
def test_plain_continuations_fold_at_the_same_load(case):
    assert abs(_fold_load(case) - EDGE_FOLDS[case][3]) < 1e-5


@pytest.mark.parametrize("case", list(EDGE_FOLDS))
def test_solve_static_flags_the_fold_plain_continuations_find(case):
    natural, ratio, theta0, _ = EDGE_FOLDS[case]
    eq = solve_static(natural, ratio, theta0)
    assert eq.fold and abs(eq.fold_load - _fold_load(case)) < 1e-4


@pytest.mark.parametrize("delta", [0.05, 0.02, 0.01])
def test_continuations_follow_natural_hairpins(delta):
    # Natural turning angles pi - delta (answers of gauss-newton and space-lm on infeasible
    # and unreached targets have them) leave a round-off residual up to 1e-4 at zero load;
    # the plain continuations must still start, reach full load and agree with solve_static.
    natural = np.zeros(39)
    natural[[5, 20]] = np.pi - delta
    natural[[12, 30]] = -(np.pi - delta)
    eq = solve_static(natural, 0.1, 0.5 * np.pi)
    ref = follow_load(natural, 0.1, 0.5 * np.pi, steps=400)
    assert eq.ok and not eq.fold and ref.converged
    assert np.abs(eq.xy - ref.xy).max() / 40 < 1e-12


def test_a_hairpin_beyond_round_off_is_not_converged():
    natural = np.zeros(39)
    natural[[5, 20]] = np.pi - 0.005
    assert not solve_static(natural, 0.1, 0.5 * np.pi).ok
