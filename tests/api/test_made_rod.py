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
