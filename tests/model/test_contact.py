"""Self-contact check (rodbench/model/contact.py, docs/physics.md, section 11)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from rodbench.errors import InputError
from rodbench.model.contact import GAP_OVER_RADIUS, self_contact
from rodbench.model.geometry import turning_to_xy
from rodbench.paper.curves import CURVES, curve_target
from rodbench.paper.rods import PAPER_DL, PAPER_RADIUS


def _brute_force(xy: np.ndarray, radius: float) -> set[tuple[int, int]]:
    """Every edge pair by dense sampling of both segments: the O(N^2) reference."""
    arc = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))))
    u = np.linspace(0.0, 1.0, 201)
    pairs = set()
    for i in range(len(xy) - 1):
        a = xy[i] + u[:, None] * (xy[i + 1] - xy[i])
        for j in range(i + 1, len(xy) - 1):
            if arc[j] - arc[i + 1] <= GAP_OVER_RADIUS * radius:
                continue
            b = xy[j] + u[:, None] * (xy[j + 1] - xy[j])
            if np.hypot(*(a[:, None] - b[None]).T).min() < 2.0 * radius - 1e-9:
                pairs.add((i, j))
    return pairs


def _polyline(*corners: tuple[float, float], per_side: int = 10) -> np.ndarray:
    """Corners joined by straight sides of ``per_side`` edges."""
    points = [np.asarray(corners[0], dtype=float)]
    for a, b in itertools.pairwise(corners):
        t = np.linspace(0.0, 1.0, per_side + 1)[1:, None]
        points.extend(np.asarray(a) + t * (np.asarray(b) - np.asarray(a)))
    return np.array(points)


def test_a_crossing_is_found_where_it_crosses():
    xy = _polyline((0, 0), (4, 0), (4, 2), (2, 2), (2, -2))  # the last side crosses the first
    contact = self_contact(xy, 0.01)
    assert contact.found and len(contact.places) == 1
    s_first, s_last = contact.places[0]
    assert s_first == pytest.approx(2.0, abs=1e-12)  # the point (2, 0) along the first side
    assert s_last == pytest.approx(10.0, abs=1e-12)  # 4 + 2 + 2 + 2 along the rod
    assert contact.closest == pytest.approx(0.0, abs=1e-12)


def test_touching_within_the_diameter_but_not_beyond_it():
    gap = 0.15
    xy = _polyline((0, 0), (3, 0), (3, 1), (1, 1), (1, gap), (2, gap))
    assert self_contact(xy, 0.1).found  # diameter 0.2 > 0.15
    assert not self_contact(xy, 0.07).found  # diameter 0.14 < 0.15
    contact = self_contact(xy, 0.1)
    assert contact.closest == pytest.approx(gap, abs=1e-12)


def test_the_first_and_last_segments():
    xy = _polyline((0, 0), (1, 0), (1, 1), (0, 1), (0, 0.05), per_side=4)
    contact = self_contact(xy, 0.05)
    assert contact.found
    assert (0, len(xy) - 2) in {tuple(p) for p in contact.pairs}


def test_a_bend_is_no_contact_but_its_legs_within_the_diameter_are():
    phi = np.linspace(0.0, math.pi, 41)
    bend = np.column_stack([np.sin(phi), 1 - np.cos(phi)])  # half circle of radius 1
    assert not self_contact(bend, 1.2).found  # its ends are only pi < 1.2 pi apart along it
    legs = np.linspace(-2.0, 0.0, 11)[:-1]
    hairpin = np.vstack([np.column_stack([legs, 0 * legs]), bend,
                         np.column_stack([legs[::-1], 2 + 0 * legs])])
    assert not self_contact(hairpin, 0.99).found  # legs 2 apart, diameter 1.98
    assert self_contact(hairpin, 1.01).found


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
def test_the_grid_finds_what_every_pair_finds(seed):
    rng = np.random.default_rng(seed)
    turning = np.cumsum(rng.normal(0.0, 0.15, 58)) * 0.3 + rng.normal(0.0, 0.4, 58)
    xy = turning_to_xy(turning, theta0=rng.uniform(-3, 3))
    for radius in (0.2, 0.6, 1.5):
        found = {tuple(map(int, p)) for p in self_contact(xy, radius).pairs}
        assert found == _brute_force(xy, radius)


@pytest.mark.parametrize("name", list(CURVES))
def test_no_false_alarm_on_the_paper_curves_at_their_radius(name):
    target, scale = curve_target(name)  # units of dl = 1 cm (times scale)
    assert not self_contact(target, PAPER_RADIUS / PAPER_DL / scale).found


def test_bad_shapes_are_input_errors():
    with pytest.raises(InputError, match="zero length"):
        self_contact(np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]]), 0.1)
    with pytest.raises(InputError, match="radius"):
        self_contact(np.array([[0.0, 0.0], [1.0, 0.0]]), -1.0)
