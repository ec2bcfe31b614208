"""Clamped-free scenes solved by the one kernel family against an independent formulation:
the energy written from node positions in NumPy (``tests/model/test_scene.py``), minimised by
SciPy from the natural shape (docs/physics.md, section 10)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize
from test_scene import node_forces, scene_energy

from rodbench import Scene, solve_scene


def node_gradient(theta_free, natural, dl_over_lgb, theta0, scene):
    """The gradient of :func:`scene_energy` over the free edge angles, by the chain rule on
    the node form: ``d kappa_i / d phi_i = 1 + kappa_i^2 / 4`` for the bending, and
    ``dx_k / dtheta_j = (-sin, cos)(theta_j)`` for every node ``k`` beyond edge ``j``."""
    n = natural.size + 2
    theta = np.concatenate(([theta0], theta_free))
    kappa = 2.0 * np.tan(0.5 * np.diff(theta))
    b = np.ones(n - 2) if scene.stiffness is None else np.array(scene.stiffness)
    moment = b * (kappa - 2.0 * np.tan(0.5 * natural)) * (1.0 + 0.25 * kappa**2)
    bending = moment - np.append(moment[1:], 0.0)
    fx, fy = node_forces(n, dl_over_lgb, scene)
    beyond_x = np.cumsum(fx[::-1])[::-1][2:]  # the forces on nodes j+1 .. N-1, edge j >= 1
    beyond_y = np.cumsum(fy[::-1])[::-1][2:]
    return bending + beyond_x * np.sin(theta[1:]) - beyond_y * np.cos(theta[1:])


SCENES = [
    Scene(point_masses=[(-1, 0.5)]),
    Scene(point_masses=[(-1, 0.3)], point_forces=[(-1, 0.4, 0.1)], gravity_scale=0.7),
    Scene(stiffness=np.linspace(2.0, 0.5, 38), weight=np.linspace(1.5, 0.4, 40)),
    Scene(point_forces=[(20, -0.2, 0.3), (-1, 0.1, -0.2)], gravity_scale=0.4),
]


@pytest.mark.parametrize("length_over_lgb", [1.0, 2.5])
@pytest.mark.parametrize("index", range(len(SCENES)))
def test_a_scene_solve_is_the_minimum_scipy_finds_from_the_natural_shape(index, length_over_lgb):
    # stiff enough rods (one equilibrium under every load fraction) so that the minimum SciPy
    # descends to from the natural shape is the loading branch's end
    scene, n = SCENES[index], 40
    natural = 0.04 * np.sin(np.linspace(0.0, 3.0, n - 2)) + 0.01
    ratio, theta0 = length_over_lgb / (n - 1), 0.3
    eq = solve_scene(natural, ratio, theta0, scene)
    start = theta0 + np.cumsum(natural)
    args = (natural, ratio, theta0, scene)
    found = minimize(scene_energy, start, args=args, jac=node_gradient, method="BFGS",
                     options={"gtol": 1e-11, "maxiter": 20000})
    assert eq.ok and np.abs(node_gradient(found.x, *args)).max() < 1e-8
    theta = np.concatenate(([theta0], found.x))
    xy = np.vstack([[0.0, 0.0], np.cumsum(np.column_stack([np.cos(theta), np.sin(theta)]), 0)])
    assert np.abs(eq.xy - xy).max() / (n - 1) < 1e-8
    # and the kernel's equilibrium is one of the node energy: its gradient vanishes
    solved = theta0 + np.cumsum(eq.turning)
    assert np.abs(node_gradient(solved, *args)).max() < 1e-9
