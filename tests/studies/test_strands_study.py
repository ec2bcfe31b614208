"""``bench strands``: the quick run designs its strands, every one exact, and writes its report."""

from __future__ import annotations

import json

from rodbench.studies.strands import QUICK_STRANDS, run_strands
from rodbench.studies.table import STUDIES


def test_the_quick_strands_study_designs_every_strand_exactly(tmp_path):
    data = run_strands(quick=True, out=str(tmp_path))
    assert data["strands"] == QUICK_STRANDS and data["exact"] == QUICK_STRANDS
    assert data["per_strand_s"] > 0.0 and data["serial_per_strand_s"] > 0.0
    stored = json.loads((tmp_path / "strands.json").read_text())
    assert stored["exact"] == QUICK_STRANDS
    assert "| strands |" in (tmp_path / "strands.md").read_text()
    assert "strands" in [study.name for study in STUDIES]
