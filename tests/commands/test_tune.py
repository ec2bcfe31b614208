"""``rodbench tune``: a real Optuna study on the training suite, its preset, and its use."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

from rodbench import cli
from rodbench.benchmark.solver import registry
from rodbench.benchmark.suites import TEST_SUITES, suite
from rodbench.model.geometry import write_shape_csv
from rodbench.model.inextensible import solve_static


def test_the_training_suite_shares_no_instance_with_the_test_suites():
    train = suite("train")
    assert train
    for name in TEST_SUITES:
        for problem in suite(name):
            for other in train:
                assert (problem.family, problem.instance, problem.seed) != (
                    other.family, other.instance, other.seed)
                assert not (problem.target.shape == other.target.shape
                            and np.allclose(problem.target, other.target))


def test_tune_writes_a_preset_that_run_and_design_load_and_use(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("RODBENCH_PRESETS", raising=False)
    assert cli.main(["tune", "ga", "--trials", "3", "--budget-evals", "120", "--seed", "0"]) == 0
    assert "presets/ga.tuned.json" in capsys.readouterr().out
    preset = json.loads((tmp_path / "presets" / "ga.tuned.json").read_text())
    defaults = registry["ga"].parameters
    assert set(preset["params"]) == set(registry["ga"].search_space)
    assert preset["params"] != {k: defaults[k] for k in preset["params"]}
    tuning = preset["tuning"]
    assert tuning["suite"] == "train" and tuning["trials"] == 3
    assert tuning["score"] <= tuning["default_score"]

    out = tmp_path / "run"
    argv = ["run", "--suite", "smoke", "--solvers", "ga,ga:tuned", "--seeds", "1",
            "--budget-evals", "60", "--out", str(out), "--quiet", "--workers", "1"]
    assert cli.main(argv) == 0
    assert capsys.readouterr().out.startswith("run: suite smoke, solvers ga,ga:tuned, 1 seeds")
    rows = pd.read_json(out / "results.jsonl", lines=True)
    tuned = rows[rows["solver"] == "ga:tuned"]
    assert len(tuned) == len(rows) / 2 and (tuned["status"] != "error").all()
    params = json.loads(tuned["solver_params"].iloc[0])
    assert params == {**defaults, **preset["params"]}
    assert json.loads(tuned["preset"].iloc[0])["tuning"] == tuning
    assert rows[rows["solver"] == "ga"]["preset"].isna().all()

    target = tmp_path / "target.csv"
    write_shape_csv(target, solve_static(0.2 * np.sin(np.linspace(0, 3, 8)), 0.2).xy)
    status = cli.main(["design", str(target), "-o", str(tmp_path / "natural.csv"),
                       "--dl-over-lgb", "0.2", "--solver", "ga:tuned", "--budget-evals", "100",
                       "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert summary["solver"] == "ga:tuned" and status == (0 if summary["reached"] else 5)


def test_a_missing_preset_is_one_sentence(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("RODBENCH_PRESETS", raising=False)
    assert cli.main(["run", "--solvers", "ga:nope", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "there is no preset 'nope' of ga" in err and "Traceback" not in err
