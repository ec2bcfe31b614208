"""Hard-magnetic rods (docs/physics.md, section 14): the magnetisation's node forces against its
energy written directly, the continuous hard-magnetic elastica, the tip-load equivalence, the
buckling of a rod magnetised against the field, and the design of its natural shape."""

from __future__ import annotations

import math

import numpy as np
import pytest
from energy_reference import fd_gradient, fd_hessian

from rodbench import InputError, Rod, Scene, design, forward, solve_scene, turning_to_xy
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.elastica import magnetic_elastica
from rodbench.model.magnetic import (
    critical_magnetoelastic_number,
    magnetic_energy,
    node_forces,
)

ROD = Rod(1e6, 1e-3, 1000.0)
LENGTH = 0.1
FIELD = 0.01
EI = math.pi * ROD.youngs_modulus * ROD.radius**4 / 4.0
AREA = math.pi * ROD.radius**2


def magnetisation_of(lam: float) -> float:
    """The magnetisation (A/m) of ``lam = A M B L^2 / EI`` on the test rod in the test field."""
    return lam * EI / (AREA * FIELD * LENGTH**2)


def straight(n: int = 101) -> np.ndarray:
    return np.column_stack((np.linspace(0.0, LENGTH, n), np.zeros(n)))


@pytest.mark.parametrize("seed", range(3))
def test_the_node_forces_are_the_gradient_of_the_energy_written_directly(seed):
    rng = np.random.default_rng(seed)
    n = 9
    xy = rng.normal(size=(n, 2)) * 2.0
    lam = tuple(rng.uniform(-5.0, 5.0, n - 1))
    angle = tuple(rng.uniform(-np.pi, np.pi, n - 1))
    direction = tuple(np.array([0.6, -0.8]))
    forces = node_forces(n, lam, angle, direction)

    def energy(flat):
        return magnetic_energy(flat.reshape(n, 2), lam, angle, direction)

    # the energy is linear in the nodes: -grad E_m is the dead force at every node
    assert np.allclose(-fd_gradient(energy, xy.ravel()).reshape(n, 2), forces, atol=1e-9)
    assert abs(forces.sum(axis=0)).max() < 1e-14   # a magnetisation makes no net force


def scene_energy(theta_free, natural, theta0, scene):
    """Bending ``1/2 b (kappa - kappabar)^2`` plus the magnetic energy of the edges' tangents
    (no weight: gravity scale 0)."""
    theta = np.concatenate(([theta0], theta_free))
    kappa = 2.0 * np.tan(0.5 * np.diff(theta))
    kappabar = 2.0 * np.tan(0.5 * natural)
    xy = np.vstack(([0.0, 0.0], np.cumsum(np.column_stack((np.cos(theta), np.sin(theta))),
                                          axis=0)))
    return 0.5 * np.sum((kappa - kappabar) ** 2) + magnetic_energy(
        xy, scene.magnetoelastic_number, scene.magnetisation_angle, scene.magnetic_field)


@pytest.mark.parametrize("seed", range(3))
def test_the_kernels_gradient_and_hessian_are_those_of_the_magnetic_energy(seed):
    rng = np.random.default_rng(seed)
    n = 10
    scene = Scene(magnetic_field=tuple(rng.normal(size=2)),
                  magnetoelastic_number=tuple(rng.uniform(-20.0, 20.0, n - 1)),
                  magnetisation_angle=tuple(rng.uniform(-1.0, 1.0, n - 1)), gravity_scale=0.0)
    natural = rng.uniform(-0.8, 0.8, n - 2)
    theta0 = rng.uniform(-np.pi, np.pi)
    theta = theta0 + np.concatenate(([0.0], np.cumsum(rng.uniform(-1.0, 1.0, n - 2))))
    loads = scene.loads(n, 0.5)
    kappabar = 2.0 * np.tan(0.5 * natural)
    grad, diag, off = np.empty(n - 2), np.empty(n - 2), np.empty(n - 3)
    kernels.gradient_hessian(np.sin(theta), np.cos(theta), kappabar, loads.stiffness,
                             loads.vertical, loads.horizontal, 1.0, grad, diag, off)

    def f(x):
        return scene_energy(x, natural, theta0, scene)

    assert np.allclose(grad, fd_gradient(f, theta[1:]), atol=1e-6, rtol=1e-6)
    hess = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    assert np.allclose(hess, fd_hessian(f, theta[1:]), atol=1e-4, rtol=1e-4)


def magnetic_scene(magnetisation, field=(0.0, FIELD)):
    return {"magnetic_field": list(field), "magnetisation": magnetisation, "gravity_scale": 0}


@pytest.mark.parametrize("lam", [1.0, 3.0, 10.0])
def test_a_uniformly_magnetised_rod_lands_on_the_continuous_magnetic_elastica(lam):
    made = forward(straight(), rod=ROD, scene=magnetic_scene(magnetisation_of(lam)))
    reference = magnetic_elastica([lam], np.pi / 2)
    assert made.ok
    assert np.hypot(*(made.xy[-1] / LENGTH - reference.tip)) < 1e-6   # asked: 1e-3 L


