"""Geometry: angles <-> coordinates, CSV round trips, resampling, shape checks."""

from __future__ import annotations

import os
import stat

import numpy as np
import pytest

import rodbench
from rodbench.model.geometry import (
    check_shape,
    edge_lengths,
    turning_to_xy_jacobian,
    write_shape_csv,
)


def test_turning_xy_round_trip():
    rng = np.random.default_rng(0)
    turning = rng.uniform(-2.5, 2.5, 40)
    xy = rodbench.turning_to_xy(turning, theta0=-2.0, dl=0.01, origin=(1.0, 2.0))
    theta0, back, dl = rodbench.xy_to_turning(xy)
    assert theta0 == pytest.approx(-2.0)
    assert dl == pytest.approx(0.01)
    np.testing.assert_allclose(back, turning, atol=1e-12)
    np.testing.assert_allclose(xy[0], [1.0, 2.0])


def test_csv_round_trip_is_exact(tmp_path):
    xy = rodbench.turning_to_xy(np.random.default_rng(1).uniform(-1, 1, 10), 0.3, 0.02)
    path = tmp_path / "shape.csv"
    rodbench.write_shape_csv(path, xy)
    assert path.read_text().splitlines()[0] == "x,y"
    np.testing.assert_array_equal(rodbench.read_shape_csv(path), xy)


@pytest.mark.parametrize("delimiter", [",", " ", "\t"])
@pytest.mark.parametrize("header", ["", "x,y", "# x,y"])
def test_csv_as_numpy_savetxt_writes_it_is_read(tmp_path, delimiter, header):
    xy = rodbench.turning_to_xy(np.random.default_rng(2).uniform(-1, 1, 10), 0.3, 0.02)
    path = tmp_path / "shape.csv"
    np.savetxt(path, xy, delimiter=delimiter, header=header, comments="")
    np.testing.assert_array_equal(rodbench.read_shape_csv(path), xy)


@pytest.mark.parametrize(("text", "words"), [("u,v\n0,0\n1,0\n", "header 'x,y' or a first"),
                                             ("0 0 0\n1 0 0\n", "header 'x,y' or a first"),
                                             ("0,0\n1 0 0\n", "line 2: expected 2 values")])
def test_a_csv_whose_first_line_is_neither_header_nor_point_is_one_sentence(tmp_path, text,
                                                                            words):
    path = tmp_path / "shape.csv"
    path.write_text(text)
    with pytest.raises(rodbench.InputError, match=words):
        rodbench.read_shape_csv(path)


def test_resample_gives_equal_edges_on_the_polyline():
    s = np.linspace(0, 1, 23) ** 1.7
    polyline = np.column_stack([np.cos(3 * s), np.sin(3 * s)])
    xy = rodbench.resample_polyline(polyline, 57)
    lengths = edge_lengths(xy)
    assert xy.shape == (57, 2)
    assert np.ptp(lengths) / lengths.mean() < 1e-10
    np.testing.assert_allclose(xy[0], polyline[0])
    np.testing.assert_allclose(xy[-1], polyline[-1], atol=1e-12)
    # every new node lies on the unit circle the polyline's vertices sit on (within sagitta)
    assert np.abs(np.hypot(*xy.T) - 1).max() < 1e-2
    check_shape(xy)


def test_resample_of_an_equally_spaced_shape_is_the_identity():
    xy = rodbench.turning_to_xy(np.full(20, 0.2))
    np.testing.assert_allclose(rodbench.resample_polyline(xy, 22), xy, atol=1e-9)


@pytest.mark.parametrize(
    ("xy", "message"),
    [
        (np.zeros((2, 2)), "at least 3 nodes"),
        (np.array([[0, 0], [1, 0], [1, 0], [2, 0]]), "repeated"),
        (np.array([[0, 0], [1, 0], [np.nan, 0]]), "NaN"),
        (np.array([[0, 0], [1, 0], [3, 0]]), "--resample"),
        (np.zeros((3, 3)), r"\(N, 2\)"),
    ],
)
def test_check_shape_names_the_problem(xy, message):
    with pytest.raises(rodbench.InputError, match=message):
        check_shape(xy)


def test_gravito_bending_length_matches_the_paper():
    # Paper Fig. 2 (0.11, 0.23, 0.50 m); docs/physics.md, section 2 prints 0.5035 for the last,
    # but (r^2 E / (8 rho g))^(1/3) = 0.50338 m.
    for youngs, lgb in ((1e8, 0.1085), (1e9, 0.2337), (1e10, 0.5034)):
        assert rodbench.gravito_bending_length(youngs, 1e-3, 1000) == pytest.approx(lgb, abs=1e-4)
    ratio = rodbench.dl_over_lgb_from_physical(1.78e7, 1e-3, 1000, 0.01)
    assert ratio == pytest.approx(0.1639, abs=1e-4)


def test_turning_to_xy_jacobian_matches_finite_differences():
    rng = np.random.default_rng(2)
    turning, theta0, dl, origin = rng.uniform(-1.0, 1.0, 9), 0.7, 0.3, (1.0, -2.0)
    params = np.concatenate((origin, [theta0, dl], turning))

    def nodes(p):
        return rodbench.turning_to_xy(p[4:], p[2], p[3], (p[0], p[1]))

    jac = turning_to_xy_jacobian(turning, theta0, dl)
    assert jac.shape == (11, 2, 13)
    h = 1e-6
    for i in range(params.size):
        step = np.zeros(params.size)
        step[i] = h
        column = (nodes(params + step) - nodes(params - step)) / (2 * h)
        np.testing.assert_allclose(jac[:, :, i], column, atol=1e-9)


def test_a_written_shape_follows_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        write_shape_csv(tmp_path / "shape.csv", np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "shape.csv").stat().st_mode) == 0o644
