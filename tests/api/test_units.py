"""Units and slenderness (rodbench/model/units.py): a shape in millimetres with an SI rod, a
radius not small beside the rod and a tip mass far heavier than the rod are one sentence and
exit 2 from ``design``, ``forward`` and ``designable``, before anything is solved."""

from __future__ import annotations

import numpy as np
import pytest

import rodbench
from rodbench.errors import InputError
from rodbench.model.geometry import turning_to_xy, write_shape_csv

SILICONE = ("--youngs-modulus", 1e6, "--radius", 0.002, "--density", 1100)
"""E = 1e6 Pa, r = 2 mm, rho = 1100 kg/m^3."""
HOOK_MM = turning_to_xy(np.linspace(0.0, 0.15, 39), theta0=0.2, dl=5.0)
"""41 points along a 200 mm hook, in millimetres."""


@pytest.fixture
def hook_mm(tmp_path):
    path = tmp_path / "hook_mm.csv"
    write_shape_csv(path, HOOK_MM)
    return path


@pytest.fixture
def hook_m(tmp_path):
    path = tmp_path / "hook_m.csv"
    write_shape_csv(path, HOOK_MM / 1000.0)
    return path


def _commands(path, tmp_path):
    out = ("-o", tmp_path / "out.csv")
    return {"design": ("design", path, *out), "forward": ("forward", path, *out),
            "designable": ("designable", path)}


@pytest.mark.parametrize("command", ["design", "forward", "designable"])
def test_a_shape_in_millimetres_asks_about_its_units_first(command, hook_mm, tmp_path,
                                                            run_cli):
    status, out, err = run_cli(*_commands(hook_mm, tmp_path)[command], *SILICONE)
    assert status == 2 and out == "" and "Traceback" not in err and err.count("\n") <= 1
    assert err.startswith(f"rodbench {command}: error: the shape is 200 long: are its units "
                          "metres?")
    assert "divided by 1000" in err


def test_the_same_hook_in_metres_is_solved(hook_m, tmp_path, run_cli):
    status, out, err = run_cli("forward", hook_m, "-o", tmp_path / "d.csv", *SILICONE)
    assert status == 0 and err == "" and "max strain" in out
    with pytest.raises(InputError, match="the shape is 200 long: are its units metres"):
        rodbench.forward(HOOK_MM, rod=rodbench.Rod(1e6, 0.002, 1100.0))


@pytest.mark.parametrize("command", ["design", "forward", "designable"])
def test_a_radius_not_small_beside_the_rod_is_refused(command, hook_m, tmp_path, run_cli):
    arguments = ("--radius", 2) if command == "designable" else (
        "--youngs-modulus", 1e6, "--radius", 2, "--density", 1100)
    status, out, err = run_cli(*_commands(hook_m, tmp_path)[command], *arguments)
    assert status == 2 and out == "" and err.count("\n") <= 1 and "Traceback" not in err
    assert ("the rod's radius 2 is not small beside the rod's length 0.2 (at most L/20 = 0.01"
            in err)


def test_the_slenderness_bound_is_a_twentieth_of_the_length():
    hook = HOOK_MM / 1000.0
    rodbench.forward(hook, rod=rodbench.Rod(1e9, 0.0099, 1100.0))
    with pytest.raises(InputError, match="not small beside the rod's length"):
        rodbench.forward(hook, rod=rodbench.Rod(1e9, 0.0101, 1100.0))
    with pytest.raises(InputError, match="radius_over_dl"):
        rodbench.designable(hook, radius_over_dl=2.1)  # 2.1 dl > 40 dl / 20


def test_a_tip_mass_far_above_the_rods_own_asks_about_its_units(hook_m, tmp_path, run_cli):
    # the rod's own mass: 1100 pi (0.002)^2 0.2 = 2.76e-3 kg
    status, out, err = run_cli("forward", hook_m, "-o", tmp_path / "d.csv", *SILICONE,
                               "--tip-mass", 5)
    assert status == 2 and out == "" and err.count("\n") <= 1
    assert ("the tip mass 5 kg is 1.81e+03 times the rod's own mass, more than the 100" in err
            and "are its units right (kg; a mass in grams is 1000 times too large)?" in err)
    status, _, _ = run_cli("forward", hook_m, "-o", tmp_path / "d.csv", *SILICONE,
                           "--tip-mass", 0.2)
    assert status == 0
    hook = HOOK_MM / 1000.0
    with pytest.raises(InputError, match=r"500 times the rod's own mass.*units right"):
        rodbench.forward(hook, dl_over_lgb=0.05, scene={"tip_mass": 500.0})
    with pytest.raises(InputError, match=r"a point mass 0\.5 kg"):
        rodbench.forward(hook, rod=rodbench.Rod(1e6, 0.002, 1100.0),
                         scene={"point_masses": [[20, 0.5]]})


def test_a_dl_over_lgb_that_makes_the_rod_a_chain_is_refused(hook_mm, tmp_path, run_cli):
    # 139 is the millimetre hook's dl/L_gb with the silicone rod: its solve divided by zero
    status, out, err = run_cli("design", hook_mm, "-o", tmp_path / "n.csv", "--dl-over-lgb",
                               139)
    assert status == 2 and out == "" and "Traceback" not in err
    assert "dl_over_lgb = 139 makes the rod 5.56e+03 gravito-bending lengths long" in err
    assert rodbench.forward(HOOK_MM, dl_over_lgb=2.5).ok  # 100 gravito-bending lengths
