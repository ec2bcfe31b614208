"""Shapes as people have them: a CSV written by ``numpy.savetxt`` (no header, comma- or
whitespace-separated), and a target given from the free end to the clamp, which the verdict
says may be reversed."""

from __future__ import annotations

import numpy as np
import pytest

import rodbench
from rodbench.cli import main
from rodbench.pipeline.closed_form import REVERSED_HINT

SAGGED = rodbench.forward(rodbench.turning_to_xy(np.zeros(39), dl=0.025), dl_over_lgb=0.1).xy
"""A straight rod sagged under its own weight at ``L = 4 L_gb``: given from the tip, the rod
would stand up from its tip as a column four times as long as the weight lets it (no rod holds
it)."""


@pytest.mark.parametrize("delimiter", [",", " "])
def test_design_reads_a_header_less_csv_as_numpy_savetxt_writes_it(tmp_path, capsys, delimiter):
    np.savetxt(tmp_path / "t.csv", SAGGED, delimiter=delimiter)
    assert main(["design", str(tmp_path / "t.csv"), "-o", str(tmp_path / "n.csv"),
                 "--dl-over-lgb", "0.1"]) == 0
    assert capsys.readouterr().err == ""
    natural = rodbench.read_shape_csv(tmp_path / "n.csv")
    assert np.abs(natural - rodbench.turning_to_xy(np.zeros(39), dl=0.025)).max() < 1e-9


def test_a_target_that_reaches_only_reversed_gets_the_hint():
    given = rodbench.design(SAGGED[::-1], dl_over_lgb=0.1, budget_evals=20)
    assert not given.reached and not given.stable_target
    assert given.verdict.endswith(REVERSED_HINT)
    forwards = rodbench.design(SAGGED, dl_over_lgb=0.1)
    assert forwards.reached and forwards.verdict == ""


def test_a_target_missed_either_way_gets_no_hint():
    # an arch, half a circle up and over: stable, but the loaded rod falls off it either way
    arch = rodbench.turning_to_xy(np.full(39, -np.pi / 40), np.pi / 2 - np.pi / 80, dl=0.025)
    for points in (arch, arch[::-1]):
        result = rodbench.design(points, dl_over_lgb=0.1, budget_evals=20)
        assert not result.reached and result.verdict and REVERSED_HINT not in result.verdict
