"""Scenes through ``rodbench.design``/``forward`` and their flags (docs/physics.md, section 10):
round trips to eq. (7) error 1e-9, physical units against nondimensional ones, bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import rodbench
from rodbench import Rod, Scene, design, forward
from rodbench.cli import main

ROD = Rod(1e8, 1e-3, 1000.0)
NATURAL = rodbench.turning_to_xy(0.15 * np.sin(np.linspace(0.0, 3.0, 38)), theta0=0.4, dl=0.01)
"""A natural shape free of self-contact at the rod's radius (0.3 rad a node would coil through
itself, and `design` would say so)."""
TAPER = list(np.linspace(1e-3, 0.5e-3, 40))


@pytest.mark.parametrize("scene", [{"tip_mass": 2e-3}, {"buoyancy": 500.0},
                                   {"radius_profile": TAPER},
                                   {"tip_mass": 1e-3, "point_forces": [[-1, 2e-3, 0.0]]}])
def test_design_reproduces_the_forward_shape_of_a_physical_scene(scene):
    deformed = forward(NATURAL, rod=ROD, scene=scene)
    assert deformed.ok
    assert deformed.tip_displacement != pytest.approx(forward(NATURAL, rod=ROD).tip_displacement)
    result = design(deformed.xy, rod=ROD, scene=scene)
    assert result.solver == "statics" and result.reached and result.verdict == ""
    assert result.physical["extrapolated"]
    # the made rod: the continuous rod's sag, exact to its discretisation (well under 1e-4 L)
    assert result.max_deviation < 1e-4
    assert np.abs(result.natural_xy - NATURAL).max() < 1e-4 * result.length


def test_physical_and_nondimensional_scenes_agree():
    length = 39 * 0.01
    rod_mass = ROD.density * math.pi * ROD.radius**2 * length
    physical = {"tip_mass": 2e-3, "buoyancy": 250.0, "radius_profile": TAPER}
    ratio = ROD.dl_over_lgb(0.01)
    fractions = {"tip_mass": 2e-3 / rod_mass, "buoyancy": 0.25,
                 "radius_profile": list(np.asarray(TAPER) / ROD.radius)}
    a = forward(NATURAL, dl_over_lgb=ratio, scene=fractions).xy
    b = forward(NATURAL, dl_over_lgb=ratio, scene=Scene.physical(
        ROD, length, radius_profile=TAPER, tip_mass=2e-3, fluid_density=250.0)).xy
    # the water lifts the rod alone: the tip mass weighs its whole 2 g in it
    scene = Scene(point_masses=[(-1, 2e-3 / rod_mass)], gravity_scale=0.75,
                  point_forces=[(-1, 0.0, -0.25 * 2e-3 / rod_mass)],
                  stiffness=(np.asarray(TAPER[1:-1]) / 1e-3) ** 4,
                  weight=(np.asarray(TAPER) / 1e-3) ** 2)
    c = forward(NATURAL, dl_over_lgb=ratio, scene=scene).xy
    assert np.abs(a - b).max() < 1e-12 and np.abs(a - c).max() < 1e-12
    made = forward(NATURAL, rod=ROD, scene=physical)  # the continuous rod, the same loads
    assert made.ok and made.discretisation_error < 1e-4
    assert 0.0 < np.abs(made.xy - a).max() < 0.05 * length  # the discrete rod, first order


def test_the_command_line_scene_flags_and_file(tmp_path, capsys):
    rodbench.write_shape_csv(tmp_path / "n.csv", NATURAL)
    (tmp_path / "taper.csv").write_text("radius\n" + "\n".join(map(str, TAPER)) + "\n")
    (tmp_path / "s.toml").write_text('tip_mass = 0.002\nradius_profile = "taper.csv"\n')
    material = ["--youngs-modulus", "1e8", "--radius", "1e-3", "--density", "1000"]
    assert main(["forward", str(tmp_path / "n.csv"), "-o", str(tmp_path / "d.csv"), *material,
                 "--scene", str(tmp_path / "s.toml"), "--buoyancy", "300"]) == 0
    expected = forward(NATURAL, rod=ROD, scene={"tip_mass": 2e-3, "radius_profile": TAPER,
                                                "buoyancy": 300.0}).xy
    assert np.abs(rodbench.read_shape_csv(tmp_path / "d.csv") - expected).max() < 1e-12
    assert main(["design", str(tmp_path / "d.csv"), "-o", str(tmp_path / "back.csv"), *material,
                 "--tip-mass", "0.002", "--radius-profile", str(tmp_path / "taper.csv"),
                 "--buoyancy", "300"]) == 0
    assert np.abs(rodbench.read_shape_csv(tmp_path / "back.csv") - NATURAL).max() < 1e-4 * 0.39
    assert main(["forward", str(tmp_path / "n.csv"), "-o", str(tmp_path / "d2.csv"),
                 "--dl-over-lgb", "0.1", "--tip-mass", "0.5"]) == 0


@pytest.mark.parametrize(("flags", "words"), [
    (["--tip-mass", "-0.5"], "cannot be negative"),
    (["--buoyancy", "1.5"], "less than the rod's"),
    (["--resample", "30", "--radius-profile", "taper.csv"], "has 40 radii"),
    (["--scene", "bad.toml"], "a scene has no tip_mas"),
    (["--scene", "nothere.toml"], "cannot read it"),
    (["--scene", "broken.toml"], "not valid TOML"),
    (["--scene", "pinned.toml"], "a scene has no support"),
])
def test_bad_scene_flags_give_one_sentence_and_exit_2(flags, words, tmp_path, capsys,
                                                      monkeypatch):
    monkeypatch.chdir(tmp_path)
    rodbench.write_shape_csv("n.csv", NATURAL)
    (tmp_path / "taper.csv").write_text("radius\n" + "\n".join(map(str, TAPER)) + "\n")
    (tmp_path / "bad.toml").write_text("tip_mas = 1\n")
    (tmp_path / "broken.toml").write_text("tip_mass = \n")
    (tmp_path / "pinned.toml").write_text("support = 'clamped-pinned'\n")
    assert main(["forward", "n.csv", "-o", "d.csv", "--dl-over-lgb", "0.1", *flags]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err and err.count("\n") == 1


def test_the_der_model_runs_a_scene_from_the_command_line(tmp_path):
    rodbench.write_shape_csv(tmp_path / "n.csv", NATURAL)
    assert main(["forward", str(tmp_path / "n.csv"), "-o", str(tmp_path / "d.csv"),
                 "--dl-over-lgb", "0.1", "--tip-mass", "0.5", "--model", "der",
                 "--radius-over-dl", "0.01"]) == 0
    static = forward(NATURAL, dl_over_lgb=0.1, scene={"tip_mass": 0.5}).xy
    gap = np.abs(rodbench.read_shape_csv(tmp_path / "d.csv") - static).max()
    assert gap < 1e-4 * 0.39  # the rod's length is 0.39 of the CSV's units


def test_forward_holds_the_far_end_where_told_and_design_refuses_a_target_off_it(tmp_path, capsys):
    rodbench.write_shape_csv(tmp_path / "n.csv", NATURAL)
    origin, length = NATURAL[0], 39 * 0.01
    far = [float(v) for v in origin + np.array([0.7, -0.3]) * length]
    args = ["forward", str(tmp_path / "n.csv"), "-o", str(tmp_path / "d.csv"),
            "--dl-over-lgb", "0.05"]
    assert main([*args, "--far-end", f"{far[0]!r},{far[1]!r}"]) == 0
    held = rodbench.read_shape_csv(tmp_path / "d.csv")
    assert np.allclose(held[-1], far, atol=1e-9)
    assert main([*args, "--far-end", f"{far[0]!r},{far[1]!r},-0.5"]) == 0
    clamped = rodbench.read_shape_csv(tmp_path / "d.csv")
    last = clamped[-1] - clamped[-2]
    assert np.allclose(clamped[-1], far, atol=1e-9)
    assert np.arctan2(last[1], last[0]) == pytest.approx(-0.5, abs=1e-9)
    capsys.readouterr()
    assert main([*args, "--far-end", "5,5"]) == 2
    assert "further from the clamp than the rod's length" in capsys.readouterr().err
    design_args = ["design", str(tmp_path / "d.csv"), "-o", str(tmp_path / "x.csv"),
                   "--dl-over-lgb", "0.05", "--json", "--far-end"]
    assert main([*design_args, f"{far[0]!r},{far[1]!r},-0.5", "--criterion", "straightest"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["error"] < 1e-9 and summary["reached"] and summary["holds_margin"]
    assert summary["held"]["family_dimension"] == 3
    assert summary["held"]["criterion"] == "straightest"
    assert main([*design_args, f"{far[0] + 0.01!r},{far[1]!r},-0.5"]) == 2
    err = capsys.readouterr().err
    assert "the target's far end is not at the far support" in err and err.count("\n") == 1
    assert main([*args, "--far-end", "1,2,3,4"]) == 2
    assert "X,Y or X,Y,ANGLE" in capsys.readouterr().err


def test_show_draws_a_scene_problem(tmp_path, capsys):
    path = tmp_path / "pull.png"
    assert main(["show", "tip-loaded/pull-00", "-o", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_design_fits_a_design_space_in_a_scene():
    """An arcs:2 natural shape sagged under a tip mass is designed back in the arcs:2 space,
    the scene's exact Jacobian in its Levenberg-Marquardt."""
    from rodbench.model.design_space import parse_space

    arcs = rodbench.turning_to_xy(parse_space("arcs:2", 40).turning(np.array([0.4, 2.0, -1.0])),
                                  theta0=0.3)
    scene = {"tip_mass": 0.4}
    sagged = forward(arcs, dl_over_lgb=0.03, scene=scene)
    result = design(sagged.xy, dl_over_lgb=0.03, scene=scene, space="arcs:2")
    assert result.solver == "space-lm" and result.reached and result.error < 1e-9
    assert np.abs(result.natural_xy - arcs).max() < 1e-6


