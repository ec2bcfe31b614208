"""The benchmark keeps the paper's discrete rod: the committed reference rows score the same.

The physical rod (docs/physics.md, section 13) changes what `design` and `forward` answer for a
material, never the benchmark: problems are made as before and a stored design scores what it
scored when its row was written. A sample of committed rows of every family of the reference
run is rebuilt and scored again.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from shared_inputs import ROOT

from rodbench.benchmark.suites import make_problem

RUN = ROOT / "reports" / "reference"


def _rows() -> list[dict]:
    rows = [json.loads(line) for line in (RUN / "results.jsonl").read_text().splitlines()]
    solved = [row for row in rows if row["status"] == "done" and row["natural"]]
    by_family: dict[str, list[dict]] = {}
    for row in solved:
        by_family.setdefault(row["family"], []).append(row)
    return [row for family in sorted(by_family)
            for row in by_family[family][:: max(1, len(by_family[family]) // 3)][:3]]


ROWS = _rows()


def test_the_sample_covers_the_reference_families():
    assert len({row["family"] for row in ROWS}) >= 5 and len(ROWS) >= 15


@pytest.mark.parametrize("row", ROWS, ids=lambda row: f"{row['problem']}:{row['solver']}")
def test_a_committed_row_scores_what_it_scored(row):
    problems = {json.loads(line)["problem"]: json.loads(line)
                for line in (RUN / "problems.jsonl").read_text().splitlines()}
    problem = make_problem(row["family"], row["instance"], row["problem_seed"])
    stored = problems[row["problem"]]
    assert problem.dl_over_lgb == stored["dl_over_lgb"]
    np.testing.assert_allclose(problem.target, np.asarray(stored["target"]), rtol=0, atol=1e-9)
    score = problem.score(np.asarray(json.loads(row["natural"]), dtype=float))
    # below 1e-12 an error is round-off, which code versions and machines change
    assert score.error == pytest.approx(row["error"], rel=1e-6, abs=1e-12)
    assert score.max_deviation == pytest.approx(row["max_deviation"], rel=1e-6, abs=1e-12)
