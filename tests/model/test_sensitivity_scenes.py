"""The implicit-function-theorem Jacobian in every scene: tip masses, point forces, profiles,
buoyancy, and far ends held pinned or clamped (the constrained equilibrium with its reaction),
each against central finite differences of the scene's forward solve."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.model.geometry import turning_to_xy
from rodbench.model.inextensible import solve_static
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.model.sensitivity import node_jacobian, node_jacobian_t, residual_jacobian

N = 12
RATIO = 0.3
THETA0 = 0.2
NATURAL = 0.3 * np.sin(np.linspace(0.0, 3.0, N - 2))
FAR = 0.9 * turning_to_xy(NATURAL, theta0=THETA0)[-1] / (N - 1)
SCENES = {
    "tip mass": Scene(point_masses=[(-1, 0.5)]),
    "point forces": Scene(point_forces=[(-1, 0.2, 0.1), (5, -0.1, 0.3)]),
    "profile": Scene(stiffness=np.linspace(1.5, 0.6, N - 2), weight=np.linspace(1.2, 0.5, N)),
    "buoyancy": Scene(gravity_scale=0.4, point_masses=[(-1, 0.2)]),
    "pinned": Scene(point_masses=[(N // 2, 0.3)], support="clamped-pinned", far_end=tuple(FAR)),
    "clamped": Scene(point_masses=[(N // 2, 0.3)], support="clamped-clamped",
                     far_end=(*FAR, THETA0 + NATURAL.sum())),
}


def _central_differences(scene: Scene, h: float = 1e-6) -> np.ndarray:
    columns = []
    for i in range(NATURAL.size):
        step = np.zeros(NATURAL.size)
        step[i] = h
        plus = solve_scene(NATURAL + step, RATIO, THETA0, scene)
        minus = solve_scene(NATURAL - step, RATIO, THETA0, scene)
        assert plus.ok and minus.ok
        columns.append((plus.xy - minus.xy) / (2 * h))
    return np.stack(columns, axis=-1)


@pytest.mark.parametrize("name", SCENES)
def test_scene_jacobian_matches_finite_differences(name):
    scene = SCENES[name]
    eq = solve_scene(NATURAL, RATIO, THETA0, scene)
    assert eq.ok
    jac = node_jacobian(eq, NATURAL, RATIO, scene)
    assert jac.shape == (N, 2, N - 2) and not jac[:2].any()
    reference = _central_differences(scene)
    assert np.abs(jac - reference).max() <= 1e-7 * np.abs(reference).max()
    weights = np.random.default_rng(1).normal(size=(N, 2))
    assert np.allclose(node_jacobian_t(eq, NATURAL, RATIO, weights, scene),
                       np.einsum("kdi,kd->i", jac, weights), rtol=1e-12, atol=1e-12)
    assert np.array_equal(residual_jacobian(eq, NATURAL, RATIO, scene),
                          jac.reshape(2 * N, N - 2) / (N - 1))


@pytest.mark.parametrize("name", ["pinned", "clamped"])
def test_a_held_far_end_does_not_move(name):
    scene = SCENES[name]
    jac = node_jacobian(solve_scene(NATURAL, RATIO, THETA0, scene), NATURAL, RATIO, scene)
    assert np.abs(jac[-1]).max() < 1e-12
    if name == "clamped":  # the far clamp holds its last edge too
        assert np.abs(jac[-2]).max() < 1e-12


def test_the_default_scene_is_the_default_jacobian_bit_for_bit():
    eq = solve_static(NATURAL, RATIO, THETA0)
    assert np.array_equal(node_jacobian(eq, NATURAL, RATIO, Scene()),
                          node_jacobian(eq, NATURAL, RATIO))
