"""The closest stable design: the stable set in deformed coordinates, the margin, the solver."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.benchmark.family import get_family
from rodbench.benchmark.solver import run_solver
from rodbench.inverse import closest
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.closest import closest_holding_shape
from rodbench.inverse.margin import assess_margin, perturbed_dl_over_lgb
from rodbench.inverse.stable_set import smallest_eigenvalue, stability_margin
from rodbench.model.inextensible import solve_static


def test_stability_margin_has_the_certificate_sign():
    rng = np.random.default_rng(0)
    for _ in range(100):
        m = int(rng.integers(1, 40))
        turning = rng.normal(0.0, 0.15, m)
        ratio, theta0 = 10.0 ** rng.uniform(-2, 0), rng.uniform(-1.5, 1.5)
        certificate = natural_from_turning(turning, ratio, theta0)
        if abs(certificate.smallest_pivot) < 1e-8:
            continue
        assert (stability_margin(turning, ratio, theta0) > 0) == certificate.stable


def test_smallest_eigenvalue_gradient_matches_finite_differences():
    rng = np.random.default_rng(1)
    turning, ratio, theta0 = rng.normal(0.0, 0.2, 12), 0.2, 0.7
    _, gradient = smallest_eigenvalue(turning, ratio, theta0)
    step = 1e-6
    for i in range(turning.size):
        e = np.zeros_like(turning)
        e[i] = step
        fd = (smallest_eigenvalue(turning + e, ratio, theta0)[0]
              - smallest_eigenvalue(turning - e, ratio, theta0)[0]) / (2 * step)
        assert fd == pytest.approx(gradient[i], abs=1e-8)


def test_margin_scales_dl_over_lgb_as_e_to_the_minus_third():
    softer, stiffer = perturbed_dl_over_lgb(0.1, 0.01)
    assert softer == pytest.approx(0.1 * 0.99 ** (-1 / 3)) and softer > 0.1
    assert stiffer == pytest.approx(0.1 * 1.01 ** (-1 / 3)) and stiffer < 0.1


@pytest.mark.slow
@pytest.mark.parametrize("instance", ["upright-3", "upright-4"])
def test_closest_stable_beats_ga_at_equal_budget(instance):
    problem = get_family("infeasible").make(instance, 0)
    budget = 3000
    ga = run_solver("ga", problem, budget_evals=budget, seed=0)
    closest = run_solver("closest-stable", problem, params={"n_random": 0}, budget_evals=budget,
                         seed=0)
    assert closest.n_evals <= budget
    assert closest.score.error < ga.score.error
    check = assess_margin(closest.natural, problem.dl_over_lgb, 0.01,
                          lambda x, d: solve_static(x, d, problem.theta0))
    assert check.holds


def test_report_shows_the_gap_to_the_best_known_error():
    import math

    import pandas as pd

    from rodbench.problems.infeasible import BEST_KNOWN
    from rodbench.report.tables import best_known_table

    best = BEST_KNOWN["upright-3"][0]
    frame = pd.DataFrame({
        "family": ["infeasible", "infeasible", "infeasible", "noisy"],
        "instance": ["upright-3", "upright-3", "upright-3", "smooth-1e-3"],
        "label": ["a", "b", "c", "a"],
        "score": [best, 1.5 * best, math.inf, 1e-3],
        "holds_margin": [True, True, False, True],
    })
    table = best_known_table(frame, {"infeasible/upright-3": BEST_KNOWN["upright-3"]})
    gaps = {row[3].text: (row[5].text, row[5].bold, row[6].text) for row in table.rows}
    assert gaps == {"a": ("+0%", True, "100%"), "b": ("+50%", False, "100%"),
                    "c": ("none holds", False, "0%")}
    closer_but_unheld = frame.assign(score=0.5 * best, holds_margin=False)
    table = best_known_table(closer_but_unheld, {"infeasible/upright-3": BEST_KNOWN["upright-3"]})
    assert not any(row[5].bold for row in table.rows)  # a closer design that does not hold


def test_a_stable_target_the_loaded_rod_misses_is_searched_not_answered_by_the_closed_form():
    """``hard/branch-semicircles`` is a stable equilibrium of its closed-form natural shape, but
    the rod loaded from zero gravity lands on another branch: the closed form is no answer."""
    from rodbench.benchmark.solver import run_solver
    from rodbench.benchmark.suites import get_problem

    problem = get_problem("hard/branch-semicircles")
    closed_form = run_solver("statics", problem)
    assert problem.feasible and closed_form.score.error > 0.1
    searched = run_solver("closest-stable", problem, budget_evals=1000)  # no clock: reproducible
    assert searched.score.converged and searched.score.stable
    assert searched.score.error < 0.95 * closed_form.score.error


@pytest.mark.slow
def test_closest_stable_searches_globally_where_the_local_search_stalls():
    """On the tendril of ``E2`` no rod holds the target and the deformed-coordinate search from
    starts near it ends at designs 0.45 away; the global stage finds a much closer one."""
    problem = get_family("tendril-sweep").make("E2", 0)
    result = run_solver("closest-stable", problem, params={"local_share": 0.0},
                        budget_evals=3000, seed=0)  # no clock: reproducible
    assert result.n_evals <= 3000
    assert result.score.error < 0.2
    check = assess_margin(result.natural, problem.dl_over_lgb, 0.01,
                          lambda x, d: solve_static(x, d, problem.theta0))
    assert check.holds


@pytest.mark.slow
def test_closest_stable_keeps_to_its_time_limit(step_clock, monkeypatch):
    """The deformed-coordinate search runs no forward solve, so no solve's budget check stops
    it: it must stop at its own deadline (on the tendril of ``E4``, N = 101, one SLSQP run
    takes seconds).

    The clock moves a millisecond at each read and at each evaluation of SLSQP's error, so the
    second of the time limit is a thousand steps: the search ends within ten steps of it
    (three here; a search that ignored its deadline ran 120 past it)."""
    problem = get_family("tendril-sweep").make("E4", 0)
    clock = step_clock(1e-3)
    monkeypatch.setattr(closest, "eq7_and_gradient", clock.counting(closest.eq7_and_gradient))
    result = run_solver("closest-stable", problem, time_limit=1.0, seed=0)
    assert result.wall_time_s <= 1.0 + 10 * clock.tick
    assert result.score.converged and result.score.stable


def test_closest_stable_keeps_to_an_evaluation_budget_without_a_clock(monkeypatch):
    """With only an evaluation budget, the deformed-coordinate search (no forward solve) stops
    after one evaluation of its error per solve of its share: on the hook of ``unreached``
    the SLSQP runs used to spend minutes on a budget of 2000 solves."""
    from rodbench.solvers import _closest_stages as stages

    spent = []

    def counted(*args, **kwargs):
        held = closest_holding_shape(*args, **kwargs)
        spent.append(held.evaluations)
        return held

    monkeypatch.setattr(stages, "closest_holding_shape", counted)
    problem = get_family("unreached").make("hook", 0)
    budget = 300
    result = run_solver("closest-stable", problem, budget_evals=budget, seed=0)
    assert result.n_evals <= budget and spent
    assert sum(spent) <= stages.SLSQP_EVALUATIONS_PER_SOLVE * budget
    assert result.score.converged and result.score.stable


def test_closest_held_shape_stops_after_its_evaluations():
    problem = get_family("unreached").make("hook", 0)
    start = solve_static(np.zeros(problem.n_nodes - 2), problem.dl_over_lgb, problem.theta0)
    held = closest_holding_shape(problem.target, problem.dl_over_lgb, problem.theta0,
                              start.turning, 1e-4, max_evaluations=5)
    assert held.evaluations == 5 and held.turning.shape == (problem.n_nodes - 2,)
    free = closest_holding_shape(problem.target, problem.dl_over_lgb, problem.theta0,
                              start.turning, 1e-4)
    assert free.evaluations > 5
