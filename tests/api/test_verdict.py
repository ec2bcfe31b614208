"""``design``'s verdict: reached or only stable, and on every answer that misses a first line
of at most 200 characters with the miss and its reason, the details after it; exit status 5.

The hook of ``unreached/hook``, a new user's drawing, is a stable equilibrium of its
closed-form design that the rod loaded from its natural shape does not reach; the other lines
are the target no rod holds, the budget spent, and a shape whose units are not the material's.
"""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

import rodbench
from rodbench.benchmark.suites import make_problem
from rodbench.model.geometry import turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.pipeline.closed_form import ClosedForm
from rodbench.pipeline.options import EXACT_TOLERANCE, NOISE_TOLERANCE
from rodbench.pipeline.verdict import verdict_of
from rodbench.problems.unreached import DL, physical

SILICONE = rodbench.Rod(2e6, 2e-3, 1100.0)
NATURAL = 0.3 * np.sin(np.linspace(0.0, 3.0, 18))


def _lines(err: str, summary: dict) -> tuple[str, str]:
    """``design``'s stderr as its first line and the details after it; the verdict's first
    line, at most 200 characters, is the stderr's (past the command's prefix)."""
    first, _, details = err.partition("\n")
    headline = summary["verdict"].split("\n")[0]
    assert details and "Traceback" not in err and 0 < len(headline) <= 200
    assert f": {headline}; wrote " in first
    return first, details


@pytest.fixture(scope="module")
def hook() -> np.ndarray:
    """The hook in metres: 40 points 5 mm apart, 195 mm long."""
    return make_problem("unreached", "hook").target * DL


def test_the_hook_is_stable_but_its_closed_form_design_is_not_reached(hook):
    params = physical()
    assert hook.shape == (40, 2)
    assert np.hypot(*np.diff(hook, axis=0).T) == pytest.approx(np.full(39, 5e-3), abs=1e-15)
    assert params["dl_over_lgb"] * 39 == pytest.approx(4.3, abs=0.05)
    problem = make_problem("unreached", "hook")
    assert problem.feasible and problem.tags["closed_form_pivot"] > 0.01
    assert problem.tags["closed_form_distance"] > 0.7


def test_auto_searches_for_a_reached_design_and_says_the_closed_form_is_not_reached(
        hook, tmp_path, run_cli):
    path = tmp_path / "hook.csv"
    write_shape_csv(path, hook)
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--youngs-modulus", 2e6,
                               "--radius", 2e-3, "--density", 1100, "--budget-evals", 3000,
                               "--time-limit", 120, "--json")
    assert status == 5
    summary = json.loads(out)
    # a budget of forward solves, not of seconds: the same design on a fast or a slow machine
    assert summary["n_evals"] == 3000
    assert summary["solver"] == "closest-stable" and summary["stable_target"] is True
    closed = summary["closed_form"]
    assert closed["stable"] is True and closed["reached"] is False
    assert closed["distance"] > 0.7
    # the rod's length is that of the smooth curve through the points (a little over 0.195 m)
    assert summary["length"] == pytest.approx(0.195, rel=2e-3)
    assert closed["distance_units"] == pytest.approx(closed["distance"] * summary["length"],
                                                     rel=1e-12)
    assert closed["note"] == (
        "the closed-form design holds the target if placed in it by hand; left to sag from its "
        f"natural shape it settles {closed['distance_units']:.3g} away in the target's units "
        f"({closed['distance']:.3g} L)")
    # the search reaches a shape much closer than the closed form's branch, and it holds
    assert summary["reached"] is False and summary["holds_margin"] is True
    assert summary["reach_distance"] == summary["max_deviation"] < 0.5 * closed["distance"]
    assert summary["reach_distance_units"] == pytest.approx(
        summary["max_deviation"] * summary["length"], rel=1e-12)
    first, details = _lines(err, summary)
    assert "not reached, the loaded rod settles elsewhere" in first
    assert "not reached: " + closed["note"] in details
    assert f"misses the target by {summary['reach_distance_units']:.3g} in its units" in first
    assert first.startswith(f"rodbench design: {path}: ")
    assert summary["verdict"].split("\n")[0] in first


def test_the_closed_form_design_is_reported_as_placed_by_hand(hook):
    result = rodbench.design(hook, rod=SILICONE, solver="statics")
    closed = result.closed_form
    assert result.solver == "statics" and not result.reached and not closed.reached
    assert closed.natural_xy == pytest.approx(result.natural_xy, abs=1e-12)
    assert closed.distance > 0.7
    # the made rod, solved on its own from the natural points written, misses by as much
    made = rodbench.forward(result.natural_xy, rod=SILICONE, check=False)
    distance = np.hypot(*(made.xy - hook).T).max() / result.length
    assert result.max_deviation == pytest.approx(distance, rel=1e-9) and distance > 0.7
    assert result.verdict.endswith("not reached: " + closed.note)