@pytest.mark.parametrize("lam", [3.0, 10.0])
def test_two_segments_magnetised_oppositely_land_on_the_continuous_magnetic_elastica(lam):
    m = magnetisation_of(lam)
    profile = [m] * 50 + [-m] * 50
    made = forward(straight(), rod=ROD, scene=magnetic_scene(profile))
    reference = magnetic_elastica([lam, -lam], np.pi / 2)
    assert made.ok
    assert np.hypot(*(made.xy[-1] / LENGTH - reference.tip)) < 1e-6


def test_a_magnetisation_at_an_angle_to_the_tangent_with_the_weight_lands_on_the_elastica():
    # the field along +x, the magnetisation at 1 rad to the tangent, and the rod's own weight
    lam, alpha = 4.0, 1.0
    n = 101
    made = forward(straight(n), rod=ROD,
                   scene={"magnetic_field": [FIELD, 0.0], "magnetisation": magnetisation_of(lam),
                          "magnetisation_angle": alpha})
    q = 0.5 * (LENGTH / ROD.gravito_bending_length) ** 3
    reference = magnetic_elastica([lam], 0.0, alpha=[alpha], q=q)
    assert made.ok
    assert np.hypot(*(made.xy[-1] / LENGTH - reference.tip)) < 1e-6


@pytest.mark.parametrize(("lam", "rise"), [(1.0, 0.30172), (10.0, 0.81061)])
def test_a_uniform_magnetisation_along_the_rod_is_a_tip_force(lam, rise):
    n = 61
    across = Scene(magnetic_field=(0.0, 1.0), magnetoelastic_number=lam, gravity_scale=0.0)
    eq = solve_scene(np.zeros(n - 2), 0.1, 0.0, across)
    weight = 0.5 * 0.1**3 * (n - 1)              # the rod's own weight, units EI / dl^2
    tip = lam / (n - 1) ** 2 / weight             # A M B as a fraction of it
    pushed = solve_scene(np.zeros(n - 2), 0.1, 0.0,
                         Scene(point_forces=[(-1, 0.0, tip)], gravity_scale=0.0))
    assert np.abs(eq.xy - pushed.xy).max() < 1e-10
    # Mattiasson's tip loads: the continuous rod (forward with a material) rises as much
    made = forward(straight(), rod=ROD, scene=magnetic_scene(magnetisation_of(lam)))
    assert made.xy[-1][1] / LENGTH == pytest.approx(rise, abs=1e-5)


@pytest.mark.parametrize("profile", ["uniform", "reversed"])
def test_design_gives_the_natural_shape_back_under_the_field(profile):
    natural = turning_to_xy(np.full(99, -0.004), dl=LENGTH / 100)
    m = magnetisation_of(3.0)
    magnetisation = m if profile == "uniform" else [m] * 50 + [-m] * 50
    scene = {"magnetic_field": [0.0, FIELD], "magnetisation": magnetisation}
    made = forward(natural, rod=ROD, scene=scene)
    back = design(made.xy, rod=ROD, scene=scene)
    assert back.solver == "statics" and back.reached
    assert np.abs(back.natural_xy - natural).max() < 1e-6 * LENGTH


def test_a_rod_magnetised_against_the_field_loses_stability_at_pi_squared_over_four():
    n = 101
    critical = critical_magnetoelastic_number(n)
    # the mid-clamp reading of the discrete Euler load: the continuum's pi^2 / 4, second order
    assert critical * ((n - 1.5) / (n - 1)) ** 2 == pytest.approx(np.pi**2 / 4, abs=1e-4)
    theta = np.zeros(n - 1)
    for factor, sign in ((0.999, 1.0), (1.001, -1.0)):
        scene = Scene(magnetic_field=(-1.0, 0.0), magnetoelastic_number=factor * critical,
                      gravity_scale=0.0)
        loads = scene.loads(n, 0.1)
        grad, diag, off = np.empty(n - 2), np.empty(n - 2), np.empty(n - 3)
        kernels.gradient_hessian(np.sin(theta), np.cos(theta), np.zeros(n - 2),
                                 loads.stiffness, loads.vertical, loads.horizontal, 1.0,
                                 grad, diag, off)
        smallest = np.linalg.eigvalsh(np.diag(diag) + np.diag(off, 1) + np.diag(off, -1))[0]
        assert np.sign(smallest) == sign
    # below it the straight rod stays straight and stable; above it the slowly loaded straight
    # rod meets the bifurcation at lam_c, and an imperfect one bends away smoothly onto the
    # stable buckled branch (a supercritical pitchfork, no snap)
    below = solve_scene(np.zeros(n - 2), 0.1, 0.0,
                        Scene(magnetic_field=(-1.0, 0.0), magnetoelastic_number=0.99 * critical,
                              gravity_scale=0.0))
    assert below.ok and not below.fold and np.abs(below.xy[:, 1]).max() < 1e-9
    imperfect = [solve_scene(np.full(n - 2, 1e-5), 0.1, 0.0,
                             Scene(magnetic_field=(-1.0, 0.0),
                                   magnetoelastic_number=f * critical, gravity_scale=0.0))
                 for f in (0.9, 1.1, 1.3)]
    assert all(eq.ok and not eq.fold for eq in imperfect)
    rises = [eq.xy[-1][1] / (n - 1) for eq in imperfect]
    assert rises[0] < 0.01 < 0.2 < rises[1] < rises[2]
    # the perfectly straight rod: the smallest pivot reaches zero at lam_c on the load path, a
    # symmetric bifurcation, not a fold: the rod buckles there onto the stable branch
    for factor in (1.2, 2.0):
        eq = solve_scene(np.zeros(n - 2), 0.1, 0.0,
                         Scene(magnetic_field=(-1.0, 0.0), magnetoelastic_number=factor * critical,
                               gravity_scale=0.0))
        assert eq.ok and not eq.fold
        assert eq.info["buckling_load"] == pytest.approx(1.0 / factor, abs=1e-5)
        assert abs(eq.xy[-1][1]) / (n - 1) > 0.2


