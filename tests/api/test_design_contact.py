"""``design`` and self-contact (rodbench/pipeline/contact.py, docs/physics.md, section 11)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rodbench import Rod, cli, design
from rodbench.benchmark.family import get_family
from rodbench.errors import InputError
from rodbench.model.contact import self_contact
from rodbench.model.geometry import turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static

DL = 0.01


@pytest.fixture(scope="module")
def coil():
    return get_family("self-contact").make("coil-61")


def test_the_family_holds_targets_whose_plain_design_loops():
    family = get_family("self-contact")
    assert {"fig7-00", "fig7-01", "fig7-03"} <= set(family.instances())
    for instance in family.instances():
        problem = family.make(instance)
        natural = turning_to_xy(problem.natural, problem.theta0)
        assert self_contact(natural, problem.tags["radius_over_dl"]).found
        assert problem.tags["natural_self_contact"] and problem.tags["reachable"]
        if instance.startswith("coil"):
            assert not self_contact(problem.target, 0.1).found


def test_an_assumed_radius_reports_the_contact_and_keeps_the_design(coil):
    result = design(coil.target, dl_over_lgb=coil.dl_over_lgb)
    assert result.reached and result.natural_self_contact and not result.deformed_self_contact
    assert "natural shape passes through itself" in result.verdict
    assert "assumed radius 0.1 dl" in result.verdict
    summary = result.to_dict()
    assert summary["natural_self_contact"] is True and summary["deformed_self_contact"] is False
    places = summary["self_contact"]["natural"]["places"]
    assert places and all(b - a > np.pi * 0.1 for a, b in places)


def test_a_known_radius_answers_a_design_clear_of_itself(coil):
    result = design(coil.target, dl_over_lgb=coil.dl_over_lgb, radius_over_dl=0.1)
    assert not result.natural_self_contact and not result.deformed_self_contact
    assert not self_contact(result.natural_xy, 0.1).found
    assert not self_contact(result.deformed, 0.1).found
    assert result.holds_margin and not result.reached
    assert "answered instead the closest design found free of self-contact" in result.verdict
    exact = design(coil.target, dl_over_lgb=coil.dl_over_lgb)
    assert result.error > exact.error  # clear of itself costs accuracy: the exact one loops


def test_a_target_that_passes_through_itself_is_said_to(capsys, tmp_path):
    problem = get_family("self-contact").make("fig7-03")
    path = tmp_path / "loop.csv"
    rod = Rod(1e9, 1e-3, 1000.0)
    ratio = rod.dl_over_lgb(DL)
    target = DL * solve_static(problem.natural, ratio, problem.theta0).xy
    write_shape_csv(path, target)
    status = cli.main(["design", str(path), "-o", str(tmp_path / "n.csv"), "--json",
                       "--youngs-modulus", "1e9", "--radius", "1e-3", "--density", "1000"])
    out, err = capsys.readouterr()
    assert status == 0
    summary = json.loads(out)
    assert summary["deformed_self_contact"] is True
    assert summary["self_contact"]["radius_source"] == "rod"
    assert "the target itself passes through itself" in err and "rod's radius 0.001" in err


def test_no_contact_leaves_the_verdict_as_it_was():
    natural = 0.3 * np.sin(np.linspace(0.0, 3.0, 18))
    rod = Rod(1e8, 1e-3, 1000.0)
    target = DL * solve_static(natural, rod.dl_over_lgb(DL), 0.4).xy
    result = design(target, rod=rod)
    assert result.reached and result.verdict == ""
    assert not result.natural_self_contact and not result.deformed_self_contact
    assert result.contact.radius.radius == 1e-3


def test_the_radius_is_given_once():
    with pytest.raises(InputError, match="give the radius once"):
        design(np.column_stack([np.arange(5.0), np.zeros(5)]) * DL,
               rod=Rod(1e9, 1e-3, 1000.0), radius_over_dl=0.1)


def test_no_false_alarm_on_the_designs_of_the_paper_curves():
    family = get_family("paper-special")
    for instance in family.instances():
        problem = family.make(instance)
        result = design(problem.target, dl_over_lgb=problem.dl_over_lgb)
        assert result.reached, instance
        assert not result.natural_self_contact and not result.deformed_self_contact, instance


def test_the_polish_brings_the_clear_design_closer(coil):
    from rodbench.inverse.contact_free import ContactFreeRod, line_search, polish

    rod = ContactFreeRod(coil.target, coil.dl_over_lgb, coil.theta0, 0.1, 0.01)
    start = line_search(rod, coil.natural, coil.target_turning)
    assert start is not None and start.clear
    polished = polish(rod, start)
    assert polished.clear and polished.error < 0.7 * start.error
    assert not self_contact(turning_to_xy(polished.natural, coil.theta0), 0.1).found
