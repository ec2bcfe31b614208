"""Tests of the extensible dynamic DER model (rodbench.model.der, paper section 2.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rodbench.errors import InputError
from rodbench.model import _der_kernels as kernels
from rodbench.model.der import paper_equilibrium, simulate_der
from rodbench.model.geometry import turning_to_xy
from rodbench.model.inextensible import solve_static


def _dense(band: np.ndarray) -> np.ndarray:
    n = band.shape[0]
    h = np.zeros((n, n))
    for i in range(n):
        for d in range(band.shape[1]):
            if i + d < n:
                h[i, i + d] = h[i + d, i] = band[i, d]
    return h


def _bent_rod(n_nodes: int, seed: int):
    rng = np.random.default_rng(seed)
    xy = np.empty((n_nodes, 2))
    kernels.natural_positions(rng.uniform(-0.8, 0.8, n_nodes - 2), 0.3, xy)
    xy[2:] += rng.normal(0.0, 0.1, (n_nodes - 2, 2))  # stretched and bent off the natural shape
    kappabar = 2.0 * np.tan(0.5 * rng.uniform(-0.5, 0.5, n_nodes - 2))
    return xy, kappabar


def test_gradient_and_hessian_match_finite_differences():
    n_nodes, ks, gamma = 8, 37.0, 0.2
    xy, kappabar = _bent_rod(n_nodes, seed=0)
    mass = kernels.node_masses(n_nodes)
    n = 2 * (n_nodes - 2)
    rng = np.random.default_rng(1)  # a scene's stiffness factors and point forces
    scene = (rng.uniform(0.5, 2.0, n_nodes - 2), rng.uniform(0.5, 2.0, n_nodes - 1),
             rng.normal(0.0, 0.3, (n_nodes, 2)))

    def energy(q):
        x = xy.copy()
        x[2:] = q.reshape(-1, 2)
        return kernels.potential(x, kappabar, ks, gamma * mass, *scene)

    def grad_hess(q):
        x = xy.copy()
        x[2:] = q.reshape(-1, 2)
        g, band = np.empty(n), np.empty((n, kernels.BW + 1))
        kernels.gradient_hessian(x, kappabar, ks, gamma * mass, *scene, g, band, True)
        return g, _dense(band)

    q = xy[2:].ravel().copy()
    grad, hess = grad_hess(q)
    eps = 1e-6
    eye = np.eye(n)
    grad_fd = np.array([(energy(q + eps * e) - energy(q - eps * e)) / (2 * eps) for e in eye])
    hess_fd = np.array([(grad_hess(q + eps * e)[0] - grad_hess(q - eps * e)[0]) / (2 * eps)
                        for e in eye])  # fmt: skip
    assert np.abs(grad).max() > 1.0 and np.abs(hess).max() > 10.0
    np.testing.assert_allclose(grad, grad_fd, rtol=0, atol=1e-7 * np.abs(grad).max())
    np.testing.assert_allclose(hess, hess_fd, rtol=0, atol=1e-7 * np.abs(hess).max())
    # Bandwidth 5 really is needed: the (i-1, i+1) bending coupling is non-zero.
    assert np.abs(np.diag(hess, 5)).max() > 1e-3


def test_band_cholesky_solves_and_detects_indefinite():
    xy, kappabar = _bent_rod(9, seed=1)
    n = 14
    band = np.empty((n, kernels.BW + 1))
    kernels.gradient_hessian(xy, kappabar, 37.0, 0.2 * kernels.node_masses(9), np.ones(7),
                             np.ones(8), np.zeros((9, 2)), np.empty(n), band, True)
    dense = _dense(band)
    lowest = np.linalg.eigvalsh(dense)[0]
    upper = np.empty_like(band)
    shift = np.full(n, 1.0 - lowest)  # smallest eigenvalue of the shifted matrix is 1
    assert kernels.band_cholesky(band, shift, upper) > 0.0
    rhs = np.random.default_rng(2).normal(size=n)
    out = np.empty(n)
    kernels.band_solve(upper, rhs, out)
    np.testing.assert_allclose((dense + np.diag(shift)) @ out, rhs, atol=1e-10)
    assert kernels.band_cholesky(band, np.full(n, -1.0 - lowest), upper) <= 0.0


def test_zero_gravity_keeps_the_natural_shape():
    rng = np.random.default_rng(3)
    natural = rng.uniform(-0.6, 0.6, 38)
    res = simulate_der(natural, 1e-6, 0.4)
    assert res.converged and res.stable
    np.testing.assert_allclose(res.xy, turning_to_xy(natural, 0.4), atol=1e-9)
    np.testing.assert_allclose(res.turning, natural, atol=1e-9)
    assert res.info["max_strain"] < 1e-12


@pytest.mark.parametrize("seed", [7, 8, 9])
def test_extensible_model_tends_to_the_inextensible_one(seed):
    rng = np.random.default_rng(seed)
    n_nodes = int(rng.integers(20, 41))
    ratio = float(rng.uniform(0.1, 0.3))
    s = np.linspace(0.0, 1.0, n_nodes - 2)
    natural = rng.uniform(-0.1, 0.1) + rng.uniform(-0.1, 0.1) * np.sin(2 * np.pi * s + 1.0)
    static = solve_static(natural, ratio)
    assert static.ok
    gaps = []
    for radius in (0.1, 0.03, 0.01):
        res = simulate_der(natural, ratio, radius_over_dl=radius)
        assert res.converged and res.stable
        gaps.append(np.hypot(*(res.xy - static.xy).T).max())
    # The stretching strain scales as 1/k_s = (r/dl)^2 / 4, and so does the gap
    # (ratios 11.1 and 9 between the three radii).
    assert gaps[0] > 7 * gaps[1] and gaps[1] > 7 * gaps[2] > 0.0
    assert gaps[2] < 1e-3  # units of dl


def test_cantilever_matches_static_solver():
    natural = np.zeros(59)  # N = 61: E = 1e9 Pa, r = 1 mm, rho = 1000, dl = 1 cm
    res = simulate_der(natural, 0.0428)
    assert res.converged and res.stable and res.ok
    assert res.residual < 1e-6
    assert 10 < res.iterations < 1000
    assert res.info["step_halvings"] == 0
    tip = solve_static(natural, 0.0428).xy[-1]
    assert np.hypot(*(res.xy[-1] - tip)) < 1e-3 * np.hypot(*tip)
    # The edges stretch a little, so the static shape is not reproduced to round-off.
    assert 0.0 < res.info["max_strain"] < 1e-4
    assert res.info["tip_speed"] < res.info["tip_speed_tol"]


def test_a_rest_that_is_no_equilibrium_is_not_converged():
    natural = np.zeros(59)
    early = simulate_der(natural, 0.0428, tip_speed_tol=1e3)  # stops after the minimum steps
    assert early.info["tip_speed"] < 1e3 and not early.converged and not early.stable
    assert early.residual > 1e-3
    cut = simulate_der(natural, 0.0428, max_steps=3)
    assert cut.iterations == 3 and not cut.converged and not cut.stable


def test_the_paper_rule_counts_a_rest_without_the_force_check():
    """The paper's rule (assumption 4) asks only that the free end came to rest: a relaxation
    stopped by a loose tip-speed threshold counts as converged though its forces are not in
    balance; one cut short before rest does not, and stability still needs a positive
    Hessian."""
    natural = np.zeros(59)
    early = simulate_der(natural, 0.0428, tip_speed_tol=1e3)
    judged = paper_equilibrium(early)
    assert not early.converged and judged.converged and judged.stable
    assert np.array_equal(judged.xy, early.xy) and judged.residual == early.residual
    cut = paper_equilibrium(simulate_der(natural, 0.0428, max_steps=3))
    assert not cut.converged and not cut.stable
    soft = paper_equilibrium(simulate_der(np.zeros(39), 0.2, math.pi / 2))
    assert soft.converged and not soft.stable


def test_upright_rod_beyond_buckling_is_an_unstable_equilibrium():
    # A straight vertical rod is an equilibrium; above L/L_gb ~ 2 it is unstable.
    soft = simulate_der(np.zeros(39), 0.2, math.pi / 2)
    assert soft.converged and not soft.stable
    assert soft.info["smallest_pivot"] <= 0.0
    stiff = simulate_der(np.zeros(39), 0.02, math.pi / 2)
    assert stiff.converged and stiff.stable


@pytest.mark.parametrize(
    ("args", "kwargs"),
    [
        (([], 0.1), {}),
        (([[0.1, 0.2]], 0.1), {}),
        (([0.1, math.pi], 0.1), {}),
        (([0.1, -4.0], 0.1), {}),
        (([0.1, math.nan], 0.1), {}),
        (([0.1, 0.2], 0.0), {}),
        (([0.1, 0.2], -0.1), {}),
        (([0.1, 0.2], math.inf), {}),
        (([0.1, 0.2], 0.1, math.nan), {}),
        (([0.1, 0.2], 0.1), {"radius_over_dl": 0.0}),
        (([0.1, 0.2], 0.1), {"radius_over_dl": math.nan}),
        (([0.1, 0.2], 0.1), {"time_step": -1.0}),
        (([0.1, 0.2], 0.1), {"damping": -1.0}),
        (([0.1, 0.2], 0.1), {"tip_speed_tol": 0.0}),
        (([0.1, 0.2], 0.1), {"max_steps": 0}),
        (([0.1, 0.2], 0.1), {"max_steps": 2.5}),
        ((["a", 0.2], 0.1), {}),
    ],
)
def test_bad_inputs_raise_input_error(args, kwargs):
    with pytest.raises(InputError) as err:
        simulate_der(*args, **kwargs)
    message = str(err.value)
    assert message and "\n" not in message


def test_hanging_rod_stretches_by_its_weight_over_ea():
    # Straight rod clamped pointing down: edge j carries the weight gamma W_j hanging below it,
    # so its strain is gamma W_j / k_s with k_s = 4 / (r/dl)^2 (edge 0 is clamped whole).
    n_nodes, ratio, radius = 21, 0.3, 0.05
    res = simulate_der(np.zeros(n_nodes - 2), ratio, -math.pi / 2, radius_over_dl=radius)
    assert res.converged and res.stable
    gamma, ks = 0.5 * ratio**3, 4.0 / radius**2
    weight_below = np.arange(n_nodes - 2, -1, -1) + 0.5  # W_j = N - 2 - j + 1/2
    weight_below[0] = 0.0
    expected = 1.0 + gamma * weight_below / ks
    lengths = np.hypot(*np.diff(res.xy, axis=0).T)
    np.testing.assert_allclose(lengths, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.xy[:, 0], 0.0, atol=1e-9)
    assert res.info["max_strain"] == pytest.approx(gamma * (n_nodes - 2.5) / ks, rel=1e-6)
