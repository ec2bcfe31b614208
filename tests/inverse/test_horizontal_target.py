"""A straight horizontal target (21 points on y = 0, x from 0 to 1): the closed form holds it
at every dl/L_gb, but from L/L_gb = 3 the rod loaded slowly from that natural shape curls over
backwards instead of straightening (docs/physics.md, section 7): no design reaches it, and
``design`` says so and answers the closest design that does reach a stable shape."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rodbench import design
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.model.geometry import edge_angles, turning_to_xy
from rodbench.model.inextensible import follow_load, solve_static
from rodbench.model.metrics import max_deviation

N = 21
STRAIGHT = np.zeros(N - 2)
TARGET = np.column_stack([np.linspace(0.0, 1.0, N), np.zeros(N)])


@pytest.mark.parametrize("dl_over_lgb", [0.05, 0.145, 0.15, 0.3])
def test_the_closed_form_holds_a_straight_horizontal_rod_at_any_stiffness(dl_over_lgb):
    """Its Hessian does not depend on gravity (every sine is 0, every curvature 0): diagonal 2
    (1 at the free end), off-diagonal -1, whose last LDL^T pivot is 1 / (N - 2), over the
    largest diagonal entry 1 / (2 (N - 2))."""
    inverse = natural_from_turning(STRAIGHT, dl_over_lgb, 0.0)
    assert inverse.stable
    assert inverse.smallest_pivot == pytest.approx(0.5 / (N - 2), rel=1e-9)


def test_up_to_l_over_lgb_2_9_the_loaded_rod_reaches_it_and_design_answers_at_round_off():
    result = design(TARGET, dl_over_lgb=0.145, budget_evals=2000)
    assert result.solver == "gauss-newton" and result.reached and result.verdict == ""
    assert result.error < 1e-12


@pytest.mark.parametrize("dl_over_lgb", [0.15, 0.3])
def test_from_l_over_lgb_3_the_loaded_rod_curls_over_backwards(dl_over_lgb):
    """The closed-form natural shape curls up by more than 2 rad; loaded slowly (the forward
    model and a plain continuation of 4000 load steps agree, with no fold) its tip falls over
    backwards, past the vertical, instead of straightening: the target is held but not
    reached, and since the closed form is the only natural shape that holds it, no design
    reaches it."""
    natural = natural_from_turning(STRAIGHT, dl_over_lgb, 0.0).natural
    assert natural.sum() > 2.0
    loaded = solve_static(natural, dl_over_lgb, 0.0)
    plain = follow_load(natural, dl_over_lgb, 0.0, steps=4000)
    assert loaded.ok and not loaded.fold and plain.converged and not plain.fold
    assert np.max(np.abs(loaded.xy - plain.xy)) < 1e-6
    assert edge_angles(loaded.turning, 0.0)[-1] > math.pi / 2
    assert max_deviation(loaded.xy, turning_to_xy(STRAIGHT, 0.0)) > 0.5


def test_design_says_the_straight_target_is_not_reached_and_answers_a_reached_design():
    result = design(TARGET, dl_over_lgb=0.3, budget_evals=2000, seed=0)
    assert result.solver == "closest-stable" and result.stable_target and not result.reached
    assert "not reached" in result.verdict and result.error > 1e-3
    assert result.holds_margin
