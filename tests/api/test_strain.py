"""The elastic limit: ``max_strain`` of a design, a yield strain that makes a design a miss,
``designable`` bounded by it, and the packaged table of typical materials
(rodbench/pipeline/strain.py, rodbench/model/materials.py)."""

from __future__ import annotations

import json
from importlib.resources import files

import numpy as np
import pytest

import rodbench
from rodbench import Rod, designable
from rodbench.errors import InputError
from rodbench.model.geometry import turning_to_xy, write_shape_csv
from rodbench.model.materials import read_materials, typical_materials
from rodbench.pipeline.designability import evaluate

DL = 0.01
ROD = Rod(1e7, 1e-3, 1000.0)
"""A rod of dl/L_gb = 0.199 on 1 cm edges."""
NATURAL = turning_to_xy(0.3 * np.sin(np.linspace(0.0, 3.0, 18)), theta0=0.4, dl=DL)
TARGET = rodbench.forward(NATURAL, dl_over_lgb=ROD.dl_over_lgb(DL)).xy
"""Equally spaced points: with the material, samples of the smooth curve to design for."""


def _hand_strain(result, radius: float) -> float:
    """``r |kappa - kappabar|`` from the nodes of the deformed and natural shapes, with
    ``kappa = 2 tan(phi / 2) / dl`` of each turning angle ``phi`` read off the edges."""

    dl = result.length / (result.n_nodes - 1)  # the smooth curve's length over N - 1

    def kappa(xy):
        angles = np.unwrap(np.arctan2(*np.diff(xy, axis=0).T[::-1]))
        return 2.0 * np.tan(np.diff(angles) / 2.0) / dl

    return float(np.max(radius * np.abs(kappa(result.deformed) - kappa(result.natural_xy))))


def test_max_strain_is_the_largest_bending_strain_of_the_loaded_rod():
    result = rodbench.design(TARGET, rod=ROD)
    assert result.reached and result.verdict == ""
    assert result.max_strain == pytest.approx(_hand_strain(result, ROD.radius), rel=1e-9)
    assert 1e-3 < result.max_strain < 0.1
    given = rodbench.design(TARGET, dl_over_lgb=result.dl_over_lgb, radius_over_dl=0.1)
    # r = 0.1 dl = 1 mm on the paper's discrete rod, whose design is first order off the made one
    assert given.max_strain == pytest.approx(result.max_strain, rel=0.1)
    assert rodbench.design(TARGET, dl_over_lgb=result.dl_over_lgb).max_strain is None
    assert result.to_dict()["max_strain"] == result.max_strain


def test_a_yield_strain_below_it_turns_a_reached_design_into_a_miss_with_its_reason():
    strain = rodbench.design(TARGET, rod=ROD).max_strain
    above = rodbench.design(TARGET, rod=Rod(1e7, 1e-3, 1000.0, yield_strain=1.01 * strain))
    assert above.reached and above.verdict == ""
    below = rodbench.design(TARGET, rod=Rod(1e7, 1e-3, 1000.0, yield_strain=0.5 * strain))
    assert not below.reached and below.max_deviation < 1e-4  # the shape is reached, the rod yields
    assert below.verdict.startswith(
        f"exceeds the elastic limit: strain {strain:.3g} > {0.5 * strain:.3g}")
    assert "only beyond the elastic limit" in below.verdict


def test_the_command_reports_max_strain_and_the_miss(run_cli, tmp_path):
    path = tmp_path / "target.csv"
    write_shape_csv(path, TARGET)
    status, out, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--youngs-modulus",
                               1e7, "--radius", 1e-3, "--density", 1000, "--yield-strain",
                               1e-3, "--json")
    summary = json.loads(out)
    assert status == 5 and summary["reached"] is False and summary["max_strain"] > 1e-3
    assert "exceeds the elastic limit: strain" in summary["verdict"]
    first = err.split("\n")[0]
    assert "exceeds the elastic limit" in first and len(summary["verdict"].split("\n")[0]) <= 200
    status, out, err = run_cli("forward", tmp_path / "n.csv", "-o", tmp_path / "d.csv",
                               "--youngs-modulus", 1e7, "--radius", 1e-3, "--density", 1000,
                               "--yield-strain", 1e-3)
    assert status == 0 and f"max strain {summary['max_strain']:.3g}" in out
    assert "the loaded rod exceeds the elastic limit" in err


