"""What ``forward`` and ``design`` say of a loading that folds or buckles, in every scene."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import rodbench
from rodbench import Scene
from rodbench.cli import main
from rodbench.inverse.held import held_family
from rodbench.model.held import held_stability
from rodbench.model.parameters import gravity_weight

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "model"))
from test_branch_continuation import FOLD_LOAD, FOLD_NATURAL, FOLD_RATIO

N = 101
RATIO = 0.01


def straight(n: int = N) -> np.ndarray:
    return np.column_stack([np.linspace(0.0, 1.0, n), np.zeros(n)])


def push_fraction(push: float) -> float:
    """The tip force, as a fraction of the rod's own weight, of ``P L^2 / EI = push``."""
    return push / (N - 1) ** 2 / (gravity_weight(RATIO) * (N - 1))


def arch(chord: float, n: int = 41) -> np.ndarray:
    """A circular arch of unit length from (0, 0) to (chord, 0)."""
    half = brentq(lambda a: math.sin(a) / a - chord, 1e-6, math.pi - 1e-6)
    radius = 0.5 / half
    s = np.linspace(-half, half, n)
    return np.column_stack([radius * (np.sin(s) + math.sin(half)),
                            radius * (np.cos(s) - math.cos(half))])


def test_forward_says_where_a_clamped_free_loading_folds():
    natural = rodbench.turning_to_xy(FOLD_NATURAL, dl=0.01)
    result = rodbench.forward(natural, dl_over_lgb=FOLD_RATIO, check=False)
    summary = result.to_dict()
    assert summary["fold"] is True and summary["buckling_load"] is None
    assert summary["fold_load"] == pytest.approx(FOLD_LOAD, abs=1e-5)
    assert f"the loading folds at lam = {result.equilibrium.fold_load:.4g}" in result.message
    assert "snaps through" in result.message


def test_forward_says_where_a_pushed_column_buckles_and_that_it_does_not_fold():
    scene = Scene(point_forces=[(-1, -push_fraction(3.0), 0.0)], gravity_scale=0.0)
    result = rodbench.forward(straight(), dl_over_lgb=RATIO, scene=scene)
    summary = result.to_dict()
    assert result.ok and summary["fold"] is False and summary["fold_load"] is None
    assert summary["buckling_load"] == pytest.approx(0.8307, abs=1e-4)
    assert "buckled at lam = 0.8307 of the load" in result.message
    assert "the continuum predicts lam = 0.8225" in result.message
    plain = rodbench.forward(straight(), dl_over_lgb=RATIO)
    assert plain.message == "" and plain.to_dict()["fold"] is False


def test_forward_cli_prints_the_buckling_and_its_json_carries_it(tmp_path, capsys):
    natural = tmp_path / "n.csv"
    rodbench.write_shape_csv(natural, straight())
    scene = tmp_path / "push.toml"
    scene.write_text(f"point_forces = [[-1, {-push_fraction(3.0)!r}, 0.0]]\n"
                     "gravity_scale = 0.0\n")
    out = tmp_path / "d.csv"
    args = ["forward", str(natural), "-o", str(out), "--dl-over-lgb", "0.01", "--scene",
            str(scene)]
    assert main(args) == 0
    assert "note: buckled at lam = 0.8307" in capsys.readouterr().out
    assert main([*args, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["fold"] is False and summary["buckling_load"] == pytest.approx(0.8307,
                                                                                  abs=1e-4)


def test_a_held_rod_says_the_path_it_took_not_a_residual():
    bowed = rodbench.turning_to_xy(np.full(39, -0.01), dl=1.0 / 40)
    result = rodbench.forward(bowed, dl_over_lgb=0.05, scene={"far_end": [0.3, -0.3, 1.0]},
                              check=False)
    assert not result.ok and result.equilibrium.info["fold_stage"] == "support"
    assert "nan" not in result.message and "residual" not in result.message
    assert "stopped short of its support" in result.message
    assert "folds 0.742 of the way as the far end is brought to its support" in result.message
    with pytest.raises(rodbench.SolveError, match=r"folds 0\.742 of the way"):
        rodbench.forward(bowed, dl_over_lgb=0.05, scene={"far_end": [0.3, -0.3, 1.0]})


@pytest.mark.parametrize(("far_end", "ratio", "fold"), [([0.5, 0.0], 0.2, 0.495),
                                                       ("clamped", 0.4, 0.1147)])
def test_a_held_design_says_what_was_tried_and_where_its_loading_folds(far_end, ratio, fold):
    chord = 0.5 if far_end != "clamped" else 0.8
    target = arch(chord)
    if far_end == "clamped":
        last = target[-1] - target[-2]
        far_end = [chord, 0.0, math.atan2(last[1], last[0])]
    result = rodbench.design(target, dl_over_lgb=ratio, scene={"far_end": far_end})
    held = result.held
    assert not result.reached and held["stable_members"] is True
    assert "no rod can hold" not in result.verdict
    assert (f"tried {held['members_tried']} members ({held['members_stable']} stable at the "
            "target, 0 of them reached); the family has stable members") in result.verdict
    assert held["members_stable"] > 0
    if far_end == [0.5, 0.0]:  # a stable member, checked on its own
        theta = np.arctan2(*np.diff(target, axis=0).T[::-1])
        scene = Scene(support="clamped-pinned", far_end=tuple(far_end))
        family = held_family(np.diff(theta), theta[0], ratio, scene)
        member = np.array([0.1845087, -0.05663528])
        assert held_stability(family.theta, family.natural(member), member, ratio, scene)[0]
    loaded = rodbench.forward(result.natural_xy, dl_over_lgb=ratio, scene={"far_end": far_end},
                              check=False).equilibrium
    assert loaded.fold and loaded.fold_load == pytest.approx(fold, abs=2e-3)
    assert (f"the loading folds at lam = {loaded.fold_load:.4g} of the load, the far end at "
            "its support") in result.verdict


def test_a_held_target_no_member_holds_is_said_so():
    target = arch(0.5)
    result = rodbench.design(target, dl_over_lgb=0.4, scene={"far_end": [0.5, 0.0]})
    assert result.held["stable_members"] is False
    assert ("no rod can hold it as a stable equilibrium: the family's stability test finds no "
            "member") in result.verdict
    theta = np.arctan2(*np.diff(target, axis=0).T[::-1])
    scene = Scene(support="clamped-pinned", far_end=(0.5, 0.0))
    family = held_family(np.diff(theta), theta[0], 0.4, scene)
    for scale in (0.1, 1.0, 10.0, 100.0):  # no member on a wide grid is stable
        for rx in np.linspace(-scale, scale, 9):
            for ry in np.linspace(-scale, scale, 9):
                member = np.array([rx, ry])
                assert not held_stability(family.theta, family.natural(member), member, 0.4,
                                          scene)[0]
