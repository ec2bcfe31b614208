"""Scenes (docs/physics.md, section 10): the forward static solver against independent
references, the default scene's dispatch, and the checks of bad scenes."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from energy_reference import fd_gradient, fd_hessian
from scipy.integrate import cumulative_trapezoid, solve_bvp

import rodbench
from rodbench import InputError, Scene, solve_scene, solve_static
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.parameters import gravity_weight


def node_forces(n, dl_over_lgb, scene):
    """``(F_x, F_y)`` at each of the ``n`` nodes, units ``EI / dl^2``, from the scene's fields
    (weights, point masses and point forces), without :meth:`Scene.loads`."""
    gamma = gravity_weight(dl_over_lgb)
    mass = np.ones(n)
    mass[-1] = 0.5
    if scene.weight is not None:
        mass *= np.array(scene.weight)
    fx, fy = np.zeros(n), -scene.gravity_scale * gamma * mass
    for k, m in scene.point_masses:
        fy[k] -= scene.gravity_scale * gamma * m * (n - 1)
    for k, px, py in scene.point_forces:
        fx[k] += gamma * px * (n - 1)
        fy[k] += gamma * py * (n - 1)
    return fx, fy


def scene_energy(theta_free, natural, dl_over_lgb, theta0, scene):
    """The scene's energy from node positions, written independently of the kernels'
    loads-beyond-an-edge form: bending ``1/2 b (kappa - kappabar)^2`` plus ``-F_k . x_k``
    summed over nodes (weights, point masses and point forces)."""
    n = natural.size + 2
    theta = np.concatenate(([theta0], theta_free))
    kappa = 2.0 * np.tan(0.5 * np.diff(theta))
    kappabar = 2.0 * np.tan(0.5 * natural)
    b = np.ones(n - 2) if scene.stiffness is None else np.array(scene.stiffness)
    x = np.concatenate(([0.0], np.cumsum(np.cos(theta))))
    y = np.concatenate(([0.0], np.cumsum(np.sin(theta))))
    fx, fy = node_forces(n, dl_over_lgb, scene)
    return 0.5 * np.sum(b * (kappa - kappabar) ** 2) - np.sum(fx[1:] * x[1:] + fy[1:] * y[1:])


def random_scene(rng, n):
    return Scene(stiffness=rng.uniform(0.3, 3.0, n - 2), weight=rng.uniform(0.2, 2.0, n),
                 point_masses=[(-1, 0.4), (3, 0.2)], point_forces=[(-1, 0.3, -0.2), (4, -0.1, 0.5)],
                 gravity_scale=0.6)


@pytest.mark.parametrize("seed", range(3))
def test_gradient_and_hessian_match_finite_differences_of_the_node_energy(seed):
    rng = np.random.default_rng(seed)
    n = 9
    scene = random_scene(rng, n)
    natural = rng.uniform(-1.0, 1.0, n - 2)
    theta0 = rng.uniform(-np.pi, np.pi)
    theta = theta0 + np.concatenate(([0.0], np.cumsum(rng.uniform(-1.2, 1.2, n - 2))))
    loads = scene.loads(n, 0.9)
    kappabar = 2.0 * np.tan(0.5 * natural)
    m = n - 2
    grad, diag, off = np.empty(m), np.empty(m), np.empty(m - 1)
    kernels.gradient_hessian(np.sin(theta), np.cos(theta), kappabar, loads.stiffness,
                             loads.vertical, loads.horizontal, 1.0, grad, diag, off)
    hess = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)

    def f(x):
        return scene_energy(x, natural, 0.9, theta0, scene)

    assert np.allclose(grad, fd_gradient(f, theta[1:]), atol=1e-6, rtol=1e-6)
    assert np.allclose(hess, fd_hessian(f, theta[1:]), atol=1e-4, rtol=1e-4)
    energy = kernels.energy(theta, kappabar, loads.stiffness, loads.vertical, loads.horizontal,
                            1.0, np.empty(n - 1), np.empty(n - 1))
    # the two energies differ by a constant only: the node energy has no constant term, and
    # the kernel's sum over edges is the same sum regrouped, so they agree exactly
    assert energy == pytest.approx(f(theta[1:]), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("ratio", [0.02, 0.1, 0.3])
def test_the_default_scene_is_solve_static_bit_for_bit(ratio):
    natural = 0.2 * np.sin(np.linspace(0.0, 4.0, 60))
    a = solve_static(natural, ratio, 0.4)
    for scene in (None, Scene()):
        b = solve_scene(natural, ratio, 0.4, scene)
        assert np.array_equal(a.xy, b.xy) and a.info == b.info and a.ok == b.ok


@pytest.mark.parametrize("ratio", [0.05, 0.15])
def test_a_uniform_scene_on_the_scene_kernel_agrees_with_solve_static(ratio):
    natural = 0.2 * np.sin(np.linspace(0.0, 4.0, 60))
    uniform = Scene(weight=np.ones(62))  # not the default, so the scene kernel runs
    a, b = solve_static(natural, ratio, 0.4), solve_scene(natural, ratio, 0.4, uniform)
    assert a.ok and b.ok
    assert np.abs(a.xy - b.xy).max() < 1e-8


def tip_loaded_elastica(q, p, f):
    """Continuum cantilever, clamped horizontally, lengths in L: own weight ``q``, a tip
    weight ``p`` and a horizontal tip pull ``f`` (units ``EI / L^2``):
    ``theta'' = (q (1 - s) + p) cos(theta) + f sin(theta)``, ``theta(0) = 0``,
    ``theta'(1) = 0``; solved by ``solve_bvp`` with continuation in the loads."""
    s = np.linspace(0.0, 1.0, 401)
    state = np.vstack([np.zeros_like(s), np.zeros_like(s)])
    for lam in np.linspace(0.1, 1.0, 10):

        def rhs(t, y, lam=lam):
            return np.vstack([y[1], lam * ((q * (1 - t) + p) * np.cos(y[0]) + f * np.sin(y[0]))])

        sol = solve_bvp(rhs, lambda a, b: np.array([a[0], b[1]]), s, state, tol=1e-10,
                        max_nodes=100000)
        assert sol.success
        s, state = sol.x, sol.y
    fine = np.linspace(0.0, 1.0, 20001)
    theta = sol.sol(fine)[0]
    return np.array([np.trapezoid(np.cos(theta), fine), np.trapezoid(np.sin(theta), fine)])


