"""``ng:NAME``: Nevergrad's optimisers as rodbench solvers, from Python, the runner and the
command line; what ``ng:`` says where Nevergrad is missing; a failure inside the library is a
failed task."""

from __future__ import annotations

import importlib.util
import json

import numpy as np
import pandas as pd
import pytest
from shared_inputs import tiny_problem

import rodbench
from rodbench import cli
from rodbench.benchmark.objective import PENALTY, Objective
from rodbench.benchmark.presets import split_label
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver, solver_registry
from rodbench.errors import InputError
from rodbench.runner import make_tasks, run_tasks
from rodbench.runner.tasks import resolve_params

LIBRARY_FAILURE = "TypeError: only 0-dimensional arrays can be converted to Python scalars"
"""What Nevergrad 1.0.12's metamodel raises on NumPy 2.4 (NGOpt picks it on small problems)."""


def three_node_problem() -> Problem:
    """One natural turning angle: NGOpt picks its metamodel, which fails inside Nevergrad."""
    natural = np.array([0.4])
    eq = rodbench.solve_static(natural, 0.2, 0.0)
    return Problem("nevergrad", "one-angle", 0, eq.xy, 0.2, natural=natural, feasible=True)


def test_namespace_labels_and_presets_coexist():
    assert split_label("ng:NGOpt") == ("ng:NGOpt", None)
    assert split_label("ng:NGOpt:tuned") == ("ng:NGOpt", "tuned")
    assert split_label("ga:tuned") == ("ga", "tuned")
    assert split_label("ga") == ("ga", None)
    with pytest.raises(InputError, match="SOLVER:PRESET"):
        split_label("ng:NGOpt:")


def test_list_solvers_says_how_to_see_the_names(capsys):
    assert cli.main(["list", "solvers"]) == 0
    out = capsys.readouterr().out
    assert "ng:NAME" in out
    assert "sorted(nevergrad.optimizers.registry)" in out


def test_without_nevergrad_ng_says_what_to_install(monkeypatch):
    from rodbench.solvers.ng import INSTALL

    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "nevergrad" else find_spec(name, *a))
    solver_registry.reload()
    try:
        with pytest.raises(InputError) as from_runner:
            resolve_params("ng:NGOpt")
        with pytest.raises(InputError) as from_design:
            rodbench.design(tiny_problem().target, dl_over_lgb=0.3, solver="ng:NGOpt")
        assert str(from_runner.value) == str(from_design.value) == INSTALL
        assert 'pip install -e ".[nevergrad]"' in INSTALL and INSTALL.count(". ") == 0
    finally:
        monkeypatch.undo()
        solver_registry.reload()


def test_an_unknown_optimiser_is_refused_by_name():
    pytest.importorskip("nevergrad")
    with pytest.raises(InputError, match="no optimiser named 'NoSuchOptimiser'"):
        resolve_params("ng:NoSuchOptimiser")


def test_ngopt_spends_its_budget_and_answers_the_best_it_evaluated(monkeypatch):
    nevergrad = pytest.importorskip("nevergrad")
    problem = tiny_problem(33)
    values: list[float] = []
    batch = Objective.batch

    def spy(objective: Objective, naturals: np.ndarray) -> np.ndarray:
        out = batch(objective, naturals)
        values.extend(out)
        return out

    monkeypatch.setattr(Objective, "batch", spy)
    budget = 200
    result = run_solver("ng:NGOpt", problem, seed=5, budget_evals=budget)
    assert result.n_evals >= 0.9 * budget
    assert len(values) == result.n_evals  # every evaluation went through objective.batch
    score = result.score
    answer = score.error + (0.0 if score.converged and score.stable else PENALTY)
    assert answer == pytest.approx(min(values), rel=1e-12, abs=0)
    assert result.message.startswith(f"nevergrad {nevergrad.__version__} NGOpt")


def test_the_batch_is_num_workers_candidates(monkeypatch):
    pytest.importorskip("nevergrad")
    sizes: list[int] = []
    batch = Objective.batch
    monkeypatch.setattr(Objective, "batch",
                        lambda o, x: sizes.append(len(x)) or batch(o, x))
    result = run_solver("ng:TwoPointsDE", tiny_problem(), params={"num_workers": 6},
                        budget_evals=60)
    assert result.n_evals == 60 and result.status == "budget"
    assert sizes == [6] * 11  # the eleventh finds the budget spent


def test_a_failure_inside_nevergrad_is_one_sentence():
    pytest.importorskip("nevergrad")
    from rodbench.solvers.ng import NevergradError

    with pytest.raises(NevergradError) as failure:
        run_solver("ng:NGOpt", three_node_problem(), seed=1, budget_evals=100)
    message = str(failure.value)
    assert message.startswith("nevergrad ") and " NGOpt " in message
    assert message.endswith(LIBRARY_FAILURE)


def test_the_runner_and_the_command_line_run_ng_solvers(tmp_path, capsys):
    """The runner API and ``run --solvers ng:NGOpt,ng:TwoPointsDE`` write the rows: versions
    and messages name Nevergrad, and the library's failure is a failed task, not a crash."""
    pytest.importorskip("nevergrad")
    import nevergrad

    solvers = ["ng:NGOpt", "ng:TwoPointsDE"]
    tasks = make_tasks([tiny_problem(33), three_node_problem()], solvers, budget_evals=40,
                       time_limit=20)
    run_tasks(tasks, tmp_path / "api", workers=1)
    rows = pd.read_json(tmp_path / "api" / "results.jsonl", lines=True)
    assert sorted(rows["solver"]) == sorted(solvers * 2)
    failed = rows[(rows["problem"] == "nevergrad/one-angle@0") & (rows["solver"] == "ng:NGOpt")]
    assert failed["status"].tolist() == ["error"]
    assert failed["message"].iloc[0].endswith(LIBRARY_FAILURE)
    ran = rows[rows["status"] == "budget"]
    assert len(ran) == 3 and (ran["n_evals"] == 40).all()
    assert all(m.startswith(f"nevergrad {nevergrad.__version__} ") for m in ran["message"])
    assert all(json.loads(v)["nevergrad"] == nevergrad.__version__ for v in rows["versions"])

    out = tmp_path / "cli"
    assert cli.main(["run", "--suite", "smoke", "--solvers", ",".join(solvers), "--seeds", "1",
                     "--budget-evals", "20", "--time-limit", "20", "--workers", "1", "--quiet",
                     "--out", str(out)]) == 0
    capsys.readouterr()
    rows = pd.read_json(out / "results.jsonl", lines=True)
    assert len(rows) == 2 * len(rodbench.benchmark.suites.suite_members("smoke"))
    assert set(rows["solver"]) == set(solvers)
    assert set(rows["status"]) <= {"budget", "done", "error"}
    assert all(m.endswith(LIBRARY_FAILURE) for m in rows.loc[rows["status"] == "error",
                                                             "message"])
