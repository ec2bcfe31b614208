"""Large inputs: a dense trace of 10^5 points is resampled and fitted in O(M), and degenerate
polylines end in one sentence or an answer, never a traceback.

No assertion here is on wall time: the resample's complexity is checked by counting its
passes over the vertices (each one compiled sweep, about as many for 10^5 points as for
10^4), the fit by its answer; docs/guide/performance.md states the times measured with the
commands."""

from __future__ import annotations

import json
from importlib.resources import files

import numpy as np
import pytest
from numba.core.dispatcher import Dispatcher
from scipy.interpolate import CubicSpline

from rodbench import InputError, Rod, cli, forward
from rodbench.inverse.measured import DENSE_DEFAULT_NODES, MAX_NODES, fit_measured
from rodbench.model import geometry
from rodbench.model.geometry import edge_lengths, resample_polyline, write_shape_csv
from rodbench.model.metrics import error_eq7

ROD = Rod(youngs_modulus=2e8, radius=1e-3, density=1000.0)


@pytest.fixture(scope="module")
def hook():
    """The shipped hook's sagged shape as the paper's discrete rod of this material (51 nodes
    0.01 m apart, 0.5 m), the clean curve of the traces."""
    return forward(files("rodbench") / "data" / "hook_natural.csv",
                   dl_over_lgb=ROD.dl_over_lgb(0.01)).xy


def _trace(clean: np.ndarray, m: int, sigma: float, seed: int = 0) -> np.ndarray:
    """``m`` points evenly along the cubic through the clean nodes, noise ``sigma`` on each
    coordinate of every point (the clamp included)."""
    places = np.linspace(0.0, clean.shape[0] - 1.0, m)
    on_curve = CubicSpline(np.arange(clean.shape[0]), clean)(places)
    return on_curve + np.random.default_rng(seed).normal(0.0, sigma, on_curve.shape)


def test_resampling_10_5_points_is_linear_and_exact(hook, monkeypatch):
    small, large = _trace(hook, 10**4, 5e-4), _trace(hook, 10**5, 5e-4)
    nodes = resample_polyline(large, 200)
    lengths = edge_lengths(nodes)
    assert nodes.shape == (200, 2) and np.ptp(lengths) / lengths.mean() < 1e-10
    np.testing.assert_array_equal(nodes[0], large[0])
    # on a noisy zigzag the last chord ends where the trace last leaves its circle
    assert np.hypot(*(nodes[-1] - large[-1])) < 5 * 5e-4
    # O(M): compiled sweeps over all the vertices, about 50 of bisection and a few halvings
    # of the chord before them (60 for 10^4 points, 67 for 10^5), not a number that grows with M
    assert isinstance(geometry.chord_points, Dispatcher)
    sweep = geometry._chord_points
    swept: dict[int, list[int]] = {10**4: [], 10**5: []}

    def counted(xy, *rest):
        swept[len(trace)].append(len(xy))
        return sweep(xy, *rest)

    monkeypatch.setattr(geometry, "_chord_points", counted)
    for trace in (small, large):
        resample_polyline(trace, 200)
    assert set(swept[10**5]) == {10**5} and set(swept[10**4]) == {10**4}
    assert len(swept[10**5]) <= min(len(swept[10**4]) + 10, 80)


def test_a_dense_noisy_trace_is_averaged_well_below_its_noise(hook):
    sigma = 5e-4  # 1e-3 of the rod's length
    fit = fit_measured(_trace(hook, 10**5, sigma), n_nodes=hook.shape[0])
    assert fit.node_to_node and fit.clamp_point_fitted
    assert fit.noise == pytest.approx(sigma, rel=0.05)
    # the points' own error is 1.25 sigma; the fit measured 0.03 sigma to 0.05 sigma
    assert error_eq7(fit.xy, hook) * 0.5 < 0.15 * sigma


