"""Designs for rods held at both ends (rodbench/inverse/held.py, docs/physics.md section 10):
the family of exact designs, the two criteria, and the round trip through ``design``."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench import Scene, design, forward, turning_to_xy
from rodbench.inverse.held import design_held, held_family
from rodbench.model import _held_kernels as kernels
from rodbench.model.held import _system, held_stability
from rodbench.model.metrics import error_eq7
from rodbench.model.scene_static import solve_scene

N = 41
NATURAL = -0.02 + 0.05 * np.sin(np.linspace(0.0, 3.0, N - 2))
SCENES = [
    Scene(support="clamped-pinned", far_end=(0.8, 0.1)),
    Scene(support="clamped-pinned", far_end=(0.6, -0.3), point_masses=[(20, 0.4)]),
    Scene(support="clamped-clamped", far_end=(0.8, 0.0, 0.3)),
    Scene(support="clamped-clamped", far_end=(0.7, -0.2, -0.5), point_masses=[(20, 0.3)],
          point_forces=[(10, 0.1, 0.0)]),
]


def _target(scene: Scene, dl_over_lgb: float = 0.1, theta0: float = 0.2):
    eq = solve_scene(NATURAL, dl_over_lgb, theta0, scene)
    assert eq.ok
    return eq


def _lagrangian_residual(theta, natural, reaction, dl_over_lgb, scene):
    system = _system(natural, theta[0], scene, dl_over_lgb)
    work, miss = np.zeros((kernels.N_WORK, theta.size + 1)), np.empty(2)
    kernels.assemble(theta, np.asarray(reaction, float), 2.0, system.kappabar, system.b,
                     system.v, system.h, system.path, system.clamped, system.free,
                     system.scale, False, work, miss)
    return max(np.abs(work[kernels.GRAD, :system.free]).max(), np.abs(miss).max())


@pytest.mark.parametrize("scene", SCENES, ids=lambda s: s.support)
def test_every_member_of_the_family_holds_the_target_in_equilibrium(scene):
    eq = _target(scene)
    family = held_family(eq.turning, 0.2, 0.1, scene)
    assert family.dimension == (3 if scene.support == "clamped-clamped" else 2)
    rng = np.random.default_rng(1)
    for _ in range(5):
        p = rng.normal(0.0, 0.02, family.dimension)
        natural = family.natural(p)
        theta = family.theta
        assert _lagrangian_residual(theta, natural, p[:2], 0.1, scene) < 1e-12
    # the forward solve's own reaction is a member, and its natural shape is the truth
    truth = np.array(eq.info["reaction"])
    if family.dimension == 3:  # the far clamp's moment: tau at the last node
        kappa, s = family.kappa[-1], family.s[-1]
        kbar = 2.0 * np.tan(0.5 * NATURAL[-1])
        truth = np.append(truth, family.b[-1] * (kappa - kbar) * s)
    assert np.abs(family.natural(truth) - NATURAL).max() < 1e-8


@pytest.mark.parametrize("criterion", ["least-stress", "straightest"])
def test_each_criterion_is_least_at_its_optimum(criterion):
    eq = _target(SCENES[3])
    family = held_family(eq.turning, 0.2, 0.1, SCENES[3])
    c, d = family.criterion(criterion)
    best = np.linalg.lstsq(c, d, rcond=None)[0]

    def value(p):
        natural = family.natural(p)
        kappabar = 2.0 * np.tan(0.5 * natural)
        if criterion == "straightest":
            return np.sum(kappabar**2)
        return np.sum((family.b * (family.kappa - kappabar)) ** 2)

    assert value(best) == pytest.approx(np.sum((c @ best - d) ** 2), rel=1e-9)
    rng = np.random.default_rng(2)
    assert all(value(best + rng.normal(0.0, 1e-3, 3)) > value(best) for _ in range(20))


@pytest.mark.parametrize("scene", SCENES, ids=lambda s: s.support)
@pytest.mark.parametrize("criterion", ["least-stress", "straightest"])
def test_design_held_reproduces_the_target_with_every_member_it_reports(scene, criterion):
    eq = _target(scene)
    held = design_held(eq.turning, 0.2, eq.xy, 0.1, scene, criterion, 0.01)
    theta = held_family(eq.turning, 0.2, 0.1, scene).theta
    assert held.chosen.kept and held.chosen.criterion == criterion
    assert held.members and held.members[0] is held.chosen
    for member in held.members:
        assert member.kept
        again = solve_scene(member.natural, 0.1, 0.2, scene)
        assert again.ok and error_eq7(again.xy, eq.xy) < 1e-9
        assert held_stability(theta, member.natural, member.parameters[:2], 0.1,
                              scene)[0]


def test_design_of_a_held_target_in_its_units_and_frame():
    natural = turning_to_xy(NATURAL, theta0=0.2, dl=0.01) + np.array([1.0, 2.0])
    for far in ([1.3, 2.05], [1.3, 2.0, 0.3]):
        target = forward(natural, dl_over_lgb=0.1, scene={"far_end": far}).xy
        for criterion in ("least-stress", "straightest"):
            result = design(target, dl_over_lgb=0.1, scene={"far_end": far},
                            criterion=criterion)
            assert result.solver == "statics" and result.reached and result.holds_margin
            assert result.error < 1e-9 and result.verdict == ""
            held = result.to_dict()["held"]
            assert held["family_dimension"] == len(far)
            assert held["criterion"] == criterion and held["reaction"]["reached"]
            assert "family of dimension" in result.message


def test_design_refuses_an_unknown_criterion():
    from rodbench.errors import InputError

    with pytest.raises(InputError, match="criterion must be one of"):
        design(turning_to_xy(NATURAL, dl=0.01), dl_over_lgb=0.1, criterion="prettiest")


@pytest.mark.parametrize("family", ["clamped-clamped", "clamped-pinned"])
def test_the_held_families_are_designed_to_round_off_by_statics(family):
    from rodbench.benchmark.family import get_family
    from rodbench.benchmark.solver import run_solver
    from rodbench.benchmark.suites import SUITES

    members = {(f, i) for f, i, _ in SUITES["scenes"].members} & {
        (f, i) for f, i, _ in SUITES["full"].members}
    for instance in get_family(family).instances():
        assert (family, instance) in members
        problem = get_family(family).make(instance)
        assert problem.feasible and problem.scene.support == family
        truth = problem.score(problem.natural)
        assert truth.error < 1e-12 and truth.stable, problem.name
        again = get_family(family).make(instance)
        assert np.array_equal(again.target, problem.target)  # seeded
        solved = run_solver("statics", problem)
        assert solved.score.error < 1e-9 and solved.score.stable, problem.name
        assert f"family of dimension {3 if family == 'clamped-clamped' else 2}" in solved.message


def test_bad_held_input_to_design_is_one_sentence_and_exit_2(tmp_path, capsys):
    from rodbench import write_shape_csv
    from rodbench.cli import main

    write_shape_csv(tmp_path / "t.csv", turning_to_xy(NATURAL, dl=0.01))
    args = ["design", str(tmp_path / "t.csv"), "-o", str(tmp_path / "x.csv"),
            "--dl-over-lgb", "0.1", "--far-end"]
    for far, words in (("5,5", "further from the clamp than the rod's length"),
                       ("0.1,0.0", "the target's far end is not at the far support"),
                       ("1,2,3,4", "X,Y or X,Y,ANGLE")):
        assert main([*args, far]) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1 and "Traceback" not in err
    from rodbench.errors import InputError

    with pytest.raises(InputError, match="a pinned far end turns freely"):
        Scene(support="clamped-pinned", far_end=(0.5, 0.0, 0.1))


def test_a_far_clamp_angle_is_an_angle_modulo_two_pi():
    eq = _target(SCENES[2])
    target = eq.xy * 0.01
    angle = SCENES[2].far_end[2]
    results = [design(target, dl_over_lgb=0.1, scene={"far_end": [0.32, 0.0, angle + turn]})
               for turn in (0.0, 2.0 * np.pi, -4.0 * np.pi)]
    assert all(r.reached and r.error < 1e-9 for r in results)
    for other in results[1:]:
        assert np.abs(other.natural_turning - results[0].natural_turning).max() < 1e-9


def test_a_refused_far_end_says_where_the_target_ends_and_how_far_from_the_support(tmp_path,
                                                                                   capsys):
    from rodbench import write_shape_csv
    from rodbench.cli import main

    eq = _target(SCENES[2])
    write_shape_csv(tmp_path / "t.csv", eq.xy * 0.01)  # ends at (0.32, 0) with its edge at 0.3
    args = ["design", str(tmp_path / "t.csv"), "-o", str(tmp_path / "x.csv"), "--far-end"]
    assert main([*args, "0.32,0.03,0.5", "--dl-over-lgb", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "the target ends at (0.32, 0), 0.03 (its units, 0.075 L) from the support at " \
           "(0.32, 0.03)" in err
    assert "its last edge at 0.3 rad, 0.2 rad (mod 2 pi) from the support's" in err
    assert main([*args, "0.32,0.03", "--youngs-modulus", "1e6", "--radius", "0.001",
                 "--density", "1000"]) == 2  # the made rod ends at the support: a sure miss
    assert "0.03 (its units, 0.075 L) from the support" in capsys.readouterr().err
