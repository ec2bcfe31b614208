"""The report's views of the field: leaderboards with intervals, ERT and fixed budgets, the
ranking's test, at most 12 labels a figure, pooled machines, yardstick units, the interactive
page and the IOHprofiler export."""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from runner_helpers import make_problems

from rodbench import cli
from rodbench.errors import InputError
from rodbench.report import build_report
from rodbench.report.labels import GREY, grey_rest
from rodbench.report.leaderboard import median_interval
from rodbench.report.pooling import pooling_warning
from rodbench.report.ranking import nemenyi_cd, rank
from rodbench.report.runtimes import best_within, expected_running_time
from rodbench.report.units import in_units, using
from rodbench.runner import make_tasks, run_tasks

pytestmark = pytest.mark.usefixtures("registered_test_solvers")


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("run")
    tasks = make_tasks(make_problems(4), ["test-exact", "test-search"], seeds=2)
    run_tasks(tasks, directory, workers=2)
    return directory


@pytest.fixture(scope="module")
def other_machine(run_folder, tmp_path_factory) -> Path:
    """The same run as if another machine (slower by its yardstick) had run it."""
    directory = tmp_path_factory.mktemp("other")
    shutil.copy(run_folder / "problems.jsonl", directory)
    rows = [json.loads(line) for line in (run_folder / "results.jsonl").read_text().splitlines()]
    with (directory / "results.jsonl").open("w") as f:
        for row in rows:
            row.update(machine="lab: x86_64, Linux 1, Other CPU, 64 CPUs", commit="0" * 40,
                       yardstick_s=2 * row["yardstick_s"], wall_time_s=2 * row["wall_time_s"])
            f.write(json.dumps(row) + "\n")
    return directory


def test_a_median_interval_holds_the_median_and_stays_finite_or_infinite():
    rng = np.random.default_rng(0)
    values = np.array([1.0, 2.0, 3.0, 4.0, 100.0, np.inf, np.inf])
    median, low, high = median_interval(values, rng)
    assert median == 4.0 and low <= median <= high
    assert not math.isnan(low) and high == math.inf
    again = median_interval(values, np.random.default_rng(0))
    assert again == (median, low, high)
    assert median_interval(np.full(5, 2.0), rng) == (2.0, 2.0, 2.0)


def test_ert_sums_every_run_and_divides_by_the_successes():
    # run 1 reaches 1e-3 at its 10th evaluation; run 2 never does and spent 50
    reached = np.array([[1, 0.1, 1e-1, 1], [10, 1.0, 1e-4, 10]], dtype=float)
    never = np.array([[1, 0.1, 1e-1, 1], [50, 5.0, 1e-2, 50]], dtype=float)
    ert, hits = expected_running_time([reached, never], np.array([12.0, 50.0]), 0, 1e-3)
    assert (ert, hits) == (60.0, 1)
    assert expected_running_time([never], np.array([50.0]), 0, 1e-3) == (math.inf, 0)
    assert best_within(reached, 5) == 1e-1 and best_within(reached, 10) == 1e-4
    assert best_within(reached, 0.5) == math.inf


def test_the_ranking_states_friedman_and_the_nemenyi_difference():
    # Demšar's table of q_0.05 / sqrt(2): 2.343 for k = 3 and 2.569 for k = 4
    assert nemenyi_cd(3, 10) == pytest.approx(2.343 * math.sqrt(3 * 4 / 60), rel=1e-3)
    assert nemenyi_cd(4, 8) == pytest.approx(2.569 * math.sqrt(4 * 5 / 48), rel=1e-3)
    rows = pd.DataFrame([
        {"problem": f"p{i}", "label": label, "score": base + 0.01 * i}
        for i in range(8) for label, base in (("a", 1.0), ("b", 2.0), ("c", 3.0))])
    ranking = rank(rows, "score")
    assert list(ranking.mean_ranks.index) == ["a", "b", "c"]
    assert list(ranking.mean_ranks) == [1.0, 2.0, 3.0]
    assert ranking.p_value < 0.01 and ranking.n_problems == 8
    assert rank(rows[rows["label"] != "c"], "score") is None


