"""The bending strain ``r |kappa - kappabar|`` (rodbench/model/metrics.py) against hand
computations and the curvature binormal of the nodes."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import bending_strain, max_bending_strain


def _curvature_from_nodes(xy: np.ndarray) -> np.ndarray:
    """``|kappa b|_i = 2 |e_{i-1} x e_i| / (|e_{i-1}| |e_i| + e_{i-1} . e_i)`` of the nodes
    (the discrete curvature binormal), signed, in units of ``1 / dl`` for unit edges."""
    e = np.diff(xy, axis=0)
    a, b = e[:-1], e[1:]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    dot = (a * b).sum(axis=1)
    lengths = np.hypot(*a.T) * np.hypot(*b.T)
    return 2.0 * cross / (lengths + dot)


def test_one_interior_node_by_hand():
    # kappa dl = 2 tan(0.2 / 2) = 0.2006689..., kappabar = 0: eps = 0.1 * 0.2006689...
    (eps,) = bending_strain([0.0], [0.2], 0.1)
    assert eps == pytest.approx(0.1 * 2.0 * 0.1003346720854505, rel=1e-15)
    assert max_bending_strain([0.0], [0.2], 0.1) == eps
    assert max_bending_strain([], [], 0.1) == 0.0


def test_the_strain_is_the_change_of_the_nodes_curvature_times_the_radius():
    rng = np.random.default_rng(3)
    natural, loaded = rng.uniform(-1.0, 1.0, 12), rng.uniform(-1.0, 1.0, 12)
    dl, radius = 0.004, 0.0007
    kappa = _curvature_from_nodes(turning_to_xy(loaded, 0.3, dl)) / dl
    kappabar = _curvature_from_nodes(turning_to_xy(natural, -0.2, dl)) / dl
    expected = radius * np.abs(kappa - kappabar)
    assert np.allclose(bending_strain(natural, loaded, radius / dl), expected, rtol=1e-12)
    # a radius per node scales each node's strain
    profile = np.linspace(0.5, 1.5, 12) * radius / dl
    assert np.allclose(bending_strain(natural, loaded, profile), expected * profile * dl / radius,
                       rtol=1e-12)


def test_the_strain_does_not_depend_on_the_sign_or_the_frame():
    assert bending_strain([0.1], [-0.3], 0.2)[0] == bending_strain([-0.1], [0.3], 0.2)[0]
    assert bending_strain([0.4], [0.4], 0.2)[0] == 0.0


def test_shapes_of_different_sizes_are_refused():
    with pytest.raises(ValueError, match="differ in shape"):
        bending_strain([0.1, 0.2], [0.1], 0.1)
