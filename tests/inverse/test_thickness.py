"""The bottom-up moment balance for thickness (docs/physics.md, section 12)."""

import numpy as np
import pytest

from rodbench.errors import InputError
from rodbench.inverse.thickness import design_thickness, thickness_from_turning
from rodbench.model.geometry import turning_to_xy
from rodbench.model.profile import positive_roots, scene_of_sections
from rodbench.model.scene_static import solve_scene


def _profile(n_nodes: int, seed: int) -> np.ndarray:
    """A smooth random radius ratio per edge, edge 0 equal to edge 1 (it lies in the clamp)."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, n_nodes - 1)
    ratio = 1.0 + sum(rng.uniform(-0.15, 0.15) * np.cos(k * np.pi * s) for k in range(1, 4))
    ratio[0] = ratio[1]
    return ratio


@pytest.mark.parametrize(("n_nodes", "dl_over_lgb", "seed"),
                         [(21, 0.2, 0), (51, 0.08, 1), (101, 0.04, 2), (101, 0.03, 3)])
def test_recovers_a_known_profile_of_a_straight_rod(n_nodes, dl_over_lgb, seed):
    truth = _profile(n_nodes, seed)
    natural = np.zeros(n_nodes - 2)
    held = solve_scene(natural, dl_over_lgb, 0.0, scene_of_sections(truth**2))
    assert held.ok
    result = design_thickness(held.xy, dl_over_lgb)
    assert result.ok and result.error < 1e-9
    assert np.max(np.abs(result.radius_ratio / truth - 1.0)) < 1e-6


def test_recovers_a_profile_under_a_curved_natural_shape():
    n_nodes, dl_over_lgb = 61, 0.06
    truth = _profile(n_nodes, 7)
    natural = -0.02 * np.sin(np.linspace(0.0, 3.0, n_nodes - 2))
    held = solve_scene(natural, dl_over_lgb, 0.3, scene_of_sections(truth**2))
    result = design_thickness(held.xy, dl_over_lgb, natural=natural)
    assert result.error < 1e-9
    assert np.max(np.abs(result.radius_ratio / truth - 1.0)) < 1e-6


def test_a_target_bent_against_the_weight_has_no_radius():
    turning = np.full(19, 0.02)          # a horizontal clamp curling upwards
    result = thickness_from_turning(turning, 0.1)
    assert result.no_radius_node == 19 and not result.ok
    with pytest.raises(InputError, match="no radius holds the target at node 19"):
        design_thickness(turning_to_xy(turning), 0.1)


def test_radius_range_refuses_a_profile_outside_it():
    truth = _profile(31, 4)
    held = solve_scene(np.zeros(29), 0.1, 0.0, scene_of_sections(truth**2))
    with pytest.raises(InputError, match="outside"):
        design_thickness(held.xy, 0.1, radius_range=(truth.min() + 0.01, 2.0))
    assert design_thickness(held.xy, 0.1, radius_range=(0.5, 2.0)).ok


@pytest.mark.parametrize(("a", "b", "c"),
                         [(-1.0, 1e8, 1.0), (2.0, -3.0, 1.0), (1.0, 1.0, 1.0), (0.0, 2.0, -1.0)])
def test_positive_roots_solve_the_quadratic(a, b, c):
    for x in positive_roots(a, b, c):
        assert x > 0.0 and abs(a * x * x + b * x + c) <= 1e-12 * max(abs(a * x * x), abs(b * x),
                                                                       abs(c))
    assert len(positive_roots(a, b, c)) == {(-1.0, 1e8, 1.0): 1, (2.0, -3.0, 1.0): 2,
                                            (1.0, 1.0, 1.0): 0, (0.0, 2.0, -1.0): 1}[(a, b, c)]


def test_the_radius_in_metres_does_not_depend_on_the_reference_rod():
    from rodbench.inverse.thickness import radius_profile
    from rodbench.model.parameters import Rod

    truth = 0.8e-3 * _profile(41, 5)            # metres, per edge
    rod = Rod(2e6, 1e-3, 1100.0)
    dl = 0.004
    held = solve_scene(np.zeros(39), rod.dl_over_lgb(dl), 0.0,
                       scene_of_sections((truth / rod.radius) ** 2))
    target = held.xy * dl
    alone, _ = radius_profile(target, 2e6, 1100.0)
    boxed, _ = radius_profile(target, 2e6, 1100.0, radius_range=(0.5e-3, 1.5e-3))
    assert np.max(np.abs(alone / truth - 1.0)) < 1e-6
    assert np.max(np.abs(boxed / truth - 1.0)) < 1e-6
    with pytest.raises(InputError, match="outside"):
        radius_profile(target, 2e6, 1100.0, radius_range=(0.5e-3, 0.8e-3))


def _sag(tmp_path, natural_turning, youngs_modulus, truth):
    """A target in m: the rod of radii ``truth`` (m per edge) and 1 cm edges sagging."""
    from rodbench.model.geometry import write_shape_csv
    from rodbench.model.parameters import Rod

    rod = Rod(youngs_modulus, 1e-3, 1000.0)
    held = solve_scene(natural_turning, rod.dl_over_lgb(0.01), 0.0,
                       scene_of_sections((truth / rod.radius) ** 2))
    write_shape_csv(tmp_path / "sag.csv", held.xy * 0.01)
    return str(tmp_path / "sag.csv")


def test_design_space_thickness_answers_the_profile(tmp_path, capsys):
    import json

    from rodbench import cli
    from rodbench.model.geometry import read_shape_csv

    truth = 1e-3 * _profile(41, 6)
    target = _sag(tmp_path, np.zeros(39), 5e7, truth)
    natural = str(tmp_path / "natural.csv")
    assert cli.main(["design", target, "-o", natural, "--space", "thickness",
                     "--youngs-modulus", "5e7", "--density", "1000",
                     "--radius-range", "0.5e-3,2e-3", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["solver"] == "moment-balance" and summary["reached"]
    assert summary["error"] < 1e-9 and not summary["deformed_self_contact"]
    assert np.max(np.abs(np.array(summary["radius_profile"]) / truth - 1.0)) < 1e-6
    straight = read_shape_csv(natural)
    np.testing.assert_allclose(straight[:, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(straight[-1, 0], 0.4, rtol=1e-12)


@pytest.mark.parametrize(("extra", "message"), [
    (["--dl-over-lgb", "0.1"], "drop --dl-over-lgb"),
    (["--radius-range", "1e-3"], "--radius-range takes R_MIN,R_MAX"),
    (["--radius-range", "0.1e-3,0.2e-3"], "outside [0.0001, 0.0002]"),
])
def test_design_space_thickness_refuses_in_one_sentence(tmp_path, capsys, extra, message):
    from rodbench import cli

    target = _sag(tmp_path, np.zeros(19), 5e7, np.full(20, 1e-3))
    argv = ["design", target, "-o", str(tmp_path / "n.csv"), "--space", "thickness",
            "--youngs-modulus", "5e7", "--density", "1000", *extra]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_a_rod_hanging_plumb_and_unbent_has_its_radius_unfixed():
    turning = np.zeros(9)
    with pytest.raises(InputError, match="hangs plumb there with its natural curvature"):
        design_thickness(turning_to_xy(turning, -np.pi / 2), 0.1)