def test_a_figure_labels_at_most_twelve_solvers():
    labels = [f"s{i:02d}" for i in range(14)]
    scope = pd.DataFrame({"label": labels, "score": np.arange(14.0)})
    shown, palette, note = grey_rest(scope, {label: (0, 0, 1) for label in labels})
    assert shown["label"].tolist() == [*labels[:12], "_s12", "_s13"]
    assert palette["_s13"] == GREY and "`s12`, `s13`" in note
    assert grey_rest(scope.head(12), {}, 12)[2] == ""


def test_two_machines_are_named_apart_in_the_report(run_folder, other_machine, tmp_path):
    index = build_report([run_folder, other_machine], tmp_path / "report")
    html = index.read_text()
    assert "Warning: this report pools rows of 2 machines" in html
    assert "Other CPU" in html and "2 commits" in html
    figures = {p.stem for p in (tmp_path / "report" / "figures").glob("speed-error-*.png")}
    assert {"speed-error-all-m1", "speed-error-all-m2"} <= figures
    assert "speed-error-all" not in figures
    one = pd.read_json(run_folder / "results.jsonl", lines=True)
    assert pooling_warning(one.assign(commit_dirty=False)) is None
    dirty = pooling_warning(one.assign(commit_dirty=True))
    assert dirty.startswith(f"Warning: {len(one)} rows were run from a source tree with "
                            "uncommitted changes") and "machines" not in dirty


def test_the_report_opens_with_leaderboards_with_intervals(run_folder, tmp_path):
    html = build_report(run_folder, tmp_path / "r").read_text()
    first = html.index("<h2")
    assert html[first:].startswith('<h2 id="leaderboards">')
    board = pd.read_csv(tmp_path / "r" / "tables" / "leaderboard-targets-a-rod-holds.csv")
    assert list(board["Solver"]) == ["`test-exact`", "`test-search`"]
    for text in board["Error 95% interval"]:
        low, high = (float(v) for v in re.findall(r"[-+0-9.e]+", text))
        assert low <= high
    ert = pd.read_csv(tmp_path / "r" / "tables" / "ert-targets-a-rod-holds.csv")
    assert ert.columns[2].startswith("ERT ≤ 1e-03")
    assert (tmp_path / "r" / "interactive" / "index.html").is_file()


def test_times_in_yardsticks_divide_by_each_rows_yardstick(run_folder, tmp_path, capsys):
    frame = pd.read_json(run_folder / "results.jsonl", lines=True)
    scaled = in_units(frame, "yardstick")
    assert np.allclose(scaled["wall_time_s"], frame["wall_time_s"] / frame["yardstick_s"])
    trace, scaled_trace = json.loads(frame["trace"][0]), json.loads(scaled["trace"][0])
    assert scaled_trace[-1][1] == pytest.approx(trace[-1][1] / frame["yardstick_s"][0])
    with pytest.raises(InputError, match="record no yardstick"):
        in_units(frame.assign(yardstick_s=None), "yardstick")
    assert cli.main(["report", str(run_folder), "-o", str(tmp_path / "y"),
                     "--time-unit", "yardstick"]) == 0
    board = pd.read_csv(tmp_path / "y" / "tables" / "leaderboard-targets-a-rod-holds.csv")
    assert "Median time (yardsticks)" in board.columns
    with using("yardstick"):
        build_report(run_folder, tmp_path / "y2")
    assert "(yardsticks)" in (tmp_path / "y2" / "tables" / "summary-custom-all.csv").read_text()


def test_the_interactive_page_holds_every_solved_task(run_folder, tmp_path):
    build_report(run_folder, tmp_path / "r")
    page = (tmp_path / "r" / "interactive" / "index.html").read_text()
    data = json.loads(re.search(r"const DATA = (.*);\n", page).group(1))
    frame = pd.read_json(run_folder / "results.jsonl", lines=True)
    assert len(data) == int((frame["design_converged"] & frame["design_stable"]).sum())
    assert {d["label"] for d in data} == {"test-exact", "test-search"}
    assert "http" not in page.replace("http://www.w3.org/2000/svg", "")