CURL = rodbench.turning_to_xy(np.diff(-0.2 - 2.5 * np.linspace(0.0, 1.0, 41) ** 2),
                              theta0=-0.2)
"""A soft curl (41 nodes) that no rod holds under a tip mass of 1.8 times its own mass."""


def test_auto_searches_where_a_scenes_closed_form_misses():
    """In a scene `auto` runs the closed form where it reaches the target and `closest-stable`
    where it does not: on the curl, whose closed form's loaded rod settles 0.61 L away, the
    search lands at least twice as close, holding the margin."""
    scene = {"tip_mass": 1.8}
    closed = design(CURL, dl_over_lgb=0.139, scene=scene, solver="statics")
    assert not closed.reached and closed.max_deviation > 0.6
    searched = design(CURL, dl_over_lgb=0.139, scene=scene, budget_evals=4000)
    assert searched.solver == "closest-stable" and searched.holds_margin
    assert searched.max_deviation <= 0.5 * closed.max_deviation


def test_design_says_an_unreached_statics_scene_design_was_not_searched(tmp_path, capsys):
    """`--solver statics` in a scene answers the closed form, which a soft curl's loaded rod
    does not reach: stderr says it misses, and that the design written is statics' own, not a
    searched closest one."""
    target = tmp_path / "curl.csv"
    np.savetxt(target, CURL * 0.005, delimiter=",", header="x,y", comments="")
    status = main(["design", str(target), "-o", str(tmp_path / "natural.csv"),
                   "--youngs-modulus", "2e6", "--radius", "2e-3", "--density", "1100",
                   "--tip-mass", "0.002", "--solver", "statics"])
    err = capsys.readouterr().err
    first = err.split("\n")[0]
    assert status == 5 and "misses the target" in first and "not reached" in first
    assert first.endswith("wrote the statics design, which no search refined.")