def test_bad_magnetic_scenes_say_what_is_wrong_in_one_sentence():
    with pytest.raises(InputError, match="magnetic_field"):
        forward(straight(), rod=ROD, scene={"magnetisation": 1e4})
    with pytest.raises(InputError, match="not zero"):
        forward(straight(), rod=ROD, scene=magnetic_scene(1e4, field=(0.0, 0.0)))
    with pytest.raises(InputError, match="one per edge, 100"):
        forward(straight(), rod=ROD, scene=magnetic_scene([1e4] * 7))
    with pytest.raises(InputError, match="magnetoelastic_number"):
        forward(straight(), dl_over_lgb=0.01, scene=magnetic_scene(1e4))


def test_a_sub_rod_carries_the_magnetisation_beyond_its_clamp():
    rng = np.random.default_rng(0)
    n = 30
    natural = rng.uniform(-0.2, 0.2, n - 2)
    scene = Scene(magnetic_field=(0.3, 1.0),
                  magnetoelastic_number=tuple(rng.uniform(-5.0, 5.0, n - 1)),
                  magnetisation_angle=tuple(rng.uniform(-1.0, 1.0, n - 1)),
                  point_masses=[(-1, 0.3)], gravity_scale=0.7)
    eq = solve_scene(natural, 0.05, 0.2, scene)
    theta = 0.2 + np.concatenate(([0.0], np.cumsum(eq.turning)))
    for first in (1, 5, 12):
        sub = solve_scene(natural[first:], 0.05, theta[first], scene.tail(first, n))
        assert np.abs(sub.xy - (eq.xy[first:] - eq.xy[first])).max() < 1e-8


def test_the_der_model_agrees_with_the_statics_on_the_magnetic_family():
    # the independent check at r / dl = 0.01, as for the other scene families (measured 3.4e-6
    # to 2.9e-5 dl on the eight instances with a natural shape)
    from rodbench.benchmark.family import get_family
    from rodbench.model.der import simulate_der

    family = get_family("magnetic")
    problems = [family.make(instance) for instance in family.instances()]
    for problem in (p for p in problems if p.natural is not None):
        der = simulate_der(problem.natural, problem.dl_over_lgb, problem.theta0,
                           radius_over_dl=0.01, scene=problem.scene)
        assert der.converged and der.stable, problem.name
        assert np.hypot(*(der.xy - problem.target).T).max() < 2e-4, problem.name


def test_the_made_rod_magnetised_against_the_field_buckles_at_the_continuums_load():
    # forward with a material: each of the three mid-clamp rods meets the bifurcation at
    # (pi^2 / 4) / lam of the load, the continuum's, within their second-order error
    lam = 1.2 * np.pi**2 / 4
    scene = {"magnetic_field": [-FIELD, 0.0], "magnetisation": magnetisation_of(lam),
             "gravity_scale": 0}
    made = forward(straight(), rod=ROD, scene=scene)
    loads = [eq.info["buckling_load"] for eq in made.physical.equilibria]
    assert made.ok and not any(eq.fold for eq in made.physical.equilibria)
    assert loads == pytest.approx([1.0 / 1.2] * 3, abs=2e-5)
    # the three rods buckle to the same side, so their extrapolation is one shape's
    assert len({np.sign(eq.xy[-1][1]) for eq in made.physical.equilibria}) == 1
    assert abs(loads[2] - 1.0 / 1.2) < abs(loads[0] - 1.0 / 1.2)
