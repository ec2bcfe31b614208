"""Design spaces (docs/physics.md, section 12): their maps, Jacobians, the views every
whole-vector solver searches them through, and the gradient solver's recovery of a target
made in a space."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from rodbench.benchmark.family import get_family
from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver
from rodbench.benchmark.space import ArcsSpace, SolverBox, SpaceObjective, parse_space
from rodbench.benchmark.suites import make_problem, suite_members
from rodbench.errors import InputError
from rodbench.inverse.space_fit import SpaceLeastSquares
from rodbench.model.inextensible import solve_static
from rodbench.runner.tasks import make_tasks

ARCS = np.array([0.3, 0.35, 0.5, 3.0, -4.0, 6.0, -2.0])
"""Four arcs on 61 nodes: fractions of the rod left, curvatures times L."""


def _numeric_jacobian(space, p, h=1e-6):
    return np.array([(space.turning(p + h * e) - space.turning(p - h * e)) / (2 * h)
                     for e in np.eye(space.dimension)]).T


@pytest.mark.parametrize("spec", ["arcs:1", "arcs:3", "spline:2", "spline:5", "turning"])
def test_the_jacobian_is_the_derivative_of_the_map(spec):
    space = parse_space(spec, 30)
    rng = np.random.default_rng(3)
    p = space.lower + (space.upper - space.lower) * rng.uniform(0.3, 0.7, space.dimension)
    if spec.startswith("arcs"):
        p[space.n_arcs - 1:] /= 20.0
    assert np.allclose(space.jacobian(p), _numeric_jacobian(space, p), atol=1e-8)


def test_an_arc_turns_each_node_by_the_papers_angle():
    space = ArcsSpace(1, 30)
    k_dl = 0.2
    assert np.allclose(space.turning(np.array([k_dl * 29])), 2 * np.arctan(k_dl / 2))


def test_an_arc_end_inside_an_edge_shares_the_jump_between_its_two_nodes():
    space = ArcsSpace(2, 21)
    # ends at s = 10.25 (a quarter into edge [10, 11]); curvature 0 then k dl = 0.1
    f = 10.25 / 20
    turning = space.turning(np.array([f, 0.0, 0.1 * 20]))
    kappa = 2 * np.tan(turning / 2)
    # node 10's hat holds (1 - 0.25)^2 / 2 of the second arc, node 11's 1 - 0.25^2 / 2
    assert kappa[9] == pytest.approx(0.1 * 0.75**2 / 2)
    assert kappa[10] == pytest.approx(0.1 * (1 - 0.25**2 / 2))
    assert np.allclose(kappa[:9], 0.0) and np.allclose(kappa[11:], 0.1)
    # continuous as the end crosses node 11
    before, after = (space.turning(np.array([(11 + d) / 20, 0.0, 2.0])) for d in (-1e-9, 1e-9))
    assert np.abs(before - after).max() < 1e-9


def test_the_fit_of_a_spaces_own_shape_recovers_its_parameters():
    space = parse_space("arcs:4", 61)
    assert np.allclose(space.fit(space.turning(ARCS)), ARCS, atol=1e-8)
    spline = parse_space("spline:6", 61)
    q = np.array([2.0, -1.0, 4.0, 0.5, -3.0, 1.0])
    assert np.allclose(spline.fit(spline.turning(q)), q, atol=1e-8)


@pytest.mark.parametrize("spec", ["arcs", "arcs:0", "spline:1", "bezier:3", "arcs:99",
                                  "turning:3"])
def test_a_bad_space_is_an_input_error(spec):
    with pytest.raises(InputError):
        parse_space(spec, 30)


def _arcs_problem():
    space = parse_space("arcs:4", 61)
    natural = space.turning(ARCS)
    eq = solve_static(natural, 0.1, 0.3)
    return Problem("test", "arcs", 0, eq.xy, 0.1, natural=natural, tags={"space": "arcs:4"})


def test_the_view_counts_full_rod_solves_and_maps_the_box_onto_the_bounds():
    problem = _arcs_problem()
    space = parse_space("arcs:4", 61)
    box = SolverBox(space, -1.0, 1.0)
    assert np.allclose(box.parameters(-np.ones(7)), space.lower)
    assert np.allclose(box.coordinates(box.parameters(np.full(7, 0.3))), 0.3)
    base = Objective(problem, budget_evals=10)
    view = SpaceObjective(base, box)
    view.batch(np.zeros((3, 7)))
    view(box.coordinates(ARCS))
    assert base.budget.n_evals == 4 and view.best_error < 1e-9
    assert np.allclose(view.best_parameters, ARCS)


def test_a_whole_vector_solver_searches_the_space_on_the_budget():
    result = run_solver("sa", _arcs_problem(), budget_evals=50)
    assert result.n_evals == 50 and result.parameters.shape == (7,)
    assert np.allclose(result.natural, parse_space("arcs:4", 61).turning(result.parameters))


def test_the_gradient_solver_recovers_the_arcs_from_a_nearby_start():
    problem = _arcs_problem()
    start = ARCS + np.array([0.02, -0.02, 0.03, 0.3, 0.2, -0.3, 0.2])
    space = parse_space("arcs:4", 61)
    view = SpaceObjective(Objective(problem, budget_evals=200), SolverBox(space))
    lsq = SpaceLeastSquares(view, problem.target, problem.dl_over_lgb, 100)
    fit = lsq.run(lsq.evaluate(start))
    assert problem.score(space.turning(fit.x)).error < 1e-9
    assert np.allclose(fit.x, ARCS, atol=1e-6)


def test_the_gradient_solver_runs_without_a_space():
    natural = 0.3 * np.sin(np.linspace(0.0, 3.0, 18))
    eq = solve_static(natural, 0.15, 0.2)
    result = run_solver("space-lm", Problem("t", "plain", 0, eq.xy, 0.15), budget_evals=50)
    assert result.score.error < 1e-9 and result.parameters is None


def test_design_in_arcs_answers_the_table_a_person_bends_wire_to(tmp_path):
    space = parse_space("arcs:4", 61)
    target = solve_static(space.turning(ARCS), 0.1, 0.0).xy * 0.01
    path = tmp_path / "target.csv"
    np.savetxt(path, target, delimiter=",", header="x,y", comments="")
    table = tmp_path / "arcs.csv"
    out = subprocess.run(
        [sys.executable, "-m", "rodbench", "design", str(path), "--dl-over-lgb", "0.1",
         "--space", "arcs:4", "--resample", "61", "-o", str(tmp_path / "nat.csv"),
         "--export", str(table), "--json"], capture_output=True, text=True, check=True)
    summary = json.loads(out.stdout)
    assert summary["solver"] == "space-lm" and summary["space"] == "arcs:4"
    assert summary["error"] < 1e-9
    lengths = [arc["length"] for arc in summary["arcs"]]
    # arc 1 takes 0.3 of the 0.6 m rod, arc 2 0.35 of the rest...; radii are 1 / |k|
    assert np.allclose(lengths, [0.18, 0.147, 0.1365, 0.1365], atol=1e-9)
    assert np.allclose([arc["radius"] for arc in summary["arcs"]],
                       0.6 / np.abs(ARCS[3:]), rtol=1e-9)
    assert table.read_text().splitlines()[0] == "arc,start,length,radius,curvature,turns"


def test_an_arc_table_needs_an_arcs_space(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "rodbench", "design", "none.csv", "--dl-over-lgb", "0.1",
         "-o", str(tmp_path / "nat.csv"), "--export", str(tmp_path / "arcs.csv")],
        capture_output=True, text=True)
    assert out.returncode == 2 and "arcs:K" in out.stderr and "Traceback" not in out.stderr


@pytest.mark.parametrize("member", [m for m in suite_members("make")
                                    if m[0] in ("arcs", "spline")])
def test_the_gradient_solver_recovers_every_target_made_in_a_space(member):
    problem = make_problem(*member)
    assert problem.tags["reachable"] and problem.feasible
    result = run_solver("space-lm", problem, budget_evals=100)
    assert result.score.error < 1e-9
    assert np.allclose(result.parameters, problem.tags["parameters"], atol=1e-6)


def test_a_solver_that_needs_the_turning_angles_refuses_a_space():
    with pytest.raises(InputError, match="does not search design spaces"):
        run_solver("bottom-up", make_problem("arcs", "k2-n41"), budget_evals=10)


def test_the_runner_pairs_a_space_problem_only_with_solvers_that_search_spaces():
    problems = [make_problem("arcs", "k2-n41"), make_problem("random-smooth", "00")]
    tasks = make_tasks(problems, ["statics", "space-lm", "cma-es"], budget_evals=10)
    assert [(t.problem.family, t.solver) for t in tasks] == [
        ("arcs", "space-lm"), ("arcs", "cma-es"),
        ("random-smooth", "statics"), ("random-smooth", "space-lm"), ("random-smooth", "cma-es")]


def test_the_paper_curves_in_a_space_have_best_known_errors_the_solver_reaches():
    family = get_family("paper-spaces")
    assert set(family.best_known) == set(family.instances())
    problem = family.make("parabola-spline8")
    assert problem.tags["space"] == "spline:8" and problem.n_nodes == 26
    result = run_solver("space-lm", problem, budget_evals=300)
    best = family.best_known["parabola-spline8"][0]
    assert 0.999 * best <= result.score.error < 1.05 * best  # the long run went lower
