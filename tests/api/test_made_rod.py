"""Measured shapes designed for the rod a person makes (docs/physics.md, section 13).

A continuous rod's sagged shape is measured with noise; `design` with the material fits the
points, designs for the made rod, and the rod made as the smooth curve through the natural
points (solved on its own by `forward`) lands closer to the clean shape than the noise does.
"""

from __future__ import annotations

import statistics

import numpy as np
import pytest

import rodbench

ROD = rodbench.Rod(2e7, 1e-3, 1000.0)
"""L_gb = 8.7 cm: a 20 cm rod is 2.3 gravito-bending lengths long."""
LENGTH, N_POINTS = 0.2, 41


def _natural(rng: np.random.Generator) -> np.ndarray:
    """A random smooth natural shape: turning angles quadratic along the rod."""
    s = np.linspace(0.0, 1.0, N_POINTS)
    c = rng.normal(0.0, 1.0, 3)
    theta = 0.3 * c[0] + 0.8 * c[1] * s + 0.6 * c[2] * s**2
    mid = 0.5 * (theta[1:] + theta[:-1])
    steps = LENGTH / (N_POINTS - 1) * np.c_[np.cos(mid), np.sin(mid)]
    return np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])


@pytest.mark.parametrize("level", [1e-3, 3e-3])
def test_noisy_measurements_make_a_rod_closer_to_the_clean_shape_than_the_noise(level):
    rng = np.random.default_rng(0)
    ratios = []
    for _ in range(4):
        clean = rodbench.forward(_natural(rng), rod=ROD).xy
        noisy = clean.copy()
        noisy[1:] += rng.normal(0.0, level * LENGTH, noisy[1:].shape)  # the clamp is known
        noise = np.hypot(*(noisy - clean).T).mean()
        result = rodbench.design(noisy, rod=ROD)
        assert result.physical and result.measurement  # fitted, then designed for the made rod
        made = rodbench.forward(result.natural_xy, rod=ROD, check=False).xy
        ratios.append(np.hypot(*(made - clean).T).mean() / noise)
    assert statistics.median(ratios) < 0.5


@pytest.mark.parametrize("far_end", [[0.48, 0.0], [0.48, 0.0, -0.2]], ids=["pinned", "clamped"])
def test_a_rod_held_at_both_ends_is_designed_for_the_made_rod(far_end):
    """The arch of a bowed rod held at its far end, solved as the continuous rod, is designed
    back on the coarsest mid-clamp rod; the rod made from the natural points, solved on its
    own with the true support, lands where the design says, within the fabrication
    tolerance."""
    rod = rodbench.Rod(1e9, 1e-3, 1000.0)
    bowed = rodbench.turning_to_xy(np.full(59, -0.01), dl=0.01)
    scene = {"far_end": far_end}
    arch = rodbench.forward(bowed, rod=rod, scene=scene)
    assert arch.ok and arch.discretisation_error < 1e-4
    np.testing.assert_allclose(arch.xy[-1], far_end[:2], atol=1e-7)
    for criterion in ("straightest", "least-stress"):
        result = rodbench.design(arch.xy, rod=rod, scene=scene, criterion=criterion)
        assert result.reached and result.holds_margin and result.physical
        assert not result.physical["extrapolated"] and result.max_deviation < 1e-3
        made = rodbench.forward(result.natural_xy, rod=rod, scene=scene, check=False)
        landed = np.hypot(*(made.xy - arch.xy).T).max() / result.length
        assert landed == pytest.approx(result.max_deviation, rel=1e-9)