def test_a_tip_loaded_cantilever_converges_to_the_elastica_at_first_order():
    # own weight q = 5, a tip mass of 0.6 of the rod's mass, a pull of 0.4 of its weight
    q, mass, pull = 5.0, 0.6, 0.4
    scene = Scene(point_masses=[(-1, mass)], point_forces=[(-1, pull, 0.0)])
    reference = tip_loaded_elastica(q, mass * q, pull * q)
    errors = []
    for n in (51, 101, 201):
        ratio = (2.0 * q / (n - 1) ** 3) ** (1.0 / 3.0)  # q = gamma (N-1)^3
        eq = solve_scene(np.zeros(n - 2), ratio, 0.0, scene)
        assert eq.ok and not eq.fold
        errors.append(np.hypot(*(eq.xy[-1] / (n - 1) - reference)))
    # first order in dl (the whole first edge is clamped, docs/physics.md, section 1)
    assert errors[2] < 0.01
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.15)
    assert errors[1] / errors[2] == pytest.approx(2.0, rel=0.15)


def test_a_tapered_cantilever_sags_as_small_deflection_beam_theory_says():
    # a radius tapering linearly to half: EI ~ r^4, weight ~ r^2, a stiff rod (q = 0.01)
    q = 0.01
    beam = np.linspace(0.0, 1.0, 200001)
    r = 1.0 - 0.5 * beam
    weight, stiffness = r**2, r**4
    shear = cumulative_trapezoid(weight[::-1], beam, initial=0.0)[::-1]  # weight beyond s
    moment = cumulative_trapezoid(shear[::-1], beam, initial=0.0)[::-1]  # its moment
    slope = cumulative_trapezoid(q * moment / stiffness, beam, initial=0.0)
    tip_drop = np.trapezoid(slope, beam)
    errors = []
    for n in (51, 101, 201):
        radius = 1.0 - 0.5 * np.linspace(0.0, 1.0, n)
        scene = Scene.physical(rodbench.Rod(1.0, 1.0, 1.0), 1.0, radius_profile=radius)
        ratio = (2.0 * q / (n - 1) ** 3) ** (1.0 / 3.0)
        eq = solve_scene(np.zeros(n - 2), ratio, 0.0, scene)
        assert eq.ok
        errors.append(abs(-eq.xy[-1, 1] / (n - 1) - tip_drop) / tip_drop)
    assert errors[2] < 0.02
    assert errors[0] > errors[1] > errors[2]