def _sagged_elastica(rod: Rod, length: float, fluid: float, tip_mass: float) -> np.ndarray:
    """The tip of a straight continuous cantilever, clamped level, in a fluid of density
    ``fluid`` carrying ``tip_mass`` kg at its tip, by collocation in ``t = s / L``:
    ``theta'' = (w (1 - t) + p) cos(theta)``, ``w = q L^3 / EI``, ``q = (rho - rho_fluid) pi r^2
    g``, ``p = M g L^2 / EI``, ``theta(0) = theta'(1) = 0``, the loads raised in steps."""
    from scipy.integrate import solve_bvp

    area = math.pi * rod.radius**2
    ei = rod.youngs_modulus * area * rod.radius**2 / 4.0
    w = (rod.density - fluid) * area * rod.gravity * length**3 / ei
    p = tip_mass * rod.gravity * length**2 / ei
    t = np.linspace(0.0, 1.0, 101)
    y = np.vstack([np.zeros_like(t), np.zeros_like(t), t, np.zeros_like(t)])
    for load in np.linspace(0.1, 1.0, 10):
        sol = solve_bvp(lambda u, v, f=load: np.vstack([
            v[1], f * (w * (1.0 - u) + p) * np.cos(v[0]), np.cos(v[0]), np.sin(v[0])]),
            lambda a, b: np.array([a[0], b[1], a[2], a[3]]), t, y, tol=1e-10,
            max_nodes=100000)
        assert sol.success
        t, y = sol.x, sol.y
    return length * sol.sol(1.0)[2:]


