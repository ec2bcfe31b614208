"""Run folders from Python: ``load_results`` round-trips the schema, and a report merges run
folders of the same suite version (and refuses different versions in one sentence)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from runner_helpers import make_problems

import rodbench
from rodbench import InputError, cli
from rodbench.runner import make_tasks, run_tasks
from rodbench.runner.store import COLUMNS, SCHEMA, load_rows, to_frame

DTYPES = {"str": "str", "json": "str", "int": "Int64", "float": "float64", "bool": "boolean"}


pytestmark = pytest.mark.usefixtures("registered_test_solvers")


def _run(directory: Path, solver: str, suite: str, problem: int) -> Path:
    """One problem of family test-a (problems 0 and 2), two seeds."""
    tasks = make_tasks(make_problems(3)[problem:problem + 1], [solver], suite=suite, seeds=2)
    run_tasks(tasks, directory, workers=1, quiet=True)
    return directory


@pytest.fixture(scope="module")
def folders(tmp_path_factory) -> tuple[Path, Path]:
    base = tmp_path_factory.mktemp("runs")
    return (_run(base / "a", "test-exact", "smoke@v1", 0),
            _run(base / "b", "test-search", "smoke@v1", 2))


def test_load_results_round_trips_the_schema(folders):
    a, _ = folders
    frame = rodbench.load_results(a)
    assert list(frame.columns) == list(COLUMNS)
    for column in SCHEMA:
        assert str(frame[column.name].dtype) == DTYPES[column.kind], column.name
    pd.testing.assert_frame_equal(frame, pd.read_parquet(a / "results.parquet"))
    pd.testing.assert_frame_equal(frame, to_frame(frame.to_dict("records")))
    rows = load_rows(a)
    assert frame["task_key"].tolist() == [row["task_key"] for row in rows]
    decoded = rodbench.load_results(a, decode_json=True)
    json_columns = [c.name for c in SCHEMA if c.kind == "json"]
    assert {"solver_params", "trace", "natural", "versions"} <= set(json_columns)
    for name in json_columns:
        assert decoded[name].tolist() == [
            None if row[name] is None else json.loads(row[name]) for row in rows
        ], name
    assert decoded.drop(columns=json_columns).equals(frame.drop(columns=json_columns))


def test_a_merged_report_lists_both_runs(folders, tmp_path, capsys):
    a, b = folders
    merged = rodbench.load_results([a, b])
    assert len(merged) == len(rodbench.load_results(a)) + len(rodbench.load_results(b))
    run_ids = sorted(merged["run_id"].unique())
    assert len(run_ids) == 2
    out = tmp_path / "merged"
    assert cli.main(["report", str(a), str(b), "-o", str(out)]) == 0
    assert str(out / "index.html") in capsys.readouterr().out
    markdown = (out / "report.md").read_text()
    assert all(run_id in markdown for run_id in run_ids)
    assert f"Run folders {a}, {b}: {len(merged)} tasks" in markdown
    table = pd.read_csv(out / "tables" / "summary-smoke-v1-all.csv")
    assert set(table["Solver"]) == {"test-exact", "test-search"}


def test_folders_of_different_suite_versions_are_refused(folders, tmp_path, capsys):
    a, _ = folders
    other = _run(tmp_path / "c", "test-exact", "smoke@v2", 0)
    with pytest.raises(InputError) as exc:
        rodbench.write_report([a, other], tmp_path / "out")
    sentence = str(exc.value)
    assert sentence == (f"the run folders ran suite smoke at different versions (v1 in {a}, "
                        f"v2 in {other}); merge only results of the same suite version")
    assert cli.main(["report", str(a), str(other), "-o", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == f"rodbench report: error: {sentence}\n"
    assert not (tmp_path / "out").exists()


def test_merging_needs_distinct_folders_and_an_output(folders, tmp_path):
    a, b = folders
    with pytest.raises(InputError, match="is given twice"):
        rodbench.load_results([a, a])
    with pytest.raises(InputError, match="needs an output folder"):
        rodbench.write_report([a, b])
    with pytest.raises(InputError, match="holds no results"):
        rodbench.load_results([a, tmp_path])