def test_a_yield_strain_is_a_strain_of_the_rods_material(run_cli, tmp_path):
    for bad in (0.0, -0.01, 1.0, float("nan")):
        with pytest.raises(InputError, match="yield_strain"):
            Rod(1e7, 1e-3, 1000.0, yield_strain=bad)
    path = tmp_path / "target.csv"
    write_shape_csv(path, TARGET)
    status, _, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--dl-over-lgb", 0.1,
                             "--yield-strain", 0.01)
    assert status == 2 and "the yield strain is the rod's material's" in err
    assert rodbench.design(TARGET, rod={"youngs_modulus": 1e7, "radius": 1e-3,
                                        "density": 1000.0, "yield_strain": 0.5}).reached


def test_designable_treats_the_yield_strain_as_a_bound():
    free = designable(TARGET, radius=1e-3)
    limit = 0.005
    bound = designable(TARGET, radius=1e-3, yield_strain=limit)
    (_, high), (_, bounded) = free.dl_over_lgb_range, bound.dl_over_lgb_range
    assert bounded < 0.9 * high  # the range shrinks
    target, r_dl = TARGET / DL, 1e-3 / DL
    edge = evaluate(target - target[0], bounded, r_dl, yield_strain=limit)
    beyond = evaluate(target - target[0], bounded * 1.01, r_dl, yield_strain=limit)
    assert edge.designable and edge.max_strain <= limit
    assert beyond.stable and beyond.reached and beyond.clear and not beyond.strain_ok
    assert bound.to_dict()["yield_strain"] == limit
    # the smallest radius honours it: thicker, and within the strain there
    loose = designable(TARGET, youngs_modulus=1e7, density=1000.0).materials[0]
    tight = designable(TARGET, youngs_modulus=1e7, density=1000.0,
                       yield_strain=limit).materials[0]
    assert tight.designable and tight.radius > 1.05 * loose.radius
    assert tight.yield_strain == limit
    at = evaluate(target - target[0], tight.dl_over_lgb, tight.radius / DL)
    assert at.max_strain <= limit


def test_the_table_gives_six_materials_each_with_its_source():
    table = typical_materials()
    assert [m.name for m in table] == ["silicone", "TPU", "nylon", "spring steel", "nitinol",
                                       "carbon fibre"]
    for material in table:
        assert material.youngs_modulus > 0 and material.density > 0
        assert 0 < material.yield_strain < 1
        assert material.source.startswith("typical")
    assert files("rodbench").joinpath("data", "materials.csv").is_file()


def test_designable_asks_about_the_table_when_no_material_is_given():
    answer = designable(TARGET)
    table = typical_materials()
    assert [m.name for m in answer.materials] == [m.name for m in table]
    for got, row in zip(answer.materials, table, strict=True):
        assert got.yield_strain == row.yield_strain and got.source == row.source
    assert designable(TARGET, materials=[]).materials == []
    assert designable(TARGET, radius=1e-3).materials == []  # the user's own numbers, as before
    (own,) = designable(TARGET, materials=[("rubber", 1e6, 1100.0)]).materials
    assert own.name == "rubber" and own.yield_strain is None and own.source == ""
    (given,) = designable(TARGET, youngs_modulus=1e7, density=1000.0).materials
    assert given.name.startswith("the given material") and given.yield_strain is None


def test_a_materials_csv_may_give_the_yield_strain(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("name,E,rho,yield_strain\nrubber,1e6,1100,0.3\nsteel,2e11,7850,\n")
    rubber, steel = read_materials(path)
    assert rubber.yield_strain == 0.3 and steel.yield_strain is None
    path.write_text("name,E,rho,yield_strain\nrubber,1e6,1100,3\n")
    with pytest.raises(InputError, match="line 2: yield_strain is a strain, below 1"):
        read_materials(path)


def test_a_radius_profile_strains_each_node_at_its_own_radius():
    radii = list(np.linspace(1.2e-3, 0.6e-3, len(NATURAL)))
    scene = {"radius_profile": radii}
    target = rodbench.forward(NATURAL, rod=ROD, scene=scene).xy
    result = rodbench.design(target, rod=ROD, scene=scene)
    assert result.reached
    natural, loaded = result.natural_turning, result.deformed_turning
    by_hand = np.asarray(radii[1:-1]) * np.abs(2 * np.tan(loaded / 2) - 2 * np.tan(natural / 2))
    dl = result.length / (result.n_nodes - 1)  # the smooth curve's length over N - 1
    assert result.max_strain == pytest.approx(by_hand.max() / dl, rel=1e-9)


def test_the_thickness_design_takes_no_yield_strain(run_cli, tmp_path):
    path = tmp_path / "target.csv"
    write_shape_csv(path, TARGET)
    status, _, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--space", "thickness",
                             "--youngs-modulus", 1e7, "--density", 1000, "--yield-strain",
                             0.01)
    assert status == 2 and "drop --yield-strain" in err
