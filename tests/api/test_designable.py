"""``rodbench designable`` (rodbench/pipeline/designability.py, docs/physics.md, section 11)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rodbench import cli, designable
from rodbench.benchmark.family import get_family
from rodbench.errors import InputError
from rodbench.model.geometry import turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.model.parameters import dl_over_lgb_from_physical
from rodbench.paper.curves import curve_target
from rodbench.paper.rods import PAPER_DENSITY, PAPER_DL, PAPER_RADIUS
from rodbench.pipeline.designability import evaluate

BOUNDS = (0.01, 0.5)
TOLERANCE = 1e-3
BRUTE_FORCE = 241
"""dl/L_gb points of the brute-force scan over BOUNDS (1.6% apart)."""


def _targets() -> dict[str, np.ndarray]:
    """Five targets in units of dl: three forward-solved random rods, the parabola and a coil
    whose design comes to pass through itself."""
    rng = np.random.default_rng(7)
    targets = {}
    for n in (15, 24, 33):
        natural = np.interp(np.linspace(0, 1, n - 2), np.linspace(0, 1, 5), rng.uniform(-.4, .4, 5))
        targets[f"random-{n}"] = solve_static(natural, 0.05, rng.uniform(-1, 1)).xy
    targets["parabola"] = curve_target("parabola")[0]
    targets["coil"] = get_family("self-contact").make("coil-61").target
    return targets


TARGETS = _targets()


@pytest.mark.parametrize("name", list(TARGETS))
def test_the_bisection_agrees_with_a_brute_force_scan(name):
    target = TARGETS[name]
    answer = designable(target, bounds=BOUNDS, tolerance=TOLERANCE)
    grid = np.geomspace(*BOUNDS, BRUTE_FORCE)
    flags = np.array([evaluate(target, x, 0.1).designable for x in grid])
    inside = np.zeros_like(flags)
    for low, high in answer.intervals:
        inside |= (grid >= low * (1 - TOLERANCE)) & (grid <= high * (1 + TOLERANCE))
    assert np.array_equal(flags, inside), name
    for low, high in answer.intervals:  # each end is a change within the tolerance
        assert evaluate(target, high, 0.1).designable
        if high < BOUNDS[1]:
            assert not evaluate(target, high * (1 + TOLERANCE), 0.1).designable
        if low > BOUNDS[0]:
            assert not evaluate(target, low / (1 + TOLERANCE), 0.1).designable


def test_the_coil_stops_being_designable_where_its_design_touches_itself():
    target = TARGETS["coil"]
    ((_, high),) = designable(target, bounds=BOUNDS).intervals
    beyond = evaluate(target, high * 1.01, 0.1)
    assert beyond.stable and beyond.reached and beyond.holds_margin and not beyond.clear
    thin = designable(target, bounds=BOUNDS, radius_over_dl=0.01).dl_over_lgb_range
    assert thin[1] > high  # a thinner rod loops further before it touches


def test_the_tendril_sweep_is_designable_exactly_where_the_loaded_rod_reaches_it():
    family = get_family("tendril-sweep")
    problems = [family.make(i) for i in family.instances()]
    target = problems[0].target
    answer = designable(target * PAPER_DL * problems[0].tags["scale"], radius=PAPER_RADIUS)
    low, high = answer.dl_over_lgb_range
    for problem in problems:
        inside = low <= problem.dl_over_lgb <= high
        assert inside is problem.tags.get("reachable", False), problem.name
        assert inside is (problem.feasible and problem.tags.get("reachable", False))


def test_material_answers_are_consistent():
    target, scale = curve_target("tendril")
    metres = target * PAPER_DL * scale
    dl = PAPER_DL * scale
    answer = designable(metres, radius=PAPER_RADIUS, density=PAPER_DENSITY)
    (given,) = answer.materials
    assert given.smallest == "youngs_modulus" and given.designable
    ratio = dl_over_lgb_from_physical(given.youngs_modulus, PAPER_RADIUS, PAPER_DENSITY, dl)
    assert ratio == pytest.approx(answer.dl_over_lgb_range[1], rel=1e-12)
    metal = designable(metres, youngs_modulus=2e11, density=7850.0).materials[0]
    assert metal.smallest == "radius" and metal.designable
    assert metal.dl_over_lgb <= answer.dl_over_lgb_range[1] * (1 + 1e-2)
    thinner = evaluate(target, dl_over_lgb_from_physical(2e11, metal.radius * 0.99, 7850.0, dl),
                       metal.radius * 0.99 / dl)
    assert not thinner.designable


def test_the_command_prints_the_range_and_each_material(tmp_path, capsys):
    target, scale = curve_target("parabola")
    path = tmp_path / "parabola.csv"
    write_shape_csv(path, target * PAPER_DL * scale)
    materials = tmp_path / "materials.csv"
    materials.write_text("name,youngs_modulus,density\nrubber,1e6,1100\nnylon,2.7e9,1150\n")
    plot = tmp_path / "designable.png"
    status = cli.main(["designable", str(path), "--materials", str(materials), "--json",
                       "--plot", str(plot)])
    out, _ = capsys.readouterr()
    assert status == 0 and plot.stat().st_size > 0
    summary = json.loads(out)
    low, high = summary["dl_over_lgb_range"]
    assert low == pytest.approx(1e-3) and 0.1 < high < 0.3
    by_name = {m["name"]: m for m in summary["materials"]}
    assert by_name["nylon"]["designable"] and by_name["nylon"]["radius"] > 0
    rubber = by_name["rubber"]  # 2700 times softer: thicker, where it can be made at all
    assert not rubber["designable"] or rubber["radius"] > by_name["nylon"]["radius"]


def test_bad_input_is_one_sentence(tmp_path, capsys):
    path = tmp_path / "t.csv"
    write_shape_csv(path, turning_to_xy(np.full(8, 0.1)))
    assert cli.main(["designable", str(path), "--youngs-modulus", "1e9"]) == 2
    assert "density" in capsys.readouterr().err
    with pytest.raises(InputError, match="header"):
        designable(turning_to_xy(np.full(8, 0.1)), materials=path)
