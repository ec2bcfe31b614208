"""The implicit-function-theorem Jacobian of the equilibrium nodes (rodbench.model.sensitivity)."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.model.inextensible import solve_static
from rodbench.model.sensitivity import node_jacobian, node_jacobian_t

CASES = [(3, 0.5, 0.0), (8, 0.3, 0.4), (30, 0.12, -1.0), (61, 0.05, 1.5)]
"""(N, dl/L_gb, clamp angle): from the 3-node rod to a soft 61-node rod."""


def _natural(n_nodes: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.4, 0.4, n_nodes - 2)


def _central_differences(natural, ratio, theta0, h=1e-6):
    columns = []
    for i in range(natural.size):
        step = np.zeros(natural.size)
        step[i] = h
        plus = solve_static(natural + step, ratio, theta0).xy
        minus = solve_static(natural - step, ratio, theta0).xy
        columns.append((plus - minus) / (2 * h))
    return np.stack(columns, axis=-1)


@pytest.mark.parametrize(("n_nodes", "ratio", "theta0"), CASES)
def test_jacobian_matches_finite_differences(n_nodes, ratio, theta0):
    natural = _natural(n_nodes, n_nodes)
    eq = solve_static(natural, ratio, theta0)
    assert eq.ok
    jac = node_jacobian(eq, natural, ratio)
    assert jac.shape == (n_nodes, 2, n_nodes - 2)
    assert not jac[:2].any()
    reference = _central_differences(natural, ratio, theta0)
    assert np.abs(jac - reference).max() <= 1e-7 * np.abs(reference).max()


@pytest.mark.parametrize(("n_nodes", "ratio", "theta0"), CASES)
def test_adjoint_is_the_transpose(n_nodes, ratio, theta0):
    natural = _natural(n_nodes, n_nodes + 1)
    eq = solve_static(natural, ratio, theta0)
    weights = np.random.default_rng(0).normal(size=(n_nodes, 2))
    expected = np.einsum("kdi,kd->i", node_jacobian(eq, natural, ratio), weights)
    got = node_jacobian_t(eq, natural, ratio, weights)
    assert np.allclose(got, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_gravity_free_rod_is_rigid_rotation_of_the_tail():
    """Without load the rod keeps its natural shape: dX_k/ddthbar_i rotates nodes k > i."""
    natural = _natural(6, 3)
    eq = solve_static(natural, 1e-9)
    jac = node_jacobian(eq, natural, 1e-9)
    xy = eq.xy
    for i in range(natural.size):
        hinge = xy[i + 1]
        for k in range(xy.shape[0]):
            arm = xy[k] - hinge
            expected = np.array([-arm[1], arm[0]]) if k > i + 1 else np.zeros(2)
            assert np.allclose(jac[k, :, i], expected, atol=1e-7)


def test_shapes_are_checked():
    natural = _natural(6, 1)
    eq = solve_static(natural, 0.2)
    with pytest.raises(ValueError, match="do not match"):
        node_jacobian(eq, natural[:-1], 0.2)
    with pytest.raises(ValueError, match="weights"):
        node_jacobian_t(eq, natural, 0.2, np.zeros((5, 2)))
