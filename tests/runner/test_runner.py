"""The runner, its results store and the ``run`` command, on tiny plug-in solvers."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from runner_helpers import make_problems

from rodbench import cli
from rodbench.errors import InputError
from rodbench.runner import make_tasks, run_tasks
from rodbench.runner.store import COLUMNS, SCHEMA, ResultStore, load_rows, schema_markdown
from rodbench.runner.worker import THREAD_ENV, Worker, worker_env

TESTS = Path(__file__).parents[1]
ERROR_COLUMNS = ["status", "error", "max_deviation", "natural_error", "design_converged",
                 "design_stable", "n_evals", "seed"]


pytestmark = pytest.mark.usefixtures("registered_test_solvers")


def _by_key(directory: Path) -> pd.DataFrame:
    frame = pd.read_parquet(directory / "results.parquet")
    return frame.set_index("task_key").sort_index()


def _lines(directory: Path) -> list[str]:
    return (directory / "results.jsonl").read_text().splitlines()


@pytest.fixture(scope="module")
def quick_tasks():
    return make_tasks(make_problems(3), ["test-exact", "test-search"], seeds=2)


@pytest.fixture(scope="module")
def local_run(tmp_path_factory, quick_tasks) -> Path:
    directory = tmp_path_factory.mktemp("local")
    run_tasks(quick_tasks, directory, workers=2)
    return directory


@pytest.fixture
def rodbench_cli(monkeypatch):
    """``rodbench.cli.main`` with the test problems as the suite."""
    from rodbench.runner import suite_run

    monkeypatch.setattr(suite_run, "load_suite", lambda name: make_problems(2))
    return cli.main


# -- tasks -----------------------------------------------------------------------------
def test_task_seeds_and_keys_are_hashes_of_the_coordinates():
    problems = make_problems(2)
    a = make_tasks(problems, ["test-search"], seeds=2)
    b = make_tasks(make_problems(2), ["test-search"], seeds=2, budget_evals=50)
    assert [t.seed for t in a] == [t.seed for t in b]
    assert len({t.seed for t in a}) == len(a)
    assert not {t.key for t in a} & {t.key for t in b}
    assert [t.key for t in a] == [t.key for t in make_tasks(problems, ["test-search"], seeds=2)]
    changed = make_tasks(problems, ["test-search"], params={"test-search": {"iterations": 3}})
    assert changed[0].seed != a[0].seed and changed[0].params["iterations"] == 3


def test_bad_task_arguments_are_input_errors():
    problems = make_problems(1)
    with pytest.raises(InputError, match="no solver named"):
        make_tasks(problems, ["no-such-solver"])
    with pytest.raises(InputError, match="has no parameter"):
        make_tasks(problems, ["test-search"], params={"test-search": {"bogus": 1}})
    with pytest.raises(InputError, match=r"^seeds must be a whole number of at least 1, got 0$"):
        make_tasks(problems, ["test-search"], seeds=0)
    with pytest.raises(InputError, match=r"^time_limit must be positive and finite"):
        make_tasks(problems, ["test-search"], time_limit=float("inf"))


def test_workers_pin_blas_and_numba_threads():
    env = worker_env()
    assert all(env[name] == "1" for name in
               ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                "NUMBA_NUM_THREADS"))
    assert set(THREAD_ENV) <= set(env)


def test_workers_do_not_import_a_rodbench_folder_where_they_start(tmp_path, monkeypatch,
                                                                  quick_tasks):
    """A folder named ``rodbench`` where a run starts (the parent of a clone) is not imported."""
    (tmp_path / "rodbench").mkdir()
    (tmp_path / "rodbench" / "README.md").write_text("a clone's root: no __init__.py\n")
    monkeypatch.chdir(tmp_path)
    summary = run_tasks(quick_tasks[:2], tmp_path / "run", workers=1, quiet=True)
    assert summary.counts == {"done": 2}


def test_a_worker_that_cannot_start_is_one_sentence(tmp_path, monkeypatch, rodbench_cli,
                                                    capsys):
    from rodbench.runner import PLUGINS_ENV

    (tmp_path / "refuses_workers.py").write_text(
        "import os\n"
        "if os.environ.get('NUMBA_NUM_THREADS') == '1':\n"
        "    raise SystemExit('this plug-in does not load in a worker')\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv(PLUGINS_ENV, "refuses_workers")
    monkeypatch.delenv("NUMBA_NUM_THREADS", raising=False)
    argv = ["run", "--solvers", "test-exact", "--seeds", "1", "--quiet", "--out",
            str(tmp_path / "run")]
    assert rodbench_cli(argv) == 4
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "a worker process did not start" in err and "does not load in a worker" in err


# -- isolation -------------------------------------------------------------------------
def test_an_erroring_and_a_hanging_solver_are_recorded_and_the_rest_completes(tmp_path,
                                                                              monkeypatch):
    """Each hanging task is killed at its own time limit and grace, and a worker process is
    started again only after a kill or a crash: two starts and at most three restarts."""
    starts = []
    start_worker = Worker._start

    def counted_start(worker: Worker) -> None:
        starts.append(worker)
        start_worker(worker)

    monkeypatch.setattr(Worker, "_start", counted_start)
    tasks = make_tasks(make_problems(2), ["test-raise", "test-hang", "test-exact"],
                       time_limit=1.0)
    tasks += make_tasks(make_problems(1), ["test-crash"])
    summary = run_tasks(tasks, tmp_path, workers=2, kill_grace=0.5)
    assert summary.counts == {"error": 3, "timeout": 2, "done": 2}
    assert 2 <= len(starts) <= 5 and len(set(starts)) == 2
    rows = {(r["problem"], r["solver"]): r for r in load_rows(tmp_path)}
    assert len(rows) == 7
    for (_, solver), row in rows.items():
        if solver == "test-raise":
            assert row["status"] == "error"
            assert row["message"] == "RuntimeError: deliberate failure in test-raise"
        elif solver == "test-crash":
            assert row["status"] == "error"
            assert "worker process died (exit code 7" in row["message"]
        elif solver == "test-hang":
            assert row["status"] == "timeout" and row["wall_time_s"] >= 1.0
            assert row["error"] is None
            assert row["message"] == "killed after 1.5 s, past its time limit"
        else:
            assert row["status"] == "done" and row["error"] < 1e-10
            assert row["design_converged"] and row["design_stable"]
    assert "deliberate failure" in (tmp_path / "logs" / "worker-0.log").read_text() + (
        tmp_path / "logs" / "worker-1.log").read_text()


# -- resume ----------------------------------------------------------------------------
@pytest.mark.slow
def test_a_run_killed_midway_resumes_without_lost_or_duplicated_rows(tmp_path):
    script = "import sys, runner_helpers; runner_helpers.slow_run(sys.argv[1])"
    command = [sys.executable, "-c", script, str(tmp_path)]
    proc = subprocess.Popen(command, cwd=TESTS, stderr=subprocess.DEVNULL)
    results = tmp_path / "results.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if results.exists() and len(_lines(tmp_path)) >= 3:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = _lines(tmp_path)
    assert 3 <= len(before) < 12, "the run should have been killed mid-way"

    subprocess.run(command, cwd=TESTS, check=True, stderr=subprocess.DEVNULL)
    after = _lines(tmp_path)
    keys = [json.loads(line)["task_key"] for line in after]
    assert len(after) == 12 and len(set(keys)) == 12
    assert after[: len(before)] == before
    assert len(pd.read_parquet(tmp_path / "results.parquet")) == 12


def test_rerun_skips_done_tasks_and_force_reruns_them(tmp_path, quick_tasks):
    first = run_tasks(quick_tasks[:4], tmp_path, workers=2)
    assert first.n_run == 4
    lines = _lines(tmp_path)
    again = run_tasks(quick_tasks[:4], tmp_path, workers=2)
    assert again.n_run == 0 and again.n_skipped == 4 and _lines(tmp_path) == lines
    forced = run_tasks(quick_tasks[:2], tmp_path, workers=2, force=True)
    assert forced.n_run == 2
    rows = load_rows(tmp_path)
    assert len(rows) == 4 and len(_lines(tmp_path)) == 4
    assert sorted(r["run_id"] for r in rows) == sorted([first.run_id] * 2 + [forced.run_id] * 2)


def test_a_partial_last_line_is_cut_and_the_run_goes_on(tmp_path, local_run, quick_tasks):
    lines = _lines(local_run)
    (tmp_path / "results.jsonl").write_text("\n".join(lines[:2]) + "\n" + lines[2][:40])
    assert len(load_rows(tmp_path)) == 2
    summary = run_tasks(quick_tasks, tmp_path, workers=2)
    assert summary.n_skipped == 2 and summary.n_run == len(quick_tasks) - 2
    assert _lines(tmp_path)[:2] == lines[:2]
    assert len({json.loads(line)["task_key"] for line in _lines(tmp_path)}) == len(quick_tasks)


def test_a_second_run_on_the_same_folder_is_refused(tmp_path, quick_tasks):
    with ResultStore(tmp_path), pytest.raises(InputError, match="another rodbench run"):
        run_tasks(quick_tasks[:1], tmp_path)


# -- reproducibility and executors -----------------------------------------------------
def test_two_runs_give_the_same_error_columns(tmp_path, local_run, quick_tasks):
    run_tasks(quick_tasks, tmp_path, workers=1)
    pd.testing.assert_frame_equal(_by_key(tmp_path)[ERROR_COLUMNS],
                                  _by_key(local_run)[ERROR_COLUMNS])


@pytest.mark.slow
def test_the_dask_executor_gives_the_same_rows_as_the_local_pool(tmp_path, local_run,
                                                                 quick_tasks):
    summary = run_tasks(quick_tasks, tmp_path, workers=2, executor="dask")
    assert summary.counts == {"done": len(quick_tasks)}
    dask, local = _by_key(tmp_path), _by_key(local_run)
    assert list(dask.index) == list(local.index)
    pd.testing.assert_frame_equal(dask[ERROR_COLUMNS], local[ERROR_COLUMNS])


# -- schema ----------------------------------------------------------------------------
def test_the_files_have_the_documented_schema(local_run):
    assert len(set(COLUMNS)) == len(COLUMNS) and all(c.description for c in SCHEMA)
    assert {"run_id", "task_key", "solver", "solver_params", "problem", "family", "instance",
            "seed", "n_nodes", "dl_over_lgb", "status", "message", "error", "max_deviation",
            "natural_error", "clean_error", "stable_target", "design_converged",
            "design_stable", "n_evals", "wall_time_s", "trace", "rodbench_version",
            "versions", "machine", "budget_work", "work", "forward_time_s",
            "solver_time_s"} <= set(COLUMNS)
    for line in _lines(local_run):
        assert tuple(json.loads(line)) == COLUMNS
    assert tuple(pd.read_parquet(local_run / "results.parquet").columns) == COLUMNS
    assert tuple(pd.read_csv(local_run / "results.csv").columns) == COLUMNS
    assert all(f"`{name}`" in schema_markdown() for name in COLUMNS)
    row = load_rows(local_run)[0]
    trace = json.loads(row["trace"])
    assert trace and all(len(point) == 4 for point in trace)
    assert trace[-1][2] == pytest.approx(row["error"])
    assert trace[-1][3] == pytest.approx(row["work"]) and row["work"] <= row["n_evals"]
    assert row["forward_time_s"] + row["solver_time_s"] == pytest.approx(row["wall_time_s"])
    assert len(json.loads(row["natural"])) == row["n_nodes"] - 2
    assert "numpy" in json.loads(row["versions"])


# -- the run command -------------------------------------------------------------------
def test_run_command_writes_results_and_says_where(tmp_path, rodbench_cli, capsys):
    out = tmp_path / "run"
    argv = ["run", "--solvers", "test-exact,test-search", "--seeds", "1", "--out", str(out),
            "--set", "test-search.iterations=3", "--time-limit", "20"]
    assert rodbench_cli(argv) == 0
    printed = capsys.readouterr().out
    assert str(out / "results.parquet") in printed and "rodbench report" in printed
    rows = load_rows(out)
    assert len(rows) == 4
    assert {json.loads(r["solver_params"])["iterations"] for r in rows
            if r["solver"] == "test-search"} == {3}
    assert rodbench_cli([*argv, "--quiet"]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert len(printed) == 1 and printed[0].startswith("run: suite ") and len(_lines(out)) == 4
    assert "20 s per task" in printed[0]


def test_run_with_no_arguments_runs_the_main_job_and_writes_the_report(
        tmp_path, rodbench_cli, monkeypatch, capsys):
    from rodbench.commands import run as run_command
    from rodbench.runner import suite_run

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(run_command, "RUN_SOLVERS", ("test-exact",))
    monkeypatch.setattr(run_command, "RUN_SEEDS", 1)
    monkeypatch.setattr(suite_run, "load_suite", lambda name: make_problems(1))
    assert rodbench_cli(["run"]) == 0
    printed = capsys.readouterr().out
    folder = Path("results") / run_command.RUN_SUITE
    assert str(folder / "results.parquet") in printed
    assert f"report: {folder / 'report' / 'index.html'}" in printed
    assert f"{run_command.MAIN_JOB_BUDGET_WORK:g} full-rod solves of work" in printed
    assert (folder / "report" / "index.html").exists()


def test_where_to_write_how_loud_and_how_many_workers_keep_the_main_job(
        tmp_path, rodbench_cli, monkeypatch, capsys):
    from rodbench.commands import run as run_command
    from rodbench.runner import suite_run

    monkeypatch.setattr(run_command, "RUN_SOLVERS", ("test-exact",))
    monkeypatch.setattr(run_command, "RUN_SEEDS", 1)
    monkeypatch.setattr(suite_run, "load_suite", lambda name: make_problems(1))
    out = tmp_path / "elsewhere"
    assert rodbench_cli(["run", "--out", str(out), "--quiet", "--workers", "1"]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("main job: ")
    assert (f"{run_command.MAIN_JOB_BUDGET_WORK:g} full-rod solves of work and "
            f"{run_command.MAIN_JOB_TIME_LIMIT_S:g} s per task") in printed
    (row,) = load_rows(out)
    assert row["budget_work"] == run_command.MAIN_JOB_BUDGET_WORK
    assert row["time_limit_s"] == run_command.MAIN_JOB_TIME_LIMIT_S
    assert (out / "report" / "index.html").exists()


@pytest.fixture(scope="module")
def cli_folder(tmp_path_factory) -> Path:
    """A run folder that the bad-input tests must leave as it is."""
    directory = tmp_path_factory.mktemp("cli")
    tasks = make_tasks(make_problems(2), ["test-exact", "test-search"], suite="smoke")
    run_tasks(tasks, directory, workers=2)
    return directory


@pytest.mark.parametrize("argv, message", [
    (["--solvers", "no-such-solver"], "no solver named no-such-solver"),
    (["--set", "test-search:iterations=3"], "is not of the form SOLVER.PARAM=VALUE"),
    (["--set", "test-search.bogus=3"], "has no parameter 'bogus'"),
    (["--set", "test-search.iterations=many"], "must be of type int"),
    (["--set", "test-exact.x=1", "--solvers", "test-search"], "not among the solvers run"),
    (["--scheduler", "tcp://localhost:1"], "--scheduler needs --executor dask"),
    (["--seeds", "0"], "argument --seeds: must be a whole number of at least 1, got '0'"),
])
def test_bad_input_is_one_sentence_and_keeps_the_rows(cli_folder, rodbench_cli, capsys, argv,
                                                      message):
    lines = _lines(cli_folder)
    argv = ["run", "--solvers", "test-exact,test-search", "--out", str(cli_folder), *argv]
    try:
        code = rodbench_cli(argv)
    except SystemExit as exc:  # argparse rejects a flag's value itself
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert _lines(cli_folder) == lines


def test_an_unwritable_out_folder_is_one_sentence(tmp_path, rodbench_cli, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    argv = ["run", "--solvers", "test-exact", "--seeds", "1", "--out", str(blocker / "run")]
    assert rodbench_cli(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "cannot write to" in err


def test_an_unknown_suite_is_one_sentence(capsys):
    assert cli.main(["run", "--suite", "no-such-suite", "--solvers", "test-exact"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no-such-suite" in err


def test_plugins_named_in_the_environment_are_imported(monkeypatch):
    from rodbench.runner import PLUGINS_ENV, import_plugins

    monkeypatch.setenv(PLUGINS_ENV, "runner_plugins, json")
    import_plugins()
    monkeypatch.setenv(PLUGINS_ENV, "no_such_plugin_module")
    with pytest.raises(InputError, match="no_such_plugin_module"):
        import_plugins()


def test_every_row_names_its_version_commit_and_yardstick(local_run):
    from rodbench.provenance import provenance
    from rodbench.version import __version__

    rows = load_rows(local_run)
    commit = provenance()
    assert {row["rodbench_version"] for row in rows} == {__version__}
    assert {row["commit"] for row in rows} == {commit.commit}
    assert {row["commit_dirty"] for row in rows} == {commit.dirty}
    assert all(row["yardstick_s"] > 0 for row in rows)