def test_an_upright_column_under_a_tip_load_buckles_at_eulers_load():
    # weightless (gravity scale 0), upright, pushed down at the tip by P: Euler's column
    # buckles at P L^2 / EI = pi^2 / 4, so at load fraction pi^2 / (4 P L^2 / EI); a
    # symmetric bifurcation, so the rod reaches full load on a stable bent branch
    n, q, force = 101, 2.0, 2.0 * np.pi**2 / 4.0 / 2.0
    ratio = (2.0 * q / (n - 1) ** 3) ** (1.0 / 3.0)
    scene = Scene(point_forces=[(-1, 0.0, -force)], gravity_scale=0.0)
    eq = solve_scene(np.zeros(n - 2), ratio, np.pi / 2, scene)
    assert eq.ok and not eq.fold
    assert eq.info["buckling_load"] == pytest.approx(0.5, rel=0.03)
    assert eq.info["continuum_buckling_load"] == pytest.approx(0.5, rel=1e-12)
    assert abs(eq.xy[-1, 0]) > 0.3 * (n - 1)


def test_the_branch_ends_on_a_stable_shape_where_the_loads_allow_one():
    scene = Scene(point_masses=[(-1, 2.0)], weight=np.linspace(2.0, 0.5, 40))
    eq = solve_scene(0.05 * np.ones(38), 0.3, 0.2, scene)
    assert eq.ok and eq.info["continuation_steps"] > 0


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"point_masses": [(-1, -0.5)]}, "cannot be negative"),
    ({"support": "clamped-pinned", "far_end": (0.5, 0.1, 0.3)}, "without an angle"),
    ({"support": "clamped-clamped", "far_end": (0.9, 0.9, 0.0)}, "further from the clamp"),
    ({"support": "clamped-clamped"}, "needs the far end"),
    ({"stiffness": [1.0, -2.0]}, "positive"),
    ({"gravity_scale": -0.1}, "gravity_scale"),
    ({"support": "hinged"}, "support must be"),
])
def test_bad_scenes_say_what_is_wrong_in_one_sentence(kwargs, words):
    with pytest.raises(InputError, match=words):
        Scene(**kwargs)


def test_a_scene_that_does_not_fit_the_rod_is_an_input_error():
    with pytest.raises(InputError, match="needs one per interior node"):
        solve_scene(np.zeros(8), 0.1, 0.0, Scene(stiffness=[1.0] * 5))
    with pytest.raises(InputError, match="carried by the clamp"):
        solve_scene(np.zeros(8), 0.1, 0.0, Scene(point_masses=[(0, 1.0)]))
    with pytest.raises(InputError, match="off a rod"):
        solve_scene(np.zeros(8), 0.1, 0.0, Scene(point_masses=[(12, 1.0)]))
    from rodbench.inverse.closed_form import natural_from_turning

    with pytest.raises(InputError, match="not supported yet"):
        natural_from_turning(np.zeros(8), 0.1, 0.0,
                             scene=Scene(support="clamped-pinned", far_end=(0.5, 0.0)))


def test_a_sub_rod_keeps_the_loads_beyond_its_clamp():
    scene = Scene(weight=np.linspace(1.0, 2.0, 10), point_masses=[(-1, 0.5), (3, 0.2)],
                  point_forces=[(6, 0.1, 0.0)])
    whole = scene.loads(10, 0.4)
    tail = scene.tail(4, 10).loads(6, 0.4)
    assert np.allclose(tail.vertical, whole.vertical[4:])
    assert np.allclose(tail.horizontal, whole.horizontal[4:])
    assert np.allclose(tail.stiffness, whole.stiffness[4:])


@pytest.mark.parametrize("seed", range(3))
def test_the_closed_form_design_of_a_scene_reproduces_its_target(seed):
    from rodbench.inverse.closed_form import natural_from_target

    rng = np.random.default_rng(seed)
    n = 60
    scene = Scene(stiffness=np.linspace(2.0, 0.5, n - 2), weight=np.linspace(1.5, 0.4, n),
                  point_masses=[(-1, 0.3)], point_forces=[(-1, 0.2, 0.0)], gravity_scale=0.7)
    natural = 0.3 * np.sin(np.linspace(0.0, 3.0, n - 2) + rng.uniform(0, 3)) / np.sqrt(n)
    target = solve_scene(natural, 0.1, 0.3, scene).xy
    inverse = natural_from_target(target, 0.1, scene=scene)
    assert inverse.stable
    assert np.abs(inverse.natural - natural).max() < 1e-10
    again = solve_scene(inverse.natural, 0.1, 0.3, scene)
    assert rodbench.error_eq7(again.xy, target) < 1e-9


