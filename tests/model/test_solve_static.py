"""The forward solver ``solve_static`` (inextensible statics) against independent references.

Not the ``statics`` solver plug-in (the closed-form inverse): ``tests/solvers/test_solvers.py``
checks that.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from energy_reference import energy, fd_gradient, fd_hessian

import rodbench
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.elastica import cantilever_elastica
from rodbench.model.parameters import gravity_weight


def _kernel_gradient_hessian(theta, natural, dl_over_lgb):
    m = theta.size - 1
    kappabar = 2.0 * np.tan(0.5 * natural)
    gamma = gravity_weight(dl_over_lgb)
    w = kernels.weights_beyond(theta.size)
    sin_t, cos_t = np.sin(theta), np.cos(theta)
    grad, diag, off = np.empty(m), np.empty(m), np.empty(max(m - 1, 0))
    kernels.gradient_hessian(sin_t, cos_t, kappabar, None, w, None, gamma, grad, diag, off)
    return grad, np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)


@pytest.mark.parametrize("seed", range(4))
def test_gradient_and_hessian_match_finite_differences(seed):
    rng = np.random.default_rng(seed)
    n = 9
    natural = rng.uniform(-1.0, 1.0, n - 2)
    theta0 = rng.uniform(-np.pi, np.pi)
    theta = theta0 + np.concatenate(([0.0], np.cumsum(rng.uniform(-1.2, 1.2, n - 2))))
    dl_over_lgb = 0.7

    def f(x):
        return energy(x, natural, dl_over_lgb, theta0)

    grad, hess = _kernel_gradient_hessian(theta, natural, dl_over_lgb)
    np.testing.assert_allclose(grad, fd_gradient(f, theta[1:]), atol=1e-7)
    np.testing.assert_allclose(hess, fd_hessian(f, theta[1:]), atol=1e-5)


@pytest.mark.parametrize("seed", range(30))
def test_certificate_agrees_with_dense_eigenvalues(seed):
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(3, 40))
    dl_over_lgb = float(10 ** rng.uniform(-1, 0.5))
    theta = rng.uniform(-np.pi, np.pi) + np.concatenate(
        ([0.0], np.cumsum(rng.uniform(-1.5, 1.5, n - 2)))
    )
    natural = rng.uniform(-1.5, 1.5, n - 2)
    _, hess = _kernel_gradient_hessian(theta, natural, dl_over_lgb)
    kappabar = 2.0 * np.tan(0.5 * natural)
    _, pivot = kernels.equilibrium_check(theta, kappabar, None, kernels.weights_beyond(theta.size),
                                         None, gravity_weight(dl_over_lgb))
    smallest = np.linalg.eigvalsh(hess)[0]
    assert (pivot > 0) == (smallest > 0)


def test_reported_equilibria_are_independently_verified():
    rng = np.random.default_rng(7)
    for _ in range(40):
        n = int(rng.integers(3, 60))
        natural = rng.uniform(-2.0, 2.0, n - 2)
        dl_over_lgb = float(10 ** rng.uniform(-2, 0))
        theta0 = float(rng.uniform(-np.pi, np.pi))
        eq = rodbench.solve_static(natural, dl_over_lgb, theta0)
        assert eq.ok
        theta = rodbench.edge_angles(eq.turning, theta0)

        def f(x, natural=natural, dl_over_lgb=dl_over_lgb, theta0=theta0):
            return energy(x, natural, dl_over_lgb, theta0)

        hess = fd_hessian(f, theta[1:], h=1e-4)
        scale = 1.0 + np.abs(hess).max()
        assert np.abs(fd_gradient(f, theta[1:])).max() < 1e-6 * scale
        assert np.linalg.eigvalsh(hess)[0] > -1e-6 * scale


def test_never_reports_an_unconverged_result_as_converged():
    natural = np.zeros(60)
    eq = rodbench.solve_static(natural, 0.2, max_iter=0)
    assert not eq.converged and not eq.stable and not eq.ok


def test_unstable_target_is_not_returned_as_stable():
    # A soft rod held straight up is an equilibrium of its closed-form natural shape but an
    # unstable one: the forward solve must find a different, stable shape.
    from rodbench.inverse.closed_form import natural_from_turning

    inverse = natural_from_turning(np.zeros(20), 0.4, theta0=1.3)
    assert not inverse.stable
    eq = rodbench.solve_static(inverse.natural, 0.4, 1.3)
    assert eq.ok
    assert np.abs(eq.turning).max() > 1e-3


def test_zero_gravity_returns_the_natural_shape():
    natural = np.random.default_rng(3).uniform(-1, 1, 30)
    eq = rodbench.solve_static(natural, 1e-7, 0.4)
    np.testing.assert_allclose(eq.turning, natural, atol=1e-12)
    np.testing.assert_allclose(eq.xy, rodbench.turning_to_xy(natural, 0.4), atol=1e-10)


def test_straight_rod_hanging_down_stays_straight():
    eq = rodbench.solve_static(np.zeros(49), 0.5, -np.pi / 2)
    assert eq.ok
    np.testing.assert_allclose(eq.turning, 0.0, atol=1e-12)
    np.testing.assert_allclose(eq.xy[-1], [0.0, -50.0], atol=1e-9)


def test_mirrored_rod_gives_mirrored_shape():
    natural = np.random.default_rng(4).uniform(-0.5, 0.5, 25)
    eq = rodbench.solve_static(natural, 0.15, 0.3)
    mirrored = rodbench.solve_static(-natural, 0.15, np.pi - 0.3)
    np.testing.assert_allclose(mirrored.xy[:, 0], -eq.xy[:, 0], atol=1e-9)
    np.testing.assert_allclose(mirrored.xy[:, 1], eq.xy[:, 1], atol=1e-9)


def test_small_load_matches_euler_bernoulli():
    # Tip deflection w L^4 / (8 EI), i.e. q / 8 in units of L, with q = rho A g L^3 / EI.
    q, n = 0.01, 1001
    dl_over_lgb = (2 * q) ** (1 / 3) / (n - 1)
    eq = rodbench.solve_static(np.zeros(n - 2), dl_over_lgb)
    deflection = -eq.xy[-1, 1] / (n - 1)
    assert deflection == pytest.approx(q / 8, rel=0.01)


@pytest.mark.parametrize("q", [1.0, 25.0, 39.24])
def test_large_load_converges_to_the_elastica_at_first_order(q):
    tip = cantilever_elastica(q).tip
    errors = []
    for n in (101, 201, 401):
        eq = rodbench.solve_static(np.zeros(n - 2), (2 * q) ** (1 / 3) / (n - 1))
        errors.append(np.hypot(*(eq.xy[-1] / (n - 1) - tip)))
    assert errors[-1] < 5e-3
    for coarse, fine in itertools.pairwise(errors):
        assert 1.7 < coarse / fine < 2.3


def test_paper_fig2_tip_deviation_of_n31_below_six_percent():
    length, radius, density = 0.6, 1e-3, 1000.0
    for youngs in (1e8, 1e9, 1e10):
        lgb = rodbench.gravito_bending_length(youngs, radius, density)
        tips = {}
        for n in (31, 301):
            eq = rodbench.solve_static(np.zeros(n - 2), length / (n - 1) / lgb)
            tips[n] = eq.xy[-1, 1] * length / (n - 1)
        assert abs(tips[31] - tips[301]) / abs(tips[301]) < 0.06


@pytest.mark.parametrize("natural", [-1.0, -0.2, 0.0, 0.3, 1.2])
@pytest.mark.parametrize("dl_over_lgb", [0.1, 1.0, 1.5])
def test_three_node_rod_solves_paper_eq16(natural, dl_over_lgb):
    # Eq. (16) with the corrected K1 = (dl/L_gb)^3 / 8 (docs/physics.md, section 2).
    k1, k2 = dl_over_lgb**3 / 8, np.tan(natural / 2)
    roots = np.roots([1, -k2, 2, -(k1 + 2 * k2), 1, -(k2 - k1)])
    eq = rodbench.solve_static([natural], dl_over_lgb)
    x = np.tan(eq.turning[0] / 2)
    assert np.min(np.abs(roots - x)) < 1e-9


def test_batch_equals_one_by_one():
    rng = np.random.default_rng(11)
    natural = rng.uniform(-1, 1, (64, 40))
    ratio = 10 ** rng.uniform(-2, 0, 64)
    theta0 = rng.uniform(-np.pi, np.pi, 64)
    batch = rodbench.solve_static_batch(natural, ratio, theta0)
    for row, r, t, eq in zip(natural, ratio, theta0, batch, strict=True):
        one = rodbench.solve_static(row, r, t)
        np.testing.assert_array_equal(one.xy, eq.xy)
        assert (one.converged, one.stable, one.iterations) == (eq.converged, eq.stable,
                                                               eq.iterations)


@pytest.mark.parametrize(
    ("natural", "ratio", "message"),
    [
        ([], 0.1, "at least 3 nodes"),
        ([0.1, np.nan], 0.1, "finite"),
        ([0.1, 3.2], 0.1, "between -pi and pi"),
        ([0.1], 0.0, "positive"),
        ([0.1], np.inf, "positive"),
    ],
)
def test_bad_inputs_raise_input_error(natural, ratio, message):
    with pytest.raises(rodbench.InputError, match=message):
        rodbench.solve_static(natural, ratio)


def test_upright_rod_buckles_past_the_critical_length_and_stands_below_it():
    # An upright column buckles under its own weight beyond about 2.5 L_gb (Greenhill). The
    # straight state stays an equilibrium by symmetry; past the critical length it is a
    # saddle, and the solver must leave it for a stable, bent shape.
    short = rodbench.solve_static(np.zeros(29), 0.05, np.pi / 2)  # 1.5 L_gb
    assert short.ok
    np.testing.assert_allclose(short.turning, 0.0, atol=1e-12)
    long = rodbench.solve_static(np.zeros(29), 0.1, np.pi / 2)  # 3 L_gb
    assert long.ok
    assert abs(long.xy[-1, 0]) > 5.0
