"""``bench bottom-up``: the paper's sweep reaches the paper's accuracy, and the report says when."""

from __future__ import annotations

import json

import pytest

import rodbench
from rodbench.studies.bottom_up import PAPER_ACCURACY, QUICK_TARGETS, run_bottom_up


def test_quick_run_reports_the_sweep_reaching_the_papers_accuracy(tmp_path):
    data = run_bottom_up(quick=True, out=str(tmp_path))
    report = json.loads((tmp_path / "bottom-up.json").read_text())
    assert report["benchmark"] == "bottom-up" and report["baseline"] is None
    (name,) = QUICK_TARGETS
    row = report["current"]["targets"][name]
    assert row["reached"] == 1 and row["error"] <= PAPER_ACCURACY
    assert 0.0 < row["wall_to_accuracy_s"] <= row["wall_s"] and row["cpu_s"] > 0.0
    assert row["n_evals"] > row["n_nodes"]  # one grid search per angle, many solves each
    assert name in data["markdown"] and "(--quick: not for numbers)" in data["markdown"]


def test_a_baseline_without_its_environment_is_refused(tmp_path):
    with pytest.raises(rodbench.InputError, match="no environment"):
        run_bottom_up(quick=True, baseline=str(tmp_path))
