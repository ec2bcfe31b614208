"""The magnetisation that holds a target in a field (docs/physics.md, section 14): the target's
balance is linear in the magnetisation, so a made profile comes back exactly, and a shape a
magnetisation cannot make (one that needs a net force) is refused by its checks."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.errors import InputError
from rodbench.inverse.magnetisation import design_magnetisation
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

FIELD = Scene(magnetic_field=(0.5, 1.0), magnetisation_angle=0.3, gravity_scale=1.0)


def test_a_graded_magnetisation_under_its_weight_comes_back_per_edge():
    n = 51
    natural = 0.03 * np.sin(np.linspace(0.0, 3.0, n - 2))
    truth = 6.0 * np.cos(np.linspace(0.0, 2.0, n - 1))
    truth[0] = truth[1]                           # edge 0 is in the clamp
    made = Scene(magnetic_field=FIELD.magnetic_field, magnetisation_angle=0.3,
                 magnetoelastic_number=tuple(truth))
    target = solve_scene(natural, 0.05, 0.2, made).xy + np.array([3.0, -1.0])
    result = design_magnetisation(target, 0.05, FIELD, natural=natural)
    assert result.ok and not result.at_bound
    assert np.abs(result.magnetoelastic_number - truth).max() < 1e-6


def test_segments_come_back_and_a_net_force_cannot_be_made():
    n = 41
    made = Scene(magnetic_field=(0.0, 1.0), gravity_scale=0.0,
                 magnetoelastic_number=(5.0,) * 20 + (-5.0,) * 20)
    target = solve_scene(np.zeros(n - 2), 0.05, 0.0, made).xy
    result = design_magnetisation(target, 0.05, Scene(magnetic_field=(0.0, 1.0),
                                                      gravity_scale=0.0), segments=2)
    assert result.ok
    assert np.allclose(result.parameters, [5.0, -5.0], atol=1e-6)
    # a dead tip force down, across a field along +x: the forces of a magnetisation along the
    # rod lie along the field and sum to zero, and three segments do not make the shape
    pulled = solve_scene(np.zeros(n - 2), 0.05, 0.0,
                         Scene(point_forces=[(-1, 0.0, -40.0)], gravity_scale=0.0)).xy
    best = design_magnetisation(pulled, 0.05, Scene(magnetic_field=(1.0, 0.0),
                                                    gravity_scale=0.0), segments=3)
    assert not best.ok and best.error > 1e-3


def test_the_segment_count_must_fit_the_rod():
    target = solve_scene(np.zeros(9), 0.05).xy
    with pytest.raises(InputError, match="1 to 9 segments"):
        design_magnetisation(target, 0.05, FIELD, segments=12)
    with pytest.raises(InputError, match="magnetic field"):
        design_magnetisation(target, 0.05, Scene(gravity_scale=0.5))


def test_design_answers_the_magnetisation_space_in_a_field(tmp_path, capsys):
    import json

    from rodbench import design, write_shape_csv
    from rodbench.cli import main

    made = Scene(magnetic_field=(0.0, 1.0), magnetoelastic_number=(8.0,) * 20 + (-3.0,) * 20)
    target = solve_scene(np.zeros(39), 0.05, 0.0, made).xy * 0.01
    result = design(target, dl_over_lgb=0.05, scene={"magnetic_field": [0.0, 1.0]},
                    space="magnetisation:2")
    assert result.solver == "space-lm" and result.reached and result.error < 1e-9
    assert np.allclose(list(result.space["parameters"].values()), [8.0, -3.0], atol=1e-8)
    path = tmp_path / "target.csv"
    write_shape_csv(path, target)
    capsys.readouterr()
    assert main(["design", str(path), "-o", str(tmp_path / "natural.csv"), "--dl-over-lgb",
                 "0.05", "--magnetic-field", "0,1", "--space", "magnetisation:2",
                 "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["space"] == "magnetisation:2"
    assert np.allclose(list(answer["parameters"].values()), [8.0, -3.0], atol=1e-8)
    with pytest.raises(InputError, match="needs a magnetic field"):
        design(target, dl_over_lgb=0.05, space="magnetisation:2")


def test_the_field_of_each_shape_of_a_sequence_comes_back():
    from rodbench.inverse.magnetisation import field_for_target

    n = 41
    natural = 0.02 * np.cos(np.linspace(0.0, 2.0, n - 2))
    profile = tuple(np.linspace(1.0, 0.3, n - 1))
    rod = Scene(magnetic_field=(1.0, 0.0), magnetoelastic_number=profile,
                magnetisation_angle=0.4, gravity_scale=1.0)
    for strength, angle in ((2.0, 0.5), (6.0, 1.2), (9.0, 2.0)):
        field = Scene(magnetic_field=(np.cos(angle), np.sin(angle)),
                      magnetoelastic_number=tuple(strength * np.array(profile)),
                      magnetisation_angle=0.4)
        target = solve_scene(natural, 0.04, 0.1, field).xy
        found = field_for_target(target, 0.04, rod, natural=natural)
        assert found.ok and found.residual < 1e-9
        assert found.strength == pytest.approx(strength, rel=1e-7)
        assert found.angle == pytest.approx(angle, abs=1e-7)
    with pytest.raises(InputError, match="magnetisation"):
        field_for_target(target, 0.04, Scene(gravity_scale=0.5))


def test_the_designable_field_strengths_end_where_a_dense_scan_says():
    from rodbench.benchmark.family import get_family
    from rodbench.inverse.magnetisation import designable_at, designable_strengths
    from rodbench.model.magnetic import critical_magnetoelastic_number

    straight = np.column_stack((np.arange(41.0), np.zeros(41)))
    against = Scene(magnetic_field=(-1.0, 0.0), magnetoelastic_number=1.0, gravity_scale=0.0)
    ((low, high),) = designable_strengths(straight, 0.1, against)
    assert low == pytest.approx(0.01) and high == pytest.approx(
        critical_magnetoelastic_number(41), rel=2e-3)
    problem = get_family("magnetic").make("curled-00")
    ranges = designable_strengths(problem.target, problem.dl_over_lgb, problem.scene,
                                  low=0.1, high=30.0, samples=13)
    scan = np.geomspace(0.1, 30.0, 61)
    inside = [any(a * 1.003 <= s <= b / 1.003 for a, b in ranges) for s in scan]
    outside = [all(not a / 1.003 <= s <= b * 1.003 for a, b in ranges) for s in scan]
    flags = [designable_at(problem.target, problem.dl_over_lgb, problem.scene, s) for s in scan]
    assert any(flags)                                  # at its own strength (1) at least
    for s, flag, i, o in zip(scan, flags, inside, outside, strict=True):
        assert (flag or not i) and (not flag or not o), s