def test_an_exact_reached_target_has_no_verdict(run_cli, tmp_path):
    path = tmp_path / "exact.csv"
    write_shape_csv(path, 0.01 * solve_static(NATURAL, 0.15, 0.4).xy)
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--dl-over-lgb", 0.15,
                               "--json")
    summary = json.loads(out)
    assert status == 0 and err == ""
    assert summary["reached"] is True and summary["verdict"] == ""
    assert summary["reach_distance"] is None and summary["tolerance"] == EXACT_TOLERANCE
    assert summary["closed_form"]["reached"] is True and summary["closed_form"]["note"] == ""


def test_a_measured_target_is_judged_against_its_noise():
    rng = np.random.default_rng(3)
    clean = solve_static(NATURAL, 0.15, 0.4).xy
    noisy = clean + rng.normal(0.0, 1e-3, clean.shape)
    result = rodbench.design(noisy, dl_over_lgb=0.15, resample=20, noise=1e-3)
    assert result.tolerance == pytest.approx(NOISE_TOLERANCE * 1e-3 / result.length, rel=1e-12)
    assert result.error <= result.tolerance and result.reached and result.verdict == ""


def test_the_budget_spent_line(run_cli, tmp_path):
    path = tmp_path / "exact.csv"
    write_shape_csv(path, 0.01 * solve_static(NATURAL, 0.15, 0.4).xy)
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--dl-over-lgb", 0.15,
                               "--solver", "sa", "--budget-evals", 50, "--json")
    summary = json.loads(out)
    assert status == 5 and summary["status"] == "budget" and summary["error"] > 1e-3
    first, details = _lines(err, summary)
    assert first.endswith(": the budget was spent; wrote the closest design found.")
    assert "the budget was spent (evaluation budget of 50 spent)" in details
    miss = summary["max_deviation"]
    assert f"({miss:.3g} L): " in first
    assert f"eq. 7 error {summary['error']:.3g}, tolerance 1e-09: " in details


def test_the_no_rod_holds_it_line(run_cli, tmp_path):
    path = tmp_path / "curl.csv"
    write_shape_csv(path, 0.01 * turning_to_xy(np.full(6, 0.25)))
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--dl-over-lgb", 0.6,
                               "--budget-evals", 300, "--time-limit", 2, "--json")
    summary = json.loads(out)
    assert status == 5 and summary["stable_target"] is False and not summary["reached"]
    first, details = _lines(err, summary)
    assert ": no rod can hold it; wrote the closest design found." in first
    assert "no rod can hold it as a stable equilibrium at dl/L_gb = 0.6" in details
    assert "material" not in err


def test_a_shape_in_millimetres_with_an_si_material_asks_about_units(run_cli, tmp_path):
    path = tmp_path / "mm.csv"
    write_shape_csv(path, 10.0 * solve_static(NATURAL, 0.15, 0.4).xy)  # 10 "m" edges: mm
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--youngs-modulus", 1e9,
                               "--radius", 1e-3, "--density", 1000, "--budget-evals", 200,
                               "--time-limit", 2, "--json")
    assert status == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert "the shape is 190 long: are its units metres?" in err and "millimetres" in err


def test_a_rod_beyond_a_gravito_bending_length_an_edge_asks_about_units(run_cli, tmp_path):
    path = tmp_path / "coarse.csv"
    write_shape_csv(path, 0.5 * solve_static(NATURAL, 0.15, 0.4).xy)  # 0.5 m edges
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--youngs-modulus", 1e9,
                               "--radius", 1e-3, "--density", 1000, "--budget-evals", 200,
                               "--time-limit", 2, "--json")
    summary = json.loads(out)
    assert status == 5 and summary["dl_over_lgb"] > 1.0
    first, details = _lines(err, summary)
    assert "are the units the material's?" in first
    assert "are the shape's units those of the material" in details and "millimetres" in details


def test_a_solver_that_stops_short_of_a_reached_target_says_so():
    closed = ClosedForm(natural_xy=np.zeros((3, 2)), stable=True, smallest_pivot=0.1,
                        reached=True, distance=0.0, length=2.0)
    stopped = SimpleNamespace(status="done", message="stopped at a stationary point")
    assert verdict_of(1e-10, 1e-9, EXACT_TOLERANCE, closed, stopped, 0.1) == ""
    assert verdict_of(0.01, 0.02, EXACT_TOLERANCE, closed, stopped, 0.1) == (
        "misses the target by 0.04 in its units (0.02 L): the solver stopped short\n"
        "eq. 7 error 0.01, tolerance 1e-09: the solver stopped short (stopped at a stationary "
        "point)")


def test_the_plot_says_when_the_design_misses(hook):
    result = rodbench.design(hook, rod=SILICONE, solver="statics")
    title = result.plot().axes[0].get_title()
    assert title == f"shapes: the design misses the target by {result.max_deviation:.3g} L"
    exact = rodbench.design(solve_static(NATURAL, 0.15, 0.4).xy, dl_over_lgb=0.15)
    assert exact.plot().axes[0].get_title() == "shapes"
