"""Rods held at both ends (rodbench.model.held, docs/physics.md, section 10): the bordered
Newton against the continuum elastica, and stability by the inertia of the bordered system."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from rodbench import InputError, Scene, solve_scene
from rodbench.model import _held_kernels as kernels
from rodbench.model.held import (
    MAX_ITER,
    MAX_NEWTON_STEP,
    TOL,
    _system,
    held_stability,
    solve_held,
)

IMPERFECTION = -0.01
"""Natural curvature amplitude ``eps`` (units 1/L) of the rods: ``kappabar(s) = eps cos(2 pi s)``,
a small sag that picks the way the rod buckles."""


def natural(n_nodes, eps=IMPERFECTION):
    s = np.linspace(0.0, 1.0, n_nodes - 2)
    bump = eps / (n_nodes - 1) * np.cos(2.0 * np.pi * s)
    return bump - bump.mean()


def held_elastica(d, q, eps=IMPERFECTION, mode=1):
    """Continuum rod clamped at both ends, at (0, 0) and (d, 0), both horizontal, lengths in L,
    own weight ``q`` (units EI / L^2) and natural curvature ``eps cos(2 pi s)``:
    ``theta' = m + kappabar``, ``m' = (q (1 - s) - R_y) cos(theta) + R_x sin(theta)``, the
    reaction ``R`` at the far end the two unknown parameters; ``mode`` 1 or 2 picks the guess
    (one bump, or two of the clamped-clamped column)."""
    s = np.linspace(0.0, 1.0, 401)
    a = np.sqrt(1.0 - d) * 0.6
    k = 2.0 * np.pi * mode
    guess = np.vstack([-np.pi * a * np.sin(k * s) / mode, -2.0 * np.pi**2 * a * np.cos(k * s),
                       d * s, np.zeros_like(s)])

    def rhs(t, y, p):
        down = q * (1.0 - t) - p[1]
        return np.vstack([y[1] + eps * np.cos(2.0 * np.pi * t),
                          down * np.cos(y[0]) + p[0] * np.sin(y[0]), np.cos(y[0]), np.sin(y[0])])

    def bc(a_, b, p):
        return np.array([a_[0], b[0], a_[2], a_[3], b[2] - d, b[3]])

    sol = solve_bvp(rhs, bc, s, guess, p=[-(2.0 * np.pi * mode) ** 2, q / 2], tol=1e-9,
                    max_nodes=100000)
    assert sol.success
    return sol


@pytest.mark.parametrize(("d", "q"), [(0.9, 0.0), (0.8, 20.0)])
def test_a_rod_clamped_at_both_ends_converges_to_the_elastica(d, q):
    # buckled by its ends brought together (q = 0), or sagging under its own weight
    reference = held_elastica(d, q)
    mid_reference = reference.sol(0.5)[3]
    errors = []
    for n in (41, 81, 161):
        ratio = (2.0 * q / (n - 1) ** 3) ** (1.0 / 3.0) if q else 0.01
        scene = Scene(support="clamped-clamped", far_end=(d, 0.0, 0.0),
                      gravity_scale=1.0 if q else 0.0)
        eq = solve_scene(natural(n), ratio, 0.0, scene)
        assert eq.ok and not eq.fold
        length = n - 1
        assert np.allclose(eq.xy[-1], (d * length, 0.0), atol=1e-8)
        reaction = np.array(eq.info["reaction"]) * length**2
        errors.append((abs(eq.xy[n // 2, 1] / length - mid_reference),
                       np.abs(reaction - reference.p).max() / np.abs(reference.p).max()))
    # first order in dl (the first and the last edge are clamped whole)
    mids, forces = zip(*errors, strict=True)
    assert mids[2] < 1e-3 and forces[2] < 0.02
    assert mids[0] / mids[1] == pytest.approx(2.0, rel=0.25)
    assert mids[1] / mids[2] == pytest.approx(2.0, rel=0.25)


def test_only_the_first_buckling_mode_of_a_clamped_column_is_stable():
    # the clamped-clamped elastica's first mode (one bump) is stable and its second (two
    # bumps, four times the load) is not; the bordered system's inertia says the same
    n, d = 81, 0.95
    scene = Scene(support="clamped-clamped", far_end=(d, 0.0, 0.0), gravity_scale=0.0)
    first = solve_scene(natural(n), 0.01, 0.0, scene)
    assert first.ok
    system = _system(natural(n), 0.0, scene, 0.01)
    s = np.linspace(0.0, 1.0, n)
    theta = -0.3 * np.sin(4.0 * np.pi * s[:-1])
    theta -= theta.mean()
    reaction = np.array([-160.0, 0.0]) / (n - 1) ** 2
    converged, _ = kernels.newton_held(theta, reaction, 2.0, system.kappabar, system.b,
                                       system.v, system.h, system.path, system.clamped,
                                       system.free, system.scale, TOL, MAX_ITER,
                                       MAX_NEWTON_STEP, False, np.zeros((kernels.N_WORK, n)))
    assert converged and not held_stability(theta, natural(n), reaction, 0.01, scene)[0]
    elastica = [held_elastica(d, 0.0, mode=m).p[0] for m in (1, 2)]
    assert elastica[1] / elastica[0] == pytest.approx(4.0, rel=0.1)
    found = [first.info["reaction"][0] * (n - 1) ** 2, reaction[0] * (n - 1) ** 2]
    assert found == pytest.approx(elastica, rel=0.04)


def test_a_pinned_far_end_turns_freely_and_holds_its_point():
    n = 61
    scene = Scene(support="clamped-pinned", far_end=(0.7, -0.2), point_masses=[(30, 0.3)])
    eq = solve_scene(natural(n), 0.04, 0.0, scene)
    assert eq.ok
    assert np.allclose(eq.xy[-1], (0.7 * (n - 1), -0.2 * (n - 1)), atol=1e-8)
    # a clamp at the angle the pin took holds the same shape with the same reaction (the pin's
    # equilibrium meets every equation of the clamp's, which has one unknown fewer)
    angle = float(np.arctan2(*(eq.xy[-1] - eq.xy[-2])[::-1]))
    clamped = solve_scene(natural(n), 0.04, 0.0, Scene(support="clamped-clamped",
                                                         far_end=(0.7, -0.2, angle),
                                                         point_masses=[(30, 0.3)]))
    assert clamped.ok
    assert np.abs(clamped.xy - eq.xy).max() < 1e-7
    assert np.allclose(clamped.info["reaction"], eq.info["reaction"], rtol=1e-6, atol=1e-12)


def test_a_far_end_out_of_reach_of_a_clamped_last_edge_is_an_input_error():
    scene = Scene(support="clamped-clamped", far_end=(1.0, 0.0, np.pi))
    with pytest.raises(InputError, match="further from the clamp"):
        solve_held(natural(21), 0.05, 0.0, scene)



@pytest.mark.parametrize("turns", [-2, 1])
def test_a_far_clamp_angle_is_taken_modulo_two_pi(turns):
    from rodbench import forward, turning_to_xy

    n, angle = 41, -0.4
    bowed = turning_to_xy(natural(n), dl=1.0 / (n - 1))
    first = forward(bowed, dl_over_lgb=0.05, scene={"far_end": [0.8, -0.1, angle]})
    for scene in ({"far_end": [0.8, -0.1, angle + 2.0 * np.pi * turns]},
                  Scene(support="clamped-clamped", far_end=(0.8, -0.1, angle - 2.0 * np.pi))):
        again = forward(bowed, dl_over_lgb=0.05, scene=scene)
        assert first.ok and again.ok
        assert np.abs(again.xy - first.xy).max() < 1e-9
    last = np.arctan2(*(first.xy[-1] - first.xy[-2])[::-1])
    assert last == pytest.approx(angle, abs=1e-9)
    # as it is, the angle a turn on winds the rod's last edge a turn further
    wound = solve_scene(natural(n), 0.05, 0.0, Scene(support="clamped-clamped",
                                                      far_end=(0.8, -0.1, angle + 2.0 * np.pi)))
    assert np.abs(wound.xy / (n - 1) - first.xy).max() > 0.1