def test_the_ioh_export_has_iohprofilers_structure(run_folder, tmp_path, capsys):
    out = tmp_path / "ioh"
    assert cli.main(["export", str(run_folder), "--format", "ioh", "-o", str(out)]) == 0
    assert "wrote 16 runs of 2 solvers" in capsys.readouterr().out
    metas = sorted(out.glob("test-search/IOHprofiler_f*_*.json"))
    assert len(metas) == 4
    for meta_path in metas:
        meta = json.loads(meta_path.read_text())
        assert set(meta) == {"version", "suite", "function_id", "function_name",
                             "maximization", "algorithm", "attributes", "scenarios"}
        assert meta_path.name == f"IOHprofiler_f{meta['function_id']}_{meta['function_name']}.json"
        assert meta["maximization"] is False and meta["attributes"] == ["evaluations", "raw_y"]
        assert set(meta["algorithm"]) == {"name", "info"}
        (scenario,) = meta["scenarios"]
        assert scenario["path"] == (f"data_f{meta['function_id']}_{meta['function_name']}/"
                                    f"IOHprofiler_f{meta['function_id']}_DIM"
                                    f"{scenario['dimension']}.dat")
        assert len(scenario["runs"]) == 2
        lines = (out / "test-search" / scenario["path"]).read_text().splitlines()
        heads = [i for i, line in enumerate(lines) if line == "evaluations raw_y"]
        assert len(heads) == 2 and heads[0] == 0
        for run, start, end in zip(scenario["runs"], heads, [*heads[1:], len(lines)],
                                   strict=True):
            values = np.array([[float(v) for v in line.split()] for line in lines[start + 1:end]])
            assert np.all(np.diff(values[:, 0]) > 0) and np.all(np.diff(values[:, 1]) < 0)
            assert set(run) == {"instance", "evals", "best"} and run["evals"] >= values[-1, 0]
            assert run["best"]["y"] == pytest.approx(values[:, 1].min(), rel=1e-9)
            assert len(run["best"]["x"]) == scenario["dimension"]
    assert cli.main(["export", str(run_folder), "--format", "coco"]) == 2


def test_the_ioh_export_reads_back_as_iohs_own_output(run_folder, tmp_path):
    from rodbench.interop import read_ioh
    from rodbench.report.ioh_export import export_ioh

    export_ioh(run_folder, tmp_path / "ioh")
    table = read_ioh(tmp_path / "ioh" / "test-exact")
    assert set(table.columns) >= {"problem", "algorithm", "dimension", "run", "evaluations",
                                  "raw_y"}
    assert table["problem"].nunique() == 4 and set(table["algorithm"]) == {"test-exact"}


def test_the_ioh_export_has_the_keys_and_layout_of_iohs_own_logger(run_folder, tmp_path):
    ioh = pytest.importorskip("ioh")
    from rodbench.report.ioh_export import export_ioh

    problem = ioh.get_problem(1, 1, 3)
    logger = ioh.logger.Analyzer(root=str(tmp_path), folder_name="theirs",
                                 algorithm_name="rs")
    problem.attach_logger(logger)
    for x in np.linspace(-1.0, 1.0, 6):
        problem(np.full(3, x))
    logger.close()
    (theirs,) = (tmp_path / "theirs").glob("IOHprofiler_*.json")
    their_meta = json.loads(theirs.read_text())
    export_ioh(run_folder, tmp_path / "ours")
    ours = sorted((tmp_path / "ours" / "test-search").glob("IOHprofiler_*.json"))[0]
    our_meta = json.loads(ours.read_text())
    assert set(our_meta) == set(their_meta)
    assert set(our_meta["scenarios"][0]) == set(their_meta["scenarios"][0])
    assert set(our_meta["scenarios"][0]["runs"][0]) == set(their_meta["scenarios"][0]["runs"][0])
    assert set(our_meta["scenarios"][0]["runs"][0]["best"]) == set(
        their_meta["scenarios"][0]["runs"][0]["best"])
    assert our_meta["attributes"] == their_meta["attributes"]
    their_data = (tmp_path / "theirs" / their_meta["scenarios"][0]["path"]).read_text()
    assert their_data.splitlines()[0] == "evaluations raw_y"
    assert re.fullmatch(r"data_f\d+_[^/]+/IOHprofiler_f\d+_DIM\d+\.dat",
                        their_meta["scenarios"][0]["path"])
