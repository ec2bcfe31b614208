"""``closest-stable`` kept smooth: the rule, the basis, the hook no rod reaches, exact answers."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver, solver_registry
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.margin import assess_margin
from rodbench.inverse.smoothness import (
    KINK_RATIO,
    SIGN_SLACK,
    SmoothRule,
    sign_changes,
    spline_basis,
)
from rodbench.model.contact import self_contact
from rodbench.model.geometry import turning_to_xy
from rodbench.model.inextensible import solve_static
from rodbench.model.parameters import dl_over_lgb_from_physical
from rodbench.pipeline.options import DesignOptions
from rodbench.pipeline.solver_choice import DESIGN_SMOOTH, solver_params

HOOK_NODES = 41
HOOK_LENGTH = 0.2
"""m: a 200 mm silicone rod (E = 1 MPa, r = 2 mm, rho = 1100 kg/m^3) at 41 points."""


def hook_problem() -> Problem:
    """A hook no slowly loaded rod reaches: straight from a horizontal clamp, then curling down
    by 3.5 rad, the curvature rising smoothly (a tanh ramp) around the 16th node."""
    nodes = np.arange(1, HOOK_NODES - 1)
    ramp = 0.5 * (1.0 + np.tanh((nodes - 16) / 3.0))
    target = turning_to_xy(-3.5 * ramp / ramp.sum(), 0.0)
    dl = HOOK_LENGTH / (HOOK_NODES - 1)
    return Problem("user", "hook", 0, target, dl_over_lgb_from_physical(1e6, 2e-3, 1100.0, dl))


def test_sign_changes_ignore_angles_below_the_threshold():
    assert sign_changes(np.array([0.3, 0.01, -0.01, 0.2, -0.4, -0.1]), 0.05) == 1
    assert sign_changes(np.array([0.3, 0.01, -0.01, 0.2, -0.4, -0.1]), 0.0) == 3
    assert sign_changes(np.zeros(5), 0.0) == 0


def test_the_rule_refuses_a_zigzag_and_keeps_a_smooth_curl_and_the_targets_own_kink():
    target = np.r_[np.zeros(18), np.full(20, -0.2)]  # a straight run, then an arc: one kink
    rule = SmoothRule.of(target)
    assert rule.allowed_sign_changes == SIGN_SLACK  # the target never changes sign
    assert rule.allows(target)  # its own jump of curvature is no kink
    curl = 0.4 - 0.6 * np.linspace(0.0, 1.0, 38) ** 2  # one sign change, smooth
    assert rule.allows(curl) and rule.sign_changes(curl) == 1
    zigzag = 0.5 * (-1.0) ** np.arange(38)
    assert rule.sign_changes(zigzag) == 37 and rule.largest_kink(zigzag) > KINK_RATIO
    assert not rule.allows(zigzag)
    kinked = curl.copy()
    kinked[10] += 0.3  # a corner: second differences 0.3 and 0.6 beside smooth ones
    assert rule.sign_changes(kinked) == 1 and not rule.allows(kinked)
    wavy = 0.3 * np.sin(np.linspace(0.0, 4 * np.pi, 38))  # smooth, but three sign changes
    assert rule.largest_kink(wavy) <= KINK_RATIO and not rule.allows(wavy)


def test_roughness_vanishes_on_lines_and_grows_with_second_differences():
    rule = SmoothRule.of(np.full(20, 0.1))
    line = np.linspace(-0.5, 0.5, 20)
    assert rule.roughness(line)[0] == pytest.approx(0.0, abs=1e-15)
    bumps = np.zeros((2, 20))
    bumps[0, 10], bumps[1, 10] = 0.1, 0.2
    rough = rule.roughness(bumps)
    assert rough[1] == pytest.approx(2 * rough[0]) and rough[0] > 0


def test_spline_basis_sums_to_one_and_diminishes_variation():
    basis = spline_basis(39, 8)
    assert basis.shape == (39, 8) and np.all(basis >= 0)
    assert np.allclose(basis.sum(axis=1), 1.0)
    rng = np.random.default_rng(0)
    for _ in range(50):
        c = rng.normal(size=8)
        assert sign_changes(basis @ c, 0.0) <= sign_changes(c, 0.0)
        assert np.max(np.abs(basis @ c)) <= np.max(np.abs(c)) + 1e-12
    assert np.array_equal(spline_basis(6, 8), np.eye(6))


@pytest.mark.slow
def test_the_hooks_closest_design_is_smooth_holds_and_misses_at_most_half_again_the_zigzag():
    """The silicone hook: today's closest design (``smooth`` off) is a zigzag that crumples the
    loaded rod; kept smooth, the design changes sign at most three times, has no kink, holds
    with the 1% margin and misses (largest node distance) by at most 1.5 times as much, at the
    same budget of forward solves (no clock: reproducible)."""
    problem = hook_problem()
    rule = SmoothRule.of(problem.target_turning)
    budget = 10000
    zigzag = run_solver("closest-stable", problem, budget_evals=budget, seed=0)
    smooth = run_solver("closest-stable", problem, params={"smooth": True},
                        budget_evals=budget, seed=0)
    assert rule.sign_changes(zigzag.natural) > 3 and not rule.allows(zigzag.natural)
    assert rule.sign_changes(smooth.natural) <= 3
    assert rule.largest_kink(smooth.natural) <= KINK_RATIO
    assert smooth.score.max_deviation <= 1.5 * zigzag.score.max_deviation
    assert smooth.n_evals <= budget
    check = assess_margin(smooth.natural, problem.dl_over_lgb, 0.01,
                          lambda x, d: solve_static(x, d, problem.theta0))
    assert check.holds
    assert "kept smooth" in smooth.message and "at most 2 times" in smooth.message


GENTLE_NATURAL = 0.6 * np.sin(np.linspace(0.0, 3.0, 29)) / 29
"""A gentle S, one sign change; at ``dl/L_gb = 0.05`` the loaded rod reaches its shape."""


def _gentle_problem() -> Problem:
    target = solve_static(GENTLE_NATURAL, 0.05, 0.2).xy
    return Problem("user", "gentle", 0, target, 0.05)


def test_a_reachable_target_is_still_designed_exactly_when_kept_smooth():
    """The closed form holds a smooth target and the loaded rod reaches it: kept smooth or
    not, ``closest-stable`` answers that exact design (the rule never spoils it)."""
    problem, natural = _gentle_problem(), GENTLE_NATURAL
    assert natural_from_turning(problem.target_turning, 0.05, problem.theta0).stable
    for smooth in (False, True):
        result = run_solver("closest-stable", problem, params={"smooth": smooth},
                            budget_evals=200)
        assert result.score.error <= 1e-9
        assert np.allclose(result.natural, natural, atol=1e-8)


def test_an_exact_answer_is_not_put_to_the_rule(monkeypatch):
    """Where the closed-form design reaches the target it is the answer even if the rule
    refused every design: the rule only chooses among designs that miss."""
    problem = _gentle_problem()
    monkeypatch.setattr(SmoothRule, "allows", lambda self, natural: False)
    result = run_solver("closest-stable", problem, params={"smooth": True}, budget_evals=200)
    assert result.score.error <= 1e-9


def test_design_passes_smooth_to_closest_stable_and_the_benchmark_keeps_it_off():
    options = DesignOptions("closest-stable", "closest-stable", {}, None, 0.01, 100, None, None,
                            0)
    assert solver_params(options, False, 1.0, None)["smooth"] is DESIGN_SMOOTH is True
    preset = replace(options, preset={"smooth": False})
    assert solver_params(preset, False, 1.0, None)["smooth"] is False
    assert "smooth" not in solver_params(replace(options, solver="gauss-newton"), False, 1.0,
                                         None)
    assert solver_registry["closest-stable"].parameters["smooth"] is False


def test_with_the_rods_radius_the_smooth_design_is_clear_of_self_contact():
    """The smooth hooks that come closest coil through themselves at the rod's radius (0.4 dl);
    given ``contact_radius`` the solver keeps only designs clear of self-contact."""
    problem = hook_problem()
    radius = 2e-3 / (HOOK_LENGTH / (HOOK_NODES - 1))
    result = run_solver("closest-stable", problem,
                        params={"smooth": True, "contact_radius": radius}, budget_evals=3000)
    deformed = solve_static(result.natural, problem.dl_over_lgb, problem.theta0).xy
    assert not self_contact(turning_to_xy(result.natural, problem.theta0), radius).found
    assert not self_contact(deformed, radius).found
    assert SmoothRule.of(problem.target_turning).allows(result.natural)
    options = DesignOptions("closest-stable", "closest-stable", {}, None, 0.01, 100, None, None,
                            0)
    assert solver_params(options, False, 1.0, None, contact_radius=radius)["contact_radius"] \
        == radius
    assert "contact_radius" not in solver_params(options, False, 1.0, None)
