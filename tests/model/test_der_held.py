"""The DER model with a held far end (rodbench.model.der, docs/physics.md, section 10): the
independent check of the static solver of rods clamped or pinned at both ends."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.benchmark.family import get_family
from rodbench.benchmark.objective import Objective
from rodbench.errors import InputError
from rodbench.model import _der_kernels as kernels
from rodbench.model.der import simulate_der
from rodbench.model.held import solve_held
from rodbench.model.scene import Scene

COLUMN_NODES = 41
"""Nodes of the compressed column of the buckling check."""


def column(n_nodes: int = COLUMN_NODES) -> np.ndarray:
    """A nearly straight natural shape, curvature ``-0.01 cos(2 pi s)`` per L (as in
    tests/model/test_held.py): the imperfection that picks the way the column buckles."""
    s = np.linspace(0.0, 1.0, n_nodes - 2)
    bump = -0.01 / (n_nodes - 1) * np.cos(2.0 * np.pi * s)
    return bump - bump.mean()


def relative(a, b) -> float:
    return float(np.linalg.norm(np.subtract(a, b)) / np.linalg.norm(b))


def test_held_nodes_drop_out_of_the_gradient_and_hessian():
    # the free coordinates of a held rod are the first ones of the free rod's: its gradient and
    # band are the free rod's, cut where the held nodes begin
    rng = np.random.default_rng(3)
    n_nodes, ks = 9, 41.0
    xy = np.empty((n_nodes, 2))
    kernels.natural_positions(rng.uniform(-0.6, 0.6, n_nodes - 2), 0.2, xy)
    xy[2:] += rng.normal(0.0, 0.05, (n_nodes - 2, 2))
    kappabar = 2.0 * np.tan(0.5 * rng.uniform(-0.4, 0.4, n_nodes - 2))
    loads = (rng.uniform(0.1, 0.3, n_nodes), rng.uniform(0.5, 2.0, n_nodes - 2),
             rng.uniform(0.5, 2.0, n_nodes - 1), rng.normal(0.0, 0.1, (n_nodes, 2)))
    n = 2 * (n_nodes - 2)
    grad, band = np.empty(n), np.empty((n, kernels.BW + 1))
    kernels.gradient_hessian(xy, kappabar, ks, *loads, grad, band, True)
    for free in (n_nodes - 1, n_nodes - 2):
        m = 2 * (free - 2)
        cut, cut_band = np.empty(m), np.empty((m, kernels.BW + 1))
        kernels.gradient_hessian(xy, kappabar, ks, *loads, cut, cut_band, True)
        assert np.array_equal(cut, grad[:m])
        for i in range(m):  # band entries inside the cut matrix
            inside = min(kernels.BW, m - 1 - i) + 1
            assert np.array_equal(cut_band[i, :inside], band[i, :inside])
            assert not cut_band[i, inside:].any()


@pytest.mark.parametrize("family", ["clamped-clamped", "clamped-pinned"])
def test_the_der_model_agrees_with_the_statics_on_the_held_families(family):
    # at r / dl = 0.01 (strain below 7e-7) the extensible dynamic model relaxes to the static
    # shape within 1e-4 dl at every node (the 12 instances: 2.5e-6 to 2.2e-5 dl) and to its
    # reaction within 1e-4 relative (1.7e-8 to 1.2e-5)
    for instance in get_family(family).instances():
        problem = get_family(family).make(instance)
        static = solve_held(problem.natural, problem.dl_over_lgb, problem.theta0,
                            problem.scene)
        der = simulate_der(problem.natural, problem.dl_over_lgb, problem.theta0,
                           radius_over_dl=0.01, scene=problem.scene)
        assert der.converged and der.stable, problem.name
        gap = np.hypot(*(der.xy - problem.target).T).max()
        assert gap < 1e-4, (problem.name, gap)
        assert relative(der.info["reaction"], static.info["reaction"]) < 1e-4, problem.name
        far = (problem.n_nodes - 1) * np.array(problem.scene.far_end[:2])
        assert np.array_equal(der.xy[-1], far)


@pytest.mark.parametrize(("support", "far_end"), [("clamped-clamped", (0.9, 0.0, 0.0)),
                                                   ("clamped-pinned", (0.9, 0.0))])
def test_a_buckled_column_tends_to_the_static_one_as_the_rod_stiffens_in_stretch(support,
                                                                               far_end):
    # ends brought together to 0.9 L, no weight: the column buckles; the DER shape misses the
    # static one by the stretching strain, ~ (r/dl)^2: measured 2.1e-4, 2.3e-5, 2.1e-6 dl
    # (clamped) and 1.1e-4, 1.2e-5, 1.1e-6 dl (pinned) at r/dl = 0.03, 0.01, 0.003; the
    # reaction within 3e-6 relative
    natural = column()
    scene = Scene(support=support, far_end=far_end, gravity_scale=0.0)
    static = solve_held(natural, 0.05, 0.0, scene)
    assert static.ok and static.xy[COLUMN_NODES // 2, 1] < -5.0  # buckled, down by 0.17 L
    gaps = []
    for radius in (0.03, 0.01, 0.003):
        der = simulate_der(natural, 0.05, 0.0, radius_over_dl=radius, scene=scene)
        assert der.converged and der.stable
        gaps.append(np.hypot(*(der.xy - static.xy).T).max())
        assert relative(der.info["reaction"], static.info["reaction"]) < 1e-5
    assert gaps[0] < 3e-4 and gaps[0] / gaps[1] > 6.0 and gaps[1] / gaps[2] > 6.0
    if support == "clamped-clamped":  # the whole last edge is held at the far clamp's angle
        assert np.allclose(der.xy[-1] - der.xy[-2], (1.0, 0.0), atol=1e-15)


def test_the_counted_objective_runs_the_der_model_in_a_held_scene():
    problem = get_family("clamped-pinned").make("span-00")
    objective = Objective(problem, budget_evals=5, model="der",
                          der_options={"radius_over_dl": 0.01})
    error = objective(problem.natural)
    assert objective.budget.n_evals == 1 and 0.0 < error < 1e-6


@pytest.mark.parametrize(("n_nodes", "support", "far_end", "match"), [
    (4, "clamped-clamped", (0.5, 0.0, 0.0), "no free node"),
    (3, "clamped-pinned", (0.5, 0.0), "no free node"),
    (10, "clamped-clamped", (0.99, 0.0, np.pi), "further from the clamp"),
])
def test_a_held_rod_it_cannot_hold_is_refused(n_nodes, support, far_end, match):
    with pytest.raises(InputError, match=match):
        simulate_der(np.zeros(n_nodes - 2) + 0.01, 0.1, 0.0,
                     scene=Scene(support=support, far_end=far_end))
