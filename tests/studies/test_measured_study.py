"""``bench measured`` (:mod:`rodbench.studies.measured`) and the measured fit it measures."""

from __future__ import annotations

import json

from rodbench import cli
from rodbench.studies.measured import design_ratio


def test_tendril_at_the_lowest_noise_is_designed_within_half_the_noise():
    """The tendril's worst draw at 1e-4 L under second differences and GCV stopped one decade
    past a minimum (0.56x); the fourth-difference penalty and the patient GCV give 0.48x."""
    record = design_ratio("tendril", "1e-4", 0, "fitted")
    assert record["ratio"] is not None and record["ratio"] < 0.5
    assert 0.5 < record["noise"] / record["noise_level"] < 2.0  # GCV's estimate of the noise


def test_bench_measured_writes_its_table_and_records(tmp_path, capsys):
    assert cli.main(["bench", "measured", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "tendril, clamp fitted" in out and "| 1e-3 |" in out.replace("  ", "")
    data = json.loads((tmp_path / "measured.json").read_text())
    assert {r["clamp"] for r in data["results"]} == {"fitted", "stated"}
    assert all(0.0 < r["ratio"] < 1.0 for r in data["results"])
    assert data["machine"]["cpu_model"]
    assert (tmp_path / "measured.md").read_text().startswith("# rodbench measured")
