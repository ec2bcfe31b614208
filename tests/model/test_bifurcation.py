"""A symmetric bifurcation is told from a fold (docs/physics.md, section 7).

A perfect straight rod pushed along its length past Euler's load buckles onto a stable branch,
and nothing snaps: the solvers report where it buckled, not a fold, and end on the shape an
imperfect rod takes; a genuine fold stays a fold.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh
from test_branch_continuation import FOLD_LOAD, FOLD_NATURAL, FOLD_RATIO

import rodbench
from rodbench import Scene
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.bifurcation import (
    SYMMETRY_TOL,
    Loads,
    buckle_through,
    classify_singular_point,
    euler_tip_buckling_load,
    work_for,
)
from rodbench.model.inextensible import STABLE_TOL, TOL
from rodbench.model.parameters import gravity_weight
from rodbench.model.scene_static import solve_scene

N = 101
RATIO = 0.01
PUSH = 3.0
"""``P L^2 / EI`` of the tip push: 1.2 times Euler's ``pi^2 / 4``."""


def pushed_column(push: float = PUSH) -> Scene:
    """A weightless horizontal rod pushed along its length, towards the clamp, at its tip."""
    force = push / (N - 1) ** 2  # units EI / dl^2
    fraction = force / (gravity_weight(RATIO) * (N - 1))  # of the rod's own weight
    return Scene(point_forces=[(-1, -fraction, 0.0)], gravity_scale=0.0)


def discrete_critical_load(scene: Scene) -> float:
    """The discrete rod's own critical load fraction: the least ``lam`` at which the straight
    rod's Hessian ``K + lam D`` is singular (``K`` the bending part, ``D`` the push's)."""
    loads = scene.loads(N, RATIO)
    m = N - 2
    c = np.ones(m)  # c_i at zero curvature, unit stiffness
    k = np.zeros((m, m))
    for j in range(m):
        k[j, j] = c[j] + (c[j + 1] if j + 1 < m else 0.0)
        if j + 1 < m:
            k[j, j + 1] = k[j + 1, j] = -c[j + 1]
    d = np.diag(loads.horizontal[1:])  # H_j cos(0) - V_j sin(0)
    return float(eigh(k, -d, eigvals_only=True)[0])


def test_a_pushed_straight_rod_buckles_at_its_critical_load_and_nothing_snaps():
    scene = pushed_column()
    eq = solve_scene(np.zeros(N - 2), RATIO, 0.0, scene)
    assert eq.ok and not eq.fold and eq.fold_load is None
    critical = discrete_critical_load(scene)
    assert eq.info["buckling_load"] == pytest.approx(critical, rel=1e-4)
    continuum = math.pi**2 / 4.0 / PUSH
    assert eq.info["continuum_buckling_load"] == pytest.approx(continuum, rel=1e-12)
    assert eq.info["buckling_load"] == pytest.approx(continuum, rel=2e-2)  # first order in dl
    assert eq.xy[-1, 1] > 0.5 * (N - 1)  # buckled, anticlockwise by the rule
    # the imperfect rod reaches the same shape without a bifurcation
    imperfect = solve_scene(np.full(N - 2, 1e-3 / (N - 2)), RATIO, 0.0, scene)
    assert imperfect.ok and not imperfect.fold and "buckling_load" not in imperfect.info
    mirror = eq.xy * [1.0, -1.0]
    distance = min(np.abs(eq.xy - imperfect.xy).max(), np.abs(mirror - imperfect.xy).max())
    assert distance < 2e-3 * (N - 1)
    # below the critical load the straight rod stays straight
    below = solve_scene(np.zeros(N - 2), RATIO, 0.0, pushed_column(0.9 * critical * PUSH))
    assert below.ok and not below.fold and np.abs(below.xy[:, 1]).max() < 1e-9


def test_the_choice_of_mirror_branch_is_deterministic():
    scene = pushed_column()
    first = solve_scene(np.zeros(N - 2), RATIO, 0.0, scene)
    second = solve_scene(np.zeros(N - 2), RATIO, 0.0, scene)
    assert np.array_equal(first.xy, second.xy)


def test_a_fold_stays_a_fold():
    eq = rodbench.solve_static(FOLD_NATURAL, FOLD_RATIO, 0.0)
    assert eq.fold and eq.info["buckling_load"] is None
    gamma = gravity_weight(FOLD_RATIO)
    rod = Loads(2.0 * np.tan(0.5 * FOLD_NATURAL), np.ones(FOLD_NATURAL.size),
                gamma * (np.arange(FOLD_NATURAL.size + 1, 0, -1) - 0.5),
                np.zeros(FOLD_NATURAL.size + 1))
    natural = np.concatenate(([0.0], np.cumsum(FOLD_NATURAL)))
    assert buckle_through(natural, rod, eq.fold_load, TOL, 100, STABLE_TOL) is None
    theta = natural.copy()
    lam = FOLD_LOAD * (1.0 - 1e-4)
    below = rod.scaled(lam)
    assert kernels.careful_continuation(theta, below.kappabar, below.b, below.v, below.h, 1.0,
                                        TOL, 100, STABLE_TOL, work_for(theta))[0]
    point = classify_singular_point(theta, lam, rod)
    assert not point.symmetric and point.asymmetry > 1e4 * SYMMETRY_TOL


def test_the_continuum_load_is_given_for_eulers_column_only():
    scene = pushed_column()
    loads = scene.loads(N, RATIO)
    straight = Loads(np.zeros(N - 2), loads.stiffness, loads.vertical, loads.horizontal)
    edges = np.zeros(N - 1)
    assert euler_tip_buckling_load(straight, edges) == pytest.approx(math.pi**2 / 4.0 / PUSH)
    assert euler_tip_buckling_load(straight, edges + math.pi / 2) is None  # pushed across
    assert euler_tip_buckling_load(straight, edges + math.pi) is None  # pulled
    bent = Loads(np.full(N - 2, 0.01), loads.stiffness, loads.vertical, loads.horizontal)
    assert euler_tip_buckling_load(bent, edges) is None