def scene_problem(n=12, seed=0):
    from rodbench.benchmark.problem import Problem

    rng = np.random.default_rng(seed)
    scene = Scene(point_masses=[(-1, 0.4)], stiffness=np.linspace(1.5, 0.7, n - 2))
    natural = rng.uniform(-0.3, 0.3, n - 2)
    eq = solve_scene(natural, 0.3, 0.2, scene)
    return Problem(family="test", instance="tip", seed=seed, target=eq.xy, dl_over_lgb=0.3,
                   natural=natural, feasible=True, scene=scene)


def test_statics_bottom_up_and_gauss_newton_design_a_scene_and_bottom_up_refuses_a_held_one():
    from rodbench.benchmark.solver import run_solver

    problem = scene_problem()
    exact = run_solver("statics", problem)
    assert exact.score.error < 1e-12 and exact.score.stable
    searched = run_solver("bottom-up", problem, seed=1, budget_evals=20000)
    assert searched.score.error < 1e-6 and searched.score.stable
    fitted = run_solver("gauss-newton", problem, budget_evals=10)
    assert fitted.score.error < 1e-12 and fitted.score.stable and fitted.n_evals <= 2
    held = replace(problem, scene=Scene(support="clamped-pinned",
                                        far_end=tuple(problem.target[-1] / (problem.n_nodes - 1))))
    with pytest.raises(InputError, match="designs for the default, clamped-free scenes"):
        run_solver("bottom-up", held, budget_evals=10)


@pytest.mark.parametrize("family", ["tip-loaded", "tapered", "buoyant"])
def test_the_der_model_agrees_with_the_statics_on_every_scene_family(family):
    # the independent check: the extensible dynamic model at r / dl = 0.01 (stretching strain
    # ~ 1e-5) relaxes to the static shape of the scene within 2e-4 dl at every node (the 18
    # instances: 1.3e-6 to 5.8e-5 dl)
    from rodbench.benchmark.family import get_family
    from rodbench.model.der import simulate_der

    for instance in get_family(family).instances():
        problem = get_family(family).make(instance)
        der = simulate_der(problem.natural, problem.dl_over_lgb, problem.theta0,
                           radius_over_dl=0.01, scene=problem.scene)
        assert der.converged and der.stable, problem.name
        gap = np.hypot(*(der.xy - problem.target).T).max()
        assert gap < 2e-4, (problem.name, gap)


@pytest.mark.slow
def test_the_certified_full_load_newton_lands_where_the_continuation_does():
    # the branch certificate of docs/physics.md, section 7, generalised (section 10): where
    # it holds, the full-load Newton's answer is the end of the loading branch
    from rodbench.model.scene_static import solve_scene_loads
    from rodbench.problems._common import random_natural

    rng = np.random.default_rng(5)
    held = 0
    for _ in range(60):
        n = int(rng.integers(10, 120))
        length_over_lgb = float(np.exp(rng.uniform(np.log(0.5), np.log(6.0))))
        scene = Scene(stiffness=np.linspace(1.0, rng.uniform(0.3, 2.0), n - 2),
                      weight=np.linspace(1.0, rng.uniform(0.3, 1.5), n),
                      point_masses=[(-1, rng.uniform(0.0, 1.0))],
                      point_forces=[(-1, rng.uniform(-0.3, 0.5), rng.uniform(-0.3, 0.3))],
                      gravity_scale=rng.uniform(0.2, 1.0))
        natural = random_natural(rng, n)
        theta0 = rng.uniform(-1.5, 1.5)
        loads = scene.loads(n, length_over_lgb / (n - 1))
        certified = solve_scene_loads(natural, theta0, loads)
        followed = solve_scene_loads(natural, theta0, loads, certify=False)
        if certified.info["branch_certificate"] > 0.0:
            held += 1
            assert certified.info["continuation_steps"] == 0
            assert followed.ok and not followed.fold
            assert np.abs(certified.xy - followed.xy).max() < 1e-7
        else:
            assert np.array_equal(certified.xy, followed.xy)
    assert 10 < held < 60  # it holds for stiff rods, not for the softest
    # past Euler's load the straight branch ends (the column buckles): the certificate
    # cannot hold
    n, q = 101, 2.0
    column = Scene(point_forces=[(-1, 0.0, -np.pi**2 / 4.0)], gravity_scale=0.0)
    eq = solve_scene(np.zeros(n - 2), (2.0 * q / (n - 1) ** 3) ** (1.0 / 3.0), np.pi / 2, column)
    assert eq.info["buckling_load"] is not None and eq.info["branch_certificate"] <= 0.0
