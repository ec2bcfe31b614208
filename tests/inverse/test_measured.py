"""A measured shape fitted as it was measured (:mod:`rodbench.inverse.measured`)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rodbench import cli
from rodbench.benchmark.solver import run_solver
from rodbench.benchmark.suites import make_problem
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.measured import fit_measured
from rodbench.model.geometry import clamp_angle, read_shape_csv, write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import error_eq7
from rodbench.problems import tendril_sweep


@pytest.fixture(scope="module")
def tendril():
    return tendril_sweep.TendrilSweep().make("E5", 0)


def _design_shape(fit, dl_over_lgb):
    """Deformed shape, in the points' units, of the closed-form design of a fit."""
    natural = natural_from_turning(fit.turning, dl_over_lgb, fit.clamp_angle).natural
    eq = solve_static(natural, dl_over_lgb, fit.clamp_angle)
    assert eq.ok
    return fit.clamp_point + fit.dl * eq.xy


@pytest.mark.slow
@pytest.mark.parametrize("level", [1e-3, 3e-3])
def test_noisy_design_is_within_half_the_noise_of_the_clean_shape(tendril, level):
    clean = tendril.target
    length = clean.shape[0] - 1
    noisy = clean + np.random.default_rng(0).normal(0.0, level * length, clean.shape)
    fit = fit_measured(noisy)  # noise on every point, the clamp included: clamp fitted
    assert fit.node_to_node and fit.clamp_point_fitted and fit.noise_estimated
    assert fit.noise == pytest.approx(level * length, rel=0.3)
    design = _design_shape(fit, tendril.dl_over_lgb)
    assert error_eq7(design, clean) < 0.5 * error_eq7(noisy, clean)


def test_clean_rod_is_fitted_to_round_off(tendril):
    clean = 0.01 * tendril.target + np.array([0.3, -0.2])
    fit = fit_measured(clean)
    assert fit.noise == 0.0 and fit.alpha == 0.0
    assert np.max(np.abs(fit.xy - clean)) < 1e-12
    design = _design_shape(fit, tendril.dl_over_lgb)
    assert error_eq7(design, clean) < 1e-12


def test_stated_clamp_is_used_as_given(tendril):
    clean = tendril.target
    noisy = clean + np.random.default_rng(1).normal(0.0, 0.1, clean.shape)
    fit = fit_measured(noisy, clamp_point=(0.0, 0.0), clamp_angle=tendril.theta0, noise=0.1)
    assert not fit.clamp_point_fitted and not fit.noise_estimated
    assert np.array_equal(fit.clamp_point, [0.0, 0.0]) and fit.clamp_angle == tendril.theta0
    assert fit.noise == 0.1


def test_design_cli_fits_noisy_points_and_reports_the_clamp(tmp_path, tendril, capsys):
    clean = tendril.target
    noisy = clean + np.random.default_rng(3).normal(0.0, 1e-3 * 100, clean.shape)
    path = tmp_path / "measured.csv"
    write_shape_csv(path, noisy)
    out_csv = tmp_path / "natural.csv"
    status = cli.main(["design", str(path), "-o", str(out_csv), "--dl-over-lgb",
                       str(tendril.dl_over_lgb), "--json"])
    out, err = capsys.readouterr()
    assert status == 0, err
    summary = json.loads(out)
    assert summary["clamp_fitted"] is True and summary["noise_estimated"] is True
    assert summary["noise"] == pytest.approx(0.1, rel=0.3) and summary["holds_margin"] is True
    natural_xy = read_shape_csv(out_csv)
    assert natural_xy.shape == clean.shape
    assert np.allclose(natural_xy[0], summary["clamp_point"])


def test_measured_clamp_instance_is_noisy_everywhere_and_scores_a_fitted_clamp():
    problem = make_problem("noisy", "tendril-all-1e-3", 0)
    assert not problem.clamp_known
    polyline = problem.tags["polyline"]
    # noise on every point: the clamp point and the first edge are measured too
    assert not np.allclose(polyline[:2], problem.clean_target[:2], atol=1e-3)
    natural = problem.natural
    at_truth = problem.score(natural, (problem.clean_target[0], clamp_angle(problem.clean_target)))
    assert at_truth.clean_error < 1e-9
    assert problem.score(natural).clean_error > 1e-3  # clamped at the noisy first edge
    with pytest.raises(ValueError, match="clamp is known"):
        make_problem("noisy", "tendril-1e-3", 0).score(natural, (np.zeros(2), 0.0))


@pytest.mark.slow
@pytest.mark.parametrize("instance", ["tendril-all-1e-3", "tendril-all-3e-3", "smooth-all-1e-3"])
def test_measured_solver_fits_the_clamp_and_halves_the_noise(instance):
    problem = make_problem("noisy", instance, 0)
    noise_error = error_eq7(problem.tags["polyline"], problem.clean_target)
    result = run_solver("measured", problem, budget_work=1000)
    assert result.clamp is not None and result.score.stable
    assert result.score.clean_error < 0.5 * noise_error
    assert result.score.clean_error < 0.5 * run_solver("statics", problem).score.clean_error


@pytest.mark.slow
def test_irregular_noisy_polyline_is_fitted_to_the_curve(tendril):
    """2N points at random places on the clean curve (a cubic through the nodes), noise of
    1e-3 L on each coordinate of every point, fitted with the rod's length and clamp given."""
    from scipy.interpolate import CubicSpline

    clean = tendril.target
    n = clean.shape[0]
    rng = np.random.default_rng(0)
    places = np.r_[0.0, np.sort(rng.uniform(0.0, n - 1.0, 2 * n)), n - 1.0]
    on_curve = CubicSpline(np.arange(n), clean)(places)
    points = on_curve + rng.normal(0.0, 1e-3 * (n - 1), on_curve.shape)
    noise_error = np.hypot(*(points - on_curve).T).mean() / (n - 1)  # eq. (7)'s measure
    fit = fit_measured(points, n_nodes=n, length=n - 1.0, clamp_point=(0.0, 0.0),
                       clamp_angle=tendril.theta0)
    assert not fit.node_to_node and fit.dl == 1.0
    assert error_eq7(_design_shape(fit, tendril.dl_over_lgb), clean) < 0.5 * noise_error