def test_a_dense_clean_trace_is_fitted_to_its_nodes(hook):
    fit = fit_measured(_trace(hook, 10**5, 0.0), n_nodes=hook.shape[0])
    assert error_eq7(fit.xy, hook) < 2e-5  # chords of the runs read the arc 1e-5 L short


def test_a_dense_trace_gets_the_default_nodes_and_a_cap(hook):
    points = _trace(hook, 20_000, 5e-4)
    assert fit_measured(points).turning.size == DENSE_DEFAULT_NODES - 2
    with pytest.raises(InputError, match=f"at most {MAX_NODES}"):
        fit_measured(points, n_nodes=MAX_NODES + 1)


def test_design_answers_a_10_5_point_trace_from_the_command_line(hook, tmp_path, capsys):
    path = tmp_path / "trace.csv"
    write_shape_csv(path, _trace(hook, 10**5, 5e-4))
    status = cli.main(["design", str(path), "-o", str(tmp_path / "natural.csv"),
                       "--youngs-modulus", "2e8", "--radius", "1e-3", "--density", "1000",
                       "--n-nodes", "51", "--json"])
    out, err = capsys.readouterr()
    assert status == 0, err
    summary = json.loads(out)
    assert summary["n_nodes"] == 51 and summary["stable_target"] and summary["holds_margin"]
    assert summary["noise"] == pytest.approx(5e-4, rel=0.05)


def _out_and_back(m: int) -> np.ndarray:
    s = np.linspace(0.0, 2.0, m)
    return np.column_stack((1.0 - np.abs(1.0 - s), 1e-3 * s))


@pytest.mark.parametrize(
    ("points", "message"),
    [
        (np.zeros((10**5, 2)), "repeated"),
        (np.vstack((np.zeros((1, 2)), np.full((10**5, 2), np.nan))), "NaN"),
        (np.repeat(np.linspace(0.0, 1.0, 5 * 10**4)[:, None], 2, axis=1).repeat(2, axis=0),
         "repeated"),
    ],
)
def test_degenerate_dense_traces_end_in_one_sentence(points, message):
    with pytest.raises(InputError, match=message):
        fit_measured(points)
    with pytest.raises(InputError, match=message):
        resample_polyline(points, 101)


@pytest.mark.parametrize(
    "points",
    [
        np.column_stack((np.linspace(0.0, 1.0, 10**5), np.zeros(10**5))),  # collinear
        _out_and_back(10**5),  # folds back over itself
        _trace(np.column_stack((np.linspace(0.0, 0.5, 51), np.zeros(51))), 10**5, 0.05),
    ],
    ids=["collinear", "self-overlapping", "noise-of-a-tenth-of-its-length"],
)
def test_awkward_dense_traces_get_an_answer_or_a_sentence(points):
    try:
        fit = fit_measured(points)
    except InputError as exc:
        assert str(exc) and "\n" not in str(exc)
    else:
        assert np.all(np.isfinite(fit.xy)) and fit.xy.shape == (DENSE_DEFAULT_NODES, 2)
    nodes = resample_polyline(points, 101)
    assert np.ptp(edge_lengths(nodes)) / edge_lengths(nodes).mean() < 1e-9


def test_design_of_a_1001_node_target_recovers_its_natural_shape():
    """docs/guide/performance.md states its time (0.5 s to 2 s on the development machine)."""
    from rodbench import design, turning_to_xy

    n = 1001
    natural = turning_to_xy(0.3 * np.sin(np.linspace(0.0, 3.0, n - 2)) * 18 / (n - 2),
                            theta0=0.4, dl=1.0 / (n - 1))
    target = forward(natural, dl_over_lgb=3.0 / (n - 1)).xy
    result = design(target, dl_over_lgb=3.0 / (n - 1))
    assert result.n_nodes == n and result.stable_target and result.error < 1e-12
    assert np.abs(result.natural_xy - natural).max() < 1e-9
