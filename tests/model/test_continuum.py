"""The rod a person makes: `forward` with a material against published continuum numbers.

With a material the shape's points are samples of a smooth curve and the answer is the
continuous rod's (rodbench/model/continuum.py, rodbench/model/physical.py, docs/physics.md,
section 13). Each case gives the rod as 41 points, as a user would, and asks for the tip within
1e-3 L of the continuum; the extrapolated answer is far closer than that, and its estimated
discretisation error bounds its real one.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import rodbench
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.model.continuum import Grid, extrapolate, smooth_curve
from rodbench.model.elastica import cantilever_elastica, loaded_elastica
from rodbench.model.inextensible import solve_static
from rodbench.model.physical import PhysicalRod, levels, solve_physical

N_POINTS = 41
RADIUS, DENSITY = 1e-3, 1000.0


def rod_for(q: float, length: float = 1.0) -> rodbench.Rod:
    """The rod of radius 1 mm and density 1000 whose weight number ``rho A g L^3 / EI`` is
    ``q`` at ``length``: ``L_gb = L / (2 q)^(1/3)`` (paper eq. 5)."""
    lgb = length / (2.0 * q) ** (1.0 / 3.0)
    return rodbench.Rod(8.0 * DENSITY * 9.8 * lgb**3 / RADIUS**2, RADIUS, DENSITY)


def straight(length: float = 1.0, n: int = N_POINTS) -> np.ndarray:
    return np.column_stack([np.linspace(0.0, length, n), np.zeros(n)])


@pytest.mark.parametrize("q", [1.0, 5.0, 10.0, 20.0])
def test_a_heavy_cantilever_of_41_points_is_the_continuous_rod(q):
    made = rodbench.forward(straight(), rod=rod_for(q))
    tip = cantilever_elastica(q).tip
    error = float(np.hypot(*(made.xy[-1] - tip)))
    assert made.ok and error < 1e-3
    assert error < 1e-5  # extrapolated from three rods: the second order cancels
    assert error <= made.discretisation_error


@pytest.mark.parametrize(("load", "drop", "shortening"), [
    (1.0, 0.30172, 0.05643), (2.0, 0.49346, 0.16064), (5.0, 0.71379, 0.38763),
    (10.0, 0.81061, 0.55500)])
def test_mattiassons_weightless_cantilever_under_a_tip_load(load, drop, shortening):
    """Mattiasson (1981), Table 1: the tip of a weightless cantilever under a dead vertical tip
    load ``P L^2 / EI``, to the five figures he printed."""
    rod = rod_for(1.0)
    stiffness = rod.youngs_modulus * math.pi * rod.radius**4 / 4.0
    scene = {"point_forces": [[-1, 0.0, -load * stiffness]], "gravity_scale": 0.0}
    tip = rodbench.forward(straight(), rod=rod, scene=scene).xy[-1]
    assert -tip[1] == pytest.approx(drop, abs=1e-3) and 1.0 - tip[0] == pytest.approx(
        shortening, abs=1e-3)
    assert -tip[1] == pytest.approx(drop, abs=1e-5)  # and to Mattiasson's last figure
    assert 1.0 - tip[0] == pytest.approx(shortening, abs=1e-5)
    reference = loaded_elastica(0.0, tip_force=(0.0, -load)).tip
    assert np.hypot(*(tip - reference)) < 1e-5


def _curve_points(theta, n: int = N_POINTS) -> np.ndarray:
    """``n`` points at equal arc lengths of the unit curve of tangent angle ``theta(s)``."""
    s = np.linspace(0.0, 1.0, n)
    x = [quad(lambda t: math.cos(theta(t)), 0.0, v, epsabs=1e-14)[0] for v in s]
    y = [quad(lambda t: math.sin(theta(t)), 0.0, v, epsabs=1e-14)[0] for v in s]
    return np.column_stack([x, y])


@pytest.mark.parametrize("length_over_lgb", [1.0, 3.0])
def test_a_curved_natural_shape_sags_as_the_continuous_rod(length_over_lgb):
    """A natural curvature ``-(0.5 + 0.8 cos 2s)`` per L from a clamp 0.3 rad up, against the
    elastica with that natural curvature (``solve_bvp``)."""
    theta0 = 0.3

    def theta(s: float) -> float:
        return theta0 - 0.4 * math.sin(2.0 * s) - 0.5 * s

    q = 0.5 * length_over_lgb**3
    natural = _curve_points(theta)
    made = rodbench.forward(natural, rod=rod_for(q))
    reference = loaded_elastica(q, kappabar=lambda s: -(0.5 + 0.8 * np.cos(2.0 * s)),
                                theta0=theta0)
    error = np.hypot(*(made.xy - reference.at(smooth_curve(natural).s)).T).max()
    assert made.ok and error < 1e-3
    assert error < 1e-5


def test_greenhills_self_buckling_load():
    """An upright column clamped at its foot buckles under its own weight at
    ``q = rho A g L^3 / EI = 7.837`` (Greenhill 1881): the certificate of the straight column on
    rods clamped at the middle of their first edge, extrapolated."""

    def critical(n: int) -> float:
        grid = Grid(n, 1.0)

        def pivot(q: float) -> float:
            ratio = grid.dl * (2.0 * q) ** (1.0 / 3.0)
            return natural_from_turning(np.zeros(n - 2), ratio, math.pi / 2).smallest_pivot

        return brentq(pivot, 5.0, 10.0, xtol=1e-12)

    coarse, fine = levels(N_POINTS)[:2]
    q = extrapolate(np.array(critical(coarse)), np.array(critical(fine)),
                    Grid(coarse, 1.0).dl / Grid(fine, 1.0).dl)
    assert float(q) == pytest.approx(7.837, rel=1e-3)
    assert float(q) == pytest.approx(7.8373, abs=1e-3)


def test_the_peirce_cantilever_of_astm_d1388():
    """A strip overhanging twice its bending length (``q = 8``) has the chord from the clamp to
    its tip at 41.5 degrees below the horizontal (ASTM D1388; 41.49 to four figures)."""
    tip = rodbench.forward(straight(), rod=rod_for(8.0)).xy[-1]
    assert math.degrees(math.atan2(-tip[1], tip[0])) == pytest.approx(41.49, abs=5e-3)


def test_the_mid_clamp_reading_is_second_order_and_the_old_one_first():
    """The same discrete rods read with the clamp at the middle of the first edge converge at
    second order; read with the clamp at node 0 (the benchmark's definition), at first."""
    q = 5.0
    tip = cantilever_elastica(q).tip
    curve = smooth_curve(straight(), 0.0)
    mid, node0 = [], []
    for n in (21, 41, 81, 161):
        grid = Grid(n, 1.0)
        theta0, turning = grid.turning(curve)
        eq = solve_static(turning, grid.dl * (2.0 * q) ** (1.0 / 3.0), theta0)
        nodes = grid.node_zero([0.0, 0.0], theta0) + grid.dl * eq.xy
        mid.append(np.hypot(*(grid.read(nodes, [0.0, 0.0], theta0, np.array([1.0]))[0] - tip)))
        plain = solve_static(np.zeros(n - 2), (2.0 * q) ** (1.0 / 3.0) / (n - 1), 0.0)
        node0.append(np.hypot(*(plain.xy[-1] / (n - 1) - tip)))
    mid_order = np.log2(np.array(mid[:-1]) / np.array(mid[1:]))
    node0_order = np.log2(np.array(node0[:-1]) / np.array(node0[1:]))
    assert np.all(mid_order > 1.9) and np.all(np.abs(node0_order - 1.0) < 0.1)
    assert mid[1] < 1e-3 < node0[1]  # at 41 nodes: 3.7e-4 L against 6.9e-3 L


def test_the_smooth_curve_keeps_its_points_and_measures_its_arc():
    points = _curve_points(lambda s: 0.2 + 1.5 * s)  # an arc of curvature 1.5 per L
    curve = smooth_curve(points)
    assert curve.length == pytest.approx(1.0, abs=1e-8)
    np.testing.assert_allclose(curve.s, np.linspace(0.0, 1.0, N_POINTS), atol=1e-8)
    np.testing.assert_allclose(curve.xy(curve.s), points, atol=1e-12)
    np.testing.assert_allclose(curve.angle(curve.s), 0.2 + 1.5 * curve.s, atol=2e-5)  # ends: h^3
    with pytest.raises(rodbench.InputError, match="at least 3 points"):
        smooth_curve(points[:2])


def test_a_scene_keeps_its_loads_in_kg_and_n_on_every_rod():
    """A tip mass and a point force carried over to the three rods weigh and pull the same:
    the continuous rod's answer does not depend on the grids (they agree to second order)."""
    rod = rod_for(2.0)
    made = rodbench.forward(straight(), rod=rod,
                            scene={"tip_mass": 1e-3, "point_forces": [[20, 0.0, 1e-3]]})
    assert made.ok and made.discretisation_error < 1e-4
    grids = made.physical.n_nodes
    assert grids == levels(N_POINTS)
    curve = smooth_curve(straight(), 0.0)
    physical = PhysicalRod(curve, np.zeros(2), rod.gravito_bending_length, None, 1.0 / 40,
                           curve.s)
    assert solve_physical(physical).xy[-1][1] > made.xy[-1][1]  # the tip mass pulls it down
