"""``bench peers``: PyElastica's rods, the smooth curve through points and the study's table.

The PyElastica tests run small rods of few elements (seconds) and are skipped where PyElastica
is not installed; the smooth curve and the clamp's placement need no PyElastica.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from shared_inputs import bench_main

from rodbench.cli import main
from rodbench.model.continuum import smooth_curve
from rodbench.studies import Cantilever, peer_designs, peers

needs_pyelastica = pytest.mark.skipif(peers.load_pyelastica() is None,
                                      reason="PyElastica not installed")




def _arc(radius: float, turn: float, points: int) -> np.ndarray:
    angle = np.linspace(0.0, turn, points)
    return np.c_[radius * np.sin(angle), radius * (1.0 - np.cos(angle))]


def _rod(length: float, radius: float, q: float, gravity: float = 9.8) -> Cantilever:
    """A rod of load parameter ``q = rho A g L^3 / EI`` (for ``gravity``; 9.8 when 0)."""
    g = gravity or 9.8
    youngs = 4.0 * 1000.0 * g * length**3 / (q * radius**2)
    return Cantilever(youngs, length, radius, 1000.0, gravity)


def test_smooth_curve_measures_and_samples_a_circle():
    radius = 0.3
    curve = smooth_curve(_arc(radius, 2.0, 21))
    assert curve.length == pytest.approx(0.6, rel=1e-7)
    np.testing.assert_allclose(curve.s, radius * np.linspace(0.0, 2.0, 21), atol=1e-7)
    sigma = np.array([-0.03, 0.0, 0.1234, 0.6])  # before the first point, too
    angle = sigma / radius
    expected = np.c_[radius * np.sin(angle), radius * (1.0 - np.cos(angle))]
    np.testing.assert_allclose(curve.xy(sigma), expected, atol=5e-5)


def test_clamped_nodes_put_the_first_elements_middle_at_the_clamp():
    points = _arc(0.3, 2.0, 21)
    nodes, sigma, length = peers.clamped_nodes(points, 40)
    h = length / 39.5
    np.testing.assert_allclose(np.diff(sigma), h)
    assert sigma[0] == pytest.approx(-h / 2) and sigma[-1] == pytest.approx(length)
    middle = 0.5 * (nodes[0] + nodes[1])
    assert np.linalg.norm(middle) < 1.01 * h**2 / (8 * 0.3)  # the chord's sag, h^2 / 8R
    theta0 = smooth_curve(points).theta0
    tangent = (math.cos(theta0), math.sin(theta0))

    def turn(n_elements: int) -> float:  # element 0 against the curve's tangent at the clamp
        nodes, _, _ = peers.clamped_nodes(points, n_elements)
        (cx, cy), (tx, ty) = nodes[1] - nodes[0], tangent
        return abs(math.atan2(tx * cy - ty * cx, tx * cx + ty * cy))

    assert turn(40) < 0.01 * (h / 0.3) ** 2 and turn(80) < turn(40) / 3  # O(h^2)


def test_rotary_inertia_keeps_the_axial_wave_the_limit():
    rod = Cantilever(1e7, 0.1, 2e-3, 1000.0)
    for dl in (1e-3, 5e-3, 2e-2):
        factor = peers.rotary_inertia_factor(rod, dl)
        c_axial = math.sqrt(rod.youngs_modulus / rod.density)
        assert peers.natural_time_step(rod, dl, factor) == pytest.approx(
            peers.DT_SAFETY * dl / c_axial)


@needs_pyelastica
def test_a_weightless_rod_stays_in_its_natural_shape():
    for points in (np.c_[np.linspace(0.0, 0.1, 11), np.zeros(11)], _arc(0.05, 1.5, 16)):
        rod = _rod(0.1, 2e-3, 1.0, gravity=0.0)
        relaxed = peers.relax_natural(points, rod, 20)
        assert relaxed["at_rest"]
        natural, _, _ = peers.clamped_nodes(points, 20)
        assert np.abs(relaxed["nodes"] - natural).max() < 1e-9


@needs_pyelastica
def test_a_stiff_rods_sag_is_w_l4_over_8ei():
    q = 0.05  # small deflection: the tip falls q L / 8
    rod = _rod(0.1, 2e-3, q)
    points = np.c_[np.linspace(0.0, 0.1, 11), np.zeros(11)]
    relaxed = peers.relax_natural(points, rod, 20)
    tip = CubicSpline(relaxed["sigma"], relaxed["nodes"], axis=0)(0.1)
    assert relaxed["at_rest"] and relaxed["max_axial_strain"] < 1e-6
    # within 1% (shear adds 3 (r / L)^2 / 0.9 = 1.3e-3); a clamp at node 0 would be 10% off
    assert -tip[1] == pytest.approx(q * 0.1 / 8.0, rel=0.01)


@needs_pyelastica
def test_a_tip_force_bends_a_weightless_rod_by_p_l3_over_3ei():
    rod = _rod(0.1, 2e-3, 1.0, gravity=0.0)
    stiffness = rod.youngs_modulus * math.pi * rod.radius**4 / 4.0
    force = 0.02 * 3.0 * stiffness / 0.1**2  # tip drop 0.02 L
    points = np.c_[np.linspace(0.0, 0.1, 11), np.zeros(11)]
    relaxed = peers.relax_natural(points, rod, 20, tip_force=force)
    tip = CubicSpline(relaxed["sigma"], relaxed["nodes"], axis=0)(0.1)
    assert relaxed["at_rest"]
    assert -tip[1] == pytest.approx(force * 0.1**3 / (3.0 * stiffness), rel=0.01)


@needs_pyelastica
def test_bench_peers_quick_agrees_with_rodbench_refined(tmp_path, capsys):
    assert bench_main(["bench", "peers", "--quick", "-o", str(tmp_path)]) == 0
    assert "wrote" in capsys.readouterr().out
    data = json.loads((tmp_path / "peers.json").read_text())
    assert (tmp_path / "peers.md").read_text().startswith("# rodbench peers")
    assert data["quick"] and data["pyelastica_version"] == peers.pyelastica_version()
    [record] = data["results"]
    assert record["name"] == "/".join(peer_designs.QUICK_CASE)
    assert [record[k]["n_elements"] for k in ("coarse", "fine")] == [12, 24]
    assert record["coarse"]["at_rest"] and record["fine"]["at_rest"]
    # second order: the 2n rod is nearer the continuum than the n rod is to the 2n rod, and
    # rodbench's model of the same made rod, refined, is the continuum to 1e-4 L
    assert record["pyelastica_vs_refined_rodbench_over_L"] < record["n_vs_2n_over_L"] / 2
    assert record["fine"]["max_distance_over_L"] < 0.02  # lands near its target


def test_bench_peers_without_pyelastica_says_how_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(peers, "load_pyelastica", lambda: None)
    assert main(["bench", "peers", "--quick", "-o", str(tmp_path)]) == 2
    error = capsys.readouterr().err
    assert error.startswith("rodbench bench: error: ") and 'pip install -e ".[peers]"' in error
    assert "Traceback" not in error
    assert not (tmp_path / "peers.json").exists()
