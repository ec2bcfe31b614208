"""``bench designable`` (:mod:`rodbench.studies.designable`): the range's upper end against a
brute-force scan."""

from __future__ import annotations

import json

from rodbench import cli
from rodbench.studies.designable import boundary, targets


def test_the_upper_end_lies_within_one_scan_step_below_the_brute_force_boundary():
    record = boundary(targets()["parabola"], 121)
    assert record["brute"] is not None and record["high"] < record["brute"]
    assert 1.0 - record["step"] <= record["ratio"] < 1.0
    assert record["high"] < record["stability"]  # the loaded rod misses before it is unstable


def test_bench_designable_writes_its_table_and_records(tmp_path, capsys):
    assert cli.main(["bench", "designable", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "brute-force boundary" in out and "parabola" in out
    data = json.loads((tmp_path / "designable.json").read_text())
    assert set(data["results"]) == {"random-15", "parabola"}
    assert data["machine"]["cpu_model"]
    assert (tmp_path / "designable.md").read_text().startswith("# rodbench designable")
