"""The family's stability test of a held target (:mod:`rodbench.inverse.held_stability`)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rodbench import Scene
from rodbench.inverse.held import held_family
from rodbench.inverse.held_stability import (
    least_eigenvalue,
    most_stable_member,
    reduced_hessian_parts,
    stable_candidates,
)
from rodbench.model.held import held_stability


def arch_family(chord: float, ratio: float, clamped: bool, n: int = 41):
    half = brentq(lambda a: math.sin(a) / a - chord, 1e-6, math.pi - 1e-6)
    s = np.linspace(-half, half, n)
    xy = 0.5 / half * np.column_stack([np.sin(s) + math.sin(half), np.cos(s) - math.cos(half)])
    theta = np.arctan2(*np.diff(xy, axis=0).T[::-1])
    scene = (Scene(support="clamped-clamped", far_end=(chord, 0.0, float(theta[-1]))) if clamped
             else Scene(support="clamped-pinned", far_end=(chord, 0.0)))
    return held_family(np.diff(theta), theta[0], ratio, scene), scene


@pytest.mark.parametrize(("chord", "ratio", "clamped"), [(0.5, 0.2, False), (0.8, 0.4, True),
                                                         (0.5, 0.4, True)])
def test_the_reduced_hessian_says_what_the_bordered_inertia_says(chord, ratio, clamped):
    family, scene = arch_family(chord, ratio, clamped)
    parts = reduced_hessian_parts(family, ratio, scene)
    c, d = family.criterion("least-stress")
    optimum = np.linalg.lstsq(c, d, rcond=None)[0]
    rng = np.random.default_rng(0)
    signs = set()
    for scale in (0.1, 1.0, 10.0):
        for _ in range(60):
            p = optimum + scale * np.abs(optimum).max() * rng.standard_normal(optimum.size)
            stable = held_stability(family.theta, family.natural(p), p[:2], ratio, scene)[0]
            assert stable == (least_eigenvalue(p, parts) > 0.0)
            signs.add(stable)
    # the most stable member found is stable by the inertia too
    best, value = most_stable_member(family, optimum, ratio, scene)
    assert value > 0.0
    assert held_stability(family.theta, family.natural(best), best[:2], ratio, scene)[0]
    exists, towards = stable_candidates(family, optimum, ratio, scene)
    assert exists and all(least_eigenvalue(p, parts) > 0.0 for p in towards)


def test_no_stable_member_is_found_where_there_is_none():
    family, scene = arch_family(0.5, 0.4, False)
    c, d = family.criterion("least-stress")
    optimum = np.linalg.lstsq(c, d, rcond=None)[0]
    _, value = most_stable_member(family, optimum, 0.4, scene)
    assert value < 0.0
    assert stable_candidates(family, optimum, 0.4, scene) == (False, [])