@pytest.mark.parametrize("fluid", [0.0, 500.0])
def test_a_tip_mass_in_a_fluid_weighs_its_whole_mass_the_fluid_lifting_the_rod(fluid):
    rod, length, mass = Rod(2e7, 1e-3, 1000.0), 0.3, 1e-3  # L = 2.9 L_gb; M = a third of the rod
    straight = rodbench.turning_to_xy(np.zeros(59), dl=length / 60)
    made = forward(straight, rod=rod, scene={"tip_mass": mass, "buoyancy": fluid})
    tip = _sagged_elastica(rod, length, fluid, mass)
    assert made.ok and np.abs(made.xy[-1] - tip).max() < 1e-4 * length
    # the fluid lifting the tip mass as well (as if of the rod's density) is far off
    lifted = _sagged_elastica(rod, length, fluid, mass * (1.0 - fluid / rod.density))
    assert fluid == 0.0 or np.abs(made.xy[-1] - lifted).max() > 0.01 * length
    # Scene.physical, the nondimensional scene, says the same
    ratio = rod.dl_over_lgb(length / 59)
    a = forward(straight, dl_over_lgb=ratio, scene=Scene.physical(
        rod, length, tip_mass=mass, fluid_density=fluid)).xy
    b = forward(straight, dl_over_lgb=ratio, scene={"tip_mass": mass / (rod.density * math.pi
                                                                          * 1e-6 * length),
                                                      "buoyancy": fluid / rod.density}).xy
    assert np.abs(a - b).max() < 1e-12


def test_a_searched_design_the_made_rod_cannot_take_answers_the_closed_form():
    """With a material the search runs on the coarsest rod; where its design's curve turns by
    more than half a turn within an edge of the finer rods (the statics refinement of a curl
    no rod holds under a 5 g tip mass), the made rod is the closed form's, with the reason."""
    s = np.linspace(0.0, 1.0, 41)
    curl = rodbench.turning_to_xy(np.diff(0.3 + 3.0 * s**2), theta0=0.3, dl=0.005)
    result = design(curl, rod=Rod(1e6, 2e-3, 1100.0), scene={"tip_mass": 0.005},
                    solver="statics", budget_evals=300)
    assert not result.reached and "so it cannot be made: answered the closed form" in result.verdict


def test_with_a_material_auto_answers_no_further_than_the_closed_form():
    """The silicone curl (E = 1e6 Pa, r = 2 mm, 200 mm) under a 5 g tip mass with a material:
    the search's made rod, or the closed form's where that lands closer."""
    silicone, scene = Rod(1e6, 2e-3, 1100.0), {"tip_mass": 0.005}
    closed = design(CURL * 0.005, rod=silicone, scene=scene, solver="statics")
    searched = design(CURL * 0.005, rod=silicone, scene=scene, budget_evals=4000)
    assert searched.solver == "closest-stable"
    assert searched.max_deviation <= closed.max_deviation
    if searched.max_deviation == closed.max_deviation:  # the search's made rod landed further
        assert "answered the closed form" in searched.verdict
    else:
        assert searched.holds_margin
