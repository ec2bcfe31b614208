"""The experiment file and ``rodbench reference``: a tiny experiment run, resumed, reported."""

from __future__ import annotations

import json
from collections import Counter

import pytest
from runner_helpers import make_problems

from rodbench import cli
from rodbench.errors import InputError
from rodbench.runner.experiment import load_experiment

pytestmark = pytest.mark.usefixtures("registered_test_solvers")

TINY = """
[experiment]
seeds = 3
deterministic_seeds = 1
report = "report"

[solvers]
fast = ["test-exact", "test-search"]
search = ["test-search"]

[runs]
main = { folder = "main", suite = "tiny", solvers = "fast", budget_work = 50, time_limit = 5 }
evals = { folder = "main", suite = "tiny", solvers = "search", budget_evals = 40, time_limit = 4 }
"""


@pytest.fixture
def tiny(tmp_path, monkeypatch):
    from rodbench.runner import suite_run

    monkeypatch.setattr(suite_run, "load_suite", lambda name: make_problems(2))
    path = tmp_path / "experiment.toml"
    path.write_text(TINY)
    return path


def _rows(folder):
    return [json.loads(line) for line in (folder / "results.jsonl").read_text().splitlines()]


def test_the_experiment_runs_resumes_and_rebuilds_its_report(tiny, capsys):
    assert cli.main(["reference", str(tiny), "--quiet", "--workers", "2"]) == 0
    out = capsys.readouterr().out
    rows = _rows(tiny.parent / "main")
    # deterministic solver: one seed; randomised: three, under each of the two budgets
    counts = Counter((r["solver"], r["budget_evals"] is None) for r in rows)
    assert counts == {("test-exact", True): 2, ("test-search", True): 6,
                      ("test-search", False): 6}
    assert {r["repeat"] for r in rows if r["solver"] == "test-exact"} == {0}
    assert (tiny.parent / "report" / "index.html").is_file()
    assert "main: ran 6 of 6 tasks" in out and "report:" in out
    assert cli.main(["reference", str(tiny), "--quiet"]) == 0
    again = capsys.readouterr().out
    assert "main: ran 0 of 6 tasks" in again and "evals: ran 0 of 6 tasks" in again
    assert len(_rows(tiny.parent / "main")) == len(rows)


def test_the_committed_experiment_reads_and_names_every_reference_folder():
    from pathlib import Path

    experiment = load_experiment(Path(__file__).parents[2] / "reports" / "experiment.toml")
    assert [f.name for f in experiment.folders] == [
        "reference", "reference-infeasible", "reference-noisy", "reference-scenes",
        "reference-make"]
    assert experiment.seeds == 3 and experiment.deterministic_seeds == 1
    assert all(run.budget_work or run.budget_evals for run in experiment.runs)


@pytest.mark.parametrize("text, words", [
    ("[runs]\n", "declares no run"),
    ("[runs]\na = { suite = 's', solvers = ['test-exact'], time_limit = 1 }\n", "no budget"),
    ("[runs]\na = { suite = 's', solvers = 'x', time_limit = 1, budget_work = 5 }\n",
     "no solver list named 'x'"),
    ("[runs]\na = { suite = 's', solvers = ['test-exact'], time_limit = 1, budget_work = 5, "
     "seed = 2 }\n", "unknown key(s) seed"),
    ("[experiment]\nseeds = 0\n[runs]\na = { suite = 's', solvers = ['test-exact'], "
     "time_limit = 1, budget_work = 5 }\n", "seeds must be a whole number"),
    ("[runs\n", "is not a TOML file"),
])
def test_a_bad_experiment_file_is_one_sentence(tmp_path, text, words, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError, match=words.replace("(", r"\(").replace(")", r"\)")):
        load_experiment(path)
    assert cli.main(["reference", str(path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
