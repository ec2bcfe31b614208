"""Which equilibrium ``solve_static`` returns: the slowly-loaded branch, certified or followed.

The reference is :func:`rodbench.model.inextensible.follow_load`, a plain continuation in
equal load steps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rodbench
from rodbench.model._branch_kernels import trig_bounds
from rodbench.model.inextensible import follow_load
from rodbench.studies import CANTILEVER, TOTAL_TURNING, random_knots, spline_turning
from rodbench.studies.branch import node_distance

# A soft rod (N = 40, L/L_gb = 14.67, dl/L_gb = 0.376) on which the strict full-load Newton of
# rodbench 0.1 (commit a8b4b2d) ends 0.118 L away from the slowly-loaded branch, on another
# stable equilibrium. Found by a seeded search: numpy default_rng(7), 3000 rods with N uniform
# in [10, 100], L/L_gb log-uniform in [1, 50], theta0 uniform; this is rod 2459 (natural angles
# normal with a random scale), the smallest N of the four rods where that Newton and a
# 400-step continuation differ by more than 1e-3 L.
SOFT_NATURAL = np.array([
    -0.4210217755521139, 0.5552770563464302, 0.07636222853112877, 0.7343119590083841,
    0.19313371216637923, 0.35654249321240294, -0.24367566899452858, 0.8391486906736647,
    1.0957936867305043, -0.10854061130606303, -0.20639971618010777, -0.191021560243136,
    0.3414200612628057, -0.06477882718112828, -0.003502539576553895, -0.08912868813205287,
    0.22745598056014688, 0.2008012072785432, -0.7188313433549071, -0.6884110702650664,
    -0.7338059911142706, 0.22024792019968514, -0.25602025713984566, 0.43276389773283425,
    -0.3804834739439036, -0.16354635787904911, -0.04156572649766188, -0.4683667500981547,
    -1.020115105793869, -0.5180274431305764, 0.05431169969827062, 0.13177572093273385,
    -0.6369073332189712, 0.4576618346911221, -0.36658329044898413, -1.0881341371755524,
    -0.2936418805256547, 0.4683712092312895,
])
SOFT_RATIO = 0.37616399207258683
SOFT_THETA0 = 1.7159964788556454


def test_soft_rod_returns_the_continuation_branch():
    eq = rodbench.solve_static(SOFT_NATURAL, SOFT_RATIO, SOFT_THETA0)
    coarse, fine = (follow_load(SOFT_NATURAL, SOFT_RATIO, SOFT_THETA0, steps=s)
                    for s in (400, 4000))
    assert coarse.converged and fine.converged
    assert node_distance(coarse.xy, fine.xy) < 1e-9
    assert eq.ok and not eq.fold
    assert node_distance(eq.xy, fine.xy) < 1e-9
    assert eq.info["branch_certificate"] <= 0.0 and eq.info["continuation_steps"] > 0


def test_certified_rods_match_the_continuation():
    rng = np.random.default_rng(5)
    certified = 0
    for _ in range(20):
        n = int(rng.integers(10, 40))
        natural = rng.normal(0.0, 0.2, n - 2)
        ratio = rng.uniform(0.5, 3.0) / (n - 1)
        theta0 = rng.uniform(-math.pi, math.pi)
        eq = rodbench.solve_static(natural, ratio, theta0)
        if eq.info["branch_certificate"] > 0.0:
            certified += 1
            assert eq.info["continuation_steps"] == 0
            ref = follow_load(natural, ratio, theta0, steps=400)
            assert node_distance(eq.xy, ref.xy) < 1e-9
    assert certified >= 10


def test_trig_bounds_hold_on_every_interval():
    # One-sided intervals (a load interval away from zero) and intervals past +-pi included:
    # cos(t + d) over d in [0, 4] at cos t = -0.1, sin t < 0 reaches -0.69, which
    # ``|sin d| <= |d|, same sign`` alone (true only on [-pi, pi]) would bound by -0.1.
    rng = np.random.default_rng(3)
    for _ in range(20000):
        t = rng.uniform(-4.0, 4.0)
        d_lo, d_hi = np.sort(rng.uniform(-1.0, 1.0, 2) * rng.choice([0.3, 1.0, 2.0, 4.0, 8.0]))
        if rng.random() < 0.3:
            d_lo, d_hi = min(d_lo, 0.0), max(d_hi, 0.0)
        d = np.concatenate(([d_lo, d_hi], rng.uniform(d_lo, d_hi, 40)))
        cos_lo, cos_hi, sin_lo, sin_hi = trig_bounds(math.cos(t), math.sin(t), d_lo, d_hi)
        assert cos_lo - 1e-12 <= np.cos(t + d).min()
        assert np.cos(t + d).max() <= cos_hi + 1e-12
        assert sin_lo - 1e-12 <= np.sin(t + d).min()
        assert np.sin(t + d).max() <= sin_hi + 1e-12
    t = math.atan2(-0.995, -0.1)
    assert trig_bounds(math.cos(t), math.sin(t), 0.0, 4.0)[0] <= math.cos(t + 2.33)


def test_stiff_random_shapes_are_certified():
    # the stiff timing set of bench branch: the benchmark cantilever's random smooth natural
    # shapes; a split load interval certifies the ones [0, 1] whole does not
    rng = np.random.default_rng(0)
    ratio = CANTILEVER.dl_over_lgb(101)
    for _ in range(10):
        natural = spline_turning(random_knots(rng), 101, TOTAL_TURNING)
        eq = rodbench.solve_static(natural, ratio)
        assert eq.ok and eq.info["branch_certificate"] > 0.0
        assert eq.info["continuation_steps"] == 0
        ref = follow_load(natural, ratio, steps=400)
        assert node_distance(eq.xy, ref.xy) < 1e-7  # both converged to TOL, one branch


@pytest.mark.parametrize(("n_nodes", "error"), [(41, 0.03), (101, 0.012)])
def test_upright_column_buckles_at_its_buckling_load(n_nodes, error):
    # A straight upright rod at L/L_gb = 3 buckles at q = (L/L_gb)^3 / 2 = 7.837 (Greenhill's
    # heavy column, L/L_gb = 2.503): its stable straight branch ends at load fraction
    # 7.837 / 13.5 = 0.5805, up to the first-order discretisation error. That is a symmetric
    # bifurcation, not a fold: the rod buckles onto a stable bent branch and reaches full load.
    eq = rodbench.solve_static(np.zeros(n_nodes - 2), 3.0 / (n_nodes - 1), math.pi / 2)
    buckling = eq.info["buckling_load"]
    assert eq.ok and not eq.fold and 0.0 < buckling - 7.837 / 13.5 < error
    assert abs(eq.xy[-1, 0]) > 0.5 * (n_nodes - 1)
    ref = follow_load(np.zeros(n_nodes - 2), 3.0 / (n_nodes - 1), math.pi / 2, steps=400)
    assert ref.fold and ref.fold_load == pytest.approx(buckling, abs=1e-5)
    below = rodbench.solve_static(np.zeros(n_nodes - 2), 2.4 / (n_nodes - 1), math.pi / 2)
    assert not below.fold and below.info["branch_certificate"] > 0.0


def test_follow_load_rejects_a_bad_step_count():
    with pytest.raises(rodbench.InputError, match="steps"):
        follow_load(np.zeros(3), 0.1, steps=0)
