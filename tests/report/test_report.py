"""The report of a small run: every linked figure and table exists; the tables and figures
compute what they say."""

from __future__ import annotations

import json
import re
from html import escape
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from runner_helpers import make_problems

from rodbench import cli
from rodbench.report import build_report
from rodbench.report.data import TARGETS, load_results, run_lengths
from rodbench.report.figures import anytime, colors, pareto_front
from rodbench.report.markup import inline_html, plain_text
from rodbench.report.tables import summary_table
from rodbench.runner import make_tasks, run_tasks
from rodbench.runner.margins import design_margin
from rodbench.runner.merge import merge_problems

FIGURE_KINDS = ("speed-error", "ecdf", "anytime")


pytestmark = pytest.mark.usefixtures("registered_test_solvers")


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("run")
    problems = make_problems(4)
    tasks = make_tasks(problems, ["test-exact", "test-search", "test-raise"], seeds=2)
    tasks += make_tasks(problems[:1], ["test-hang"], time_limit=0.5)
    run_tasks(tasks, directory, workers=2, kill_grace=0.3)
    return directory


@pytest.fixture(scope="module")
def report(run_folder) -> Path:
    return build_report(run_folder).parent


def _links(report: Path) -> set[str]:
    html = (report / "index.html").read_text()
    markdown = (report / "report.md").read_text()
    links = set(re.findall(r'(?:src|href)="([^"#][^"]*)"', html))
    links |= set(re.findall(r"\]\(([^)]+)\)", markdown))
    return links


def test_every_linked_figure_and_table_exists(report):
    links = _links(report)
    assert links, "the report links nothing"
    for link in links:
        assert not link.startswith(("/", "http")), f"{link} is not a relative link"
        assert (report / link).is_file(), f"{link} is missing"
    figures = {Path(link).stem for link in links if link.startswith("figures/")}
    for kind in FIGURE_KINDS:
        assert {f"{kind}-all", f"{kind}-test-a", f"{kind}-test-b"} <= figures
    assert any(name.startswith("gallery-") for name in figures)
    for name in figures:
        assert (report / "figures" / f"{name}.png").stat().st_size > 0
        assert (report / "figures" / f"{name}.svg").read_text().lstrip().startswith("<?xml")
    tables = {Path(link).stem for link in links if link.startswith("tables/")}
    assert {"summary-custom-all", "summary-custom-test-a", "summary-custom-test-b",
            "stability"} <= tables


def test_the_report_has_every_section(report):
    html = (report / "index.html").read_text()
    for title in ("Overview", "Error and time per suite and family", "Budgets and cost",
                  "Speed against error", "ECDFs of run lengths", "Anytime traces", "Stability",
                  "Galleries"):
        assert f">{title}</h2>" in html
    # 5 summary tables, and for each of the two solver sets (test-hang ran on one problem
    # only) a leaderboard, an ERT and a fixed-budget table, and the ranking of the set of
    # three problems
    assert html.count("<table>") == 5 + 2 * 3 + 1
    assert html.index(">Leaderboards</h2>") < html.index(">Verdict</h2>")
    cost = pd.read_csv(report / "tables" / "cost-all.csv")
    assert {"Median work", "Median solver time (s)", "Budget"} <= set(cost.columns)
    stability = pd.read_csv(report / "tables" / "stability.csv")
    hang = stability[stability["Solver"] == "test-hang"]
    assert hang["Timeout"].sum() == 1
    assert stability.loc[stability["Solver"] == "test-raise", "Error"].sum() == 8


def test_summary_tables_mark_the_best_and_test_against_it(report):
    table = pd.read_csv(report / "tables" / "summary-custom-all.csv")
    assert table["Solver"].iloc[0] == "test-exact"
    assert table["Rank-sum p vs best"].iloc[0] == "best"
    assert table.set_index("Solver").loc["test-raise", "Median error"] == "—"
    # every task's design is tested for the 1% stiffness margin: exact designs of these stiff
    # smooth rods hold it, failed tasks have none
    assert table.set_index("Solver").loc["test-exact", "Holds 1% margin"] == "100%"
    assert table.set_index("Solver").loc["test-raise", "Holds 1% margin"] == "0%"
    markdown = (report / "report.md").read_text()
    assert "| test-exact | 8 | **" in markdown


def test_summary_table_on_known_scores():
    rows = []
    for label, scores in (("a", [1e-10, 2e-10, 3e-10, 4e-10, 5e-10, 6e-10]),
                          ("b", [1e-3, 2e-3, 5e-5, np.inf, 4e-3, 5e-2]),
                          ("c", [1e-2])):
        rows += [{"label": label, "score": s, "wall_time_s": 1.0 if label == "a" else 0.1}
                 for s in scores]
    table = summary_table(pd.DataFrame(rows), "t", "t")
    a, b, c = table.rows
    assert a[0].text == "a" and a[2].bold and not b[2].bold
    assert b[4].bold and not a[4].bold
    success = dict(zip(TARGETS, b[6:10], strict=True))
    assert success[1e-3].text == "33%"
    assert success[1e-4].text == "17%"
    assert a[-1].text == "best" and float(b[-1].text) < 0.05
    assert c[-1].text == "—"  # one task: no rank-sum test
    assert "Holds 1% margin" not in table.header  # these rows were not tested for it


def test_a_table_with_too_few_tasks_for_any_rank_sum_test_leaves_the_column_out():
    rows = [{"label": label, "score": s, "wall_time_s": 1.0}
            for label, scores in (("a", [1e-9, 2e-9, 3e-9]), ("b", [1e-3, 2e-3, 3e-3]))
            for s in scores]
    table = summary_table(pd.DataFrame(rows), "t", "t")
    assert "Rank-sum p vs best" not in table.header
    assert all(len(row) == len(table.header) for row in table.rows)
    assert "No rank-sum column" in table.note and "3 tasks" in table.note


def test_the_gap_to_the_best_known_counts_only_designs_that_hold_the_margin():
    from rodbench.report.tables import best_known_table

    frame = pd.DataFrame({
        "family": "f", "instance": "i",
        "label": ["close", "holding", "holding", "mixed", "mixed"],
        "score": [0.08, 0.1, 0.1, 0.05, 0.12],
        "holds_margin": [False, True, True, False, True],
    })
    table = best_known_table(frame, {"f/i": (0.1, "long run")})
    gaps = {row[3].text: row[5].text for row in table.rows}
    # 'close' is 20% below the best known with a design that does not hold: no gap for it
    assert gaps == {"close": "none holds", "holding": "+0%", "mixed": "+20%"}
    assert {row[3].text: row[5].bold for row in table.rows}["holding"]


def _frame(medians: dict[str, tuple[float, float]], stable: bool = True,
           holds: bool = True) -> pd.DataFrame:
    """Five tasks per solver at the given (time, error) medians, on two problems."""
    rows = [{"label": label, "problem": f"p{k % 2}", "score": error, "wall_time_s": time,
             "stable_target": stable, "has_clean": False, "clean_score": np.nan,
             "holds_margin": holds, "solved": True}
            for label, (time, error) in medians.items() for k in range(5)]
    return pd.DataFrame(rows)


def test_the_verdict_names_the_closest_and_the_fastest_solver_with_their_cost():
    from rodbench.report.verdict import verdict

    held = _frame({"exact": (0.2, 1e-16), "fast": (1e-4, 1e-13), "mid": (2e-3, 1e-15),
                   "slow": (5.0, 1e-2)})
    text = verdict(held)
    assert text.startswith("On the 2 targets a rod holds (20 tasks), `exact` comes closest "
                           "(median error 1e-16 in 200 ms a task) and `fast` is fastest "
                           "(median error 1e-13 in 0.1 ms a task); `mid` lies between them")
    assert "`slow`" not in text  # off the front of median time and error
    out_of_reach = _frame({"edge": (1.0, 0.07), "kept": (5.0, 0.08)}, stable=False)
    out_of_reach.loc[out_of_reach["label"] == "edge", "holds_margin"] = False
    text = verdict(pd.concat([held, out_of_reach], ignore_index=True))
    assert len(text.split(". On the ")) == 2
    assert text.endswith("`edge` is both closest and fastest: median error 0.07 in 1 s a "
                         "task, 0% of its designs holding the 1% margin; of the solvers whose "
                         "designs all hold the 1% margin, `kept` comes closest (median error "
                         "0.08 in 5 s a task).")


def test_speed_plot_axes_fit_points_at_one_error_and_no_median_hides_another():
    from rodbench.report.figures import speed_vs_error

    frame = _frame({"a": (5.0, 0.076), "b": (5.0, 0.076), "c": (5.0, 0.0761), "d": (2.0, 0.2)})
    palette = {k: (0.1, 0.2, 0.3, 1.0) for k in "abcd"}
    fig = speed_vs_error(frame, palette, "t").figure
    ax = fig.axes[0]
    lo, hi = ax.get_ylim()
    assert 0.01 < lo < 0.076 and 0.2 < hi < 1.0  # not 1e-9 to 1 around points at 0.08
    assert not [line for line in ax.get_lines() if line.get_ydata()[0] in (1e-3, 1e-9)]
    labels = [t.get_text() for t in ax.get_xticklabels() + ax.get_yticklabels()]
    assert not any("times" in t or "×" in t for t in labels)  # plain labels on narrow axes
    fig.canvas.draw()
    markers = {c.get_label(): ax.transData.transform(c.get_offsets()[0])
               for c in ax.collections if c.get_label() in "abcd"}
    centres = np.array(list(markers.values()))
    gaps = [np.hypot(*(p - q)) for i, p in enumerate(centres) for q in centres[:i]]
    assert min(gaps) >= 9.5 * fig.dpi / 72  # one diameter apart: every median shows


def test_an_ecdf_no_task_reaches_is_left_out_with_a_reason():
    from rodbench.report.figures import ecdf

    trace = json.dumps([[1, 0.1, 0.5, 1.0], [100, 1.0, 0.08, 100.0]])
    frame = _frame({"a": (1.0, 0.08)}).assign(trace=trace)
    drawn = ecdf(frame, {"a": (0, 0, 1, 1)}, "t")
    assert drawn.figure is None and "loosest target" in drawn.note


def test_a_gallery_of_a_three_node_rod_draws_its_one_turning_angle_per_solver():
    from rodbench.benchmark.problem import Problem
    from rodbench.model.geometry import turning_to_xy
    from rodbench.report.gallery import gallery

    problem = Problem("f", "three", 0, turning_to_xy(np.array([0.8]), 0.0), 0.5)
    rows = pd.DataFrame({"label": ["a", "b"], "natural": [json.dumps([1.0]), json.dumps([1.1])],
                         "solved": True, "score": [0.1, 0.2], "error": [0.1, 0.2],
                         "clamp": None})
    fig = gallery(problem, rows, {"a": (1, 0, 0, 1), "b": (0, 0, 1, 1)})
    turning = fig.axes[2]
    points = [line for line in turning.get_lines() if line.get_marker() == "o"]
    assert len(points) == 2 and all(len(line.get_xdata()) == 1 for line in points)
    assert len({line.get_xdata()[0] for line in points}) == 2  # side by side, not on top
    assert {t.get_text() for t in turning.texts} >= {"1.000", "1.100"}
    assert not any(ax.get_legend() for ax in fig.axes)  # one legend, outside the panels
    assert fig.legends


def test_anytime_medians_never_rise_when_tasks_start_late():
    """A task whose first point comes late counts as infinitely bad until then."""
    early = [[[1, 1e-3, 1e-1, 1.0], [50, 5e-2, 1e-3, 50.0]]] * 2
    late = [[[40, 4e-2, 5e-1, 40.0], [80, 8e-2, 1e-2, 80.0]]] * 3
    frame = pd.DataFrame({"label": "s", "score": 1e-3, "problem": "p",
                          "trace": [json.dumps(t) for t in early + late]})
    fig = anytime(frame, {"s": (0, 0, 1, 1)}, "t").figure
    for ax in fig.axes[:3]:
        (line,) = ax.get_lines()
        y = line.get_ydata()
        assert y.size and np.all(np.diff(y) <= 0)
        assert y[-1] == pytest.approx(1e-2)


def test_pareto_front_and_run_lengths():
    times = np.array([1.0, 2.0, 0.5, 3.0])
    errors = np.array([1e-3, 1e-6, 1e-2, 1e-6])
    assert list(pareto_front(times, errors)) == [2, 0, 1]
    trace = np.array([[1, 0.1, 1e-1, 0.5], [10, 0.2, 1e-4, 5.0], [100, 0.3, 1e-8, 50.0]])
    evals, seconds, work = run_lengths(trace, np.array([1e-2, 1e-4, 1e-9]))
    assert list(evals) == [10, 10, np.inf] and list(seconds) == [0.2, 0.2, np.inf]
    assert list(work) == [5.0, 5.0, np.inf]


def test_load_results_scores_failures_as_infinite(run_folder):
    frame = load_results(run_folder)
    failed = frame[frame["status"].isin(["error", "timeout"])]
    assert np.isinf(failed["score"]).all() and not failed["solved"].any()
    done = frame[frame["solver"] == "test-exact"]
    assert done["solved"].all() and (done["score"] < 1e-10).all()
    natural = json.loads(done["natural"].iloc[0])
    assert len(natural) == done["n_nodes"].iloc[0] - 2


def test_report_command(run_folder, tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli.main(["report", str(empty)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "holds no results" in err

    small = tmp_path / "small"
    small.mkdir()
    lines = [line for line in (run_folder / "results.jsonl").read_text().splitlines()
             if json.loads(line)["problem"] == "test-a/p0@0"]
    (small / "results.jsonl").write_text("\n".join(lines) + "\n")
    (small / "problems.jsonl").write_text((run_folder / "problems.jsonl").read_text())
    out = tmp_path / "elsewhere"
    assert cli.main(["report", str(small), "-o", str(out)]) == 0
    assert str(out / "index.html") in capsys.readouterr().out
    assert (out / "report.md").exists() and not (small / "report").exists()
    assert all((out / link).is_file() for link in _links(out))


def test_noisy_targets_get_a_table_against_the_clean_target(run_folder):
    from rodbench.report import _tables
    from rodbench.report.tables import Table

    frame = load_results(run_folder)
    assert not frame["has_clean"].any()  # the test problems have no clean target
    tables = [b for b in _tables(frame).blocks if isinstance(b, Table)]
    assert not any(t.name.endswith("-clean") for t in tables)

    # Give every returned design a clean error that reverses the order of the errors; the
    # failed tasks (error, timeout) have none, as in a real run.
    returned = frame["status"].isin(["done", "budget"])
    edited = frame.drop(columns=["has_clean", "clean_score"]).assign(
        clean_error=np.where(returned, 1.0 - frame["error"].fillna(0.0), np.nan)
    )
    noisy = load_results_of(edited)
    assert noisy["has_clean"].all()
    assert np.isinf(noisy.loc[~noisy["solved"], "clean_score"]).all()
    clean = [b for b in _tables(noisy).blocks
             if isinstance(b, Table) and b.name.endswith("-all-clean")]
    assert len(clean) == 1
    best = noisy.groupby("label")["clean_score"].median().idxmin()
    assert clean[0].rows[0][0].text == best


def load_results_of(frame: pd.DataFrame) -> pd.DataFrame:
    """:func:`load_results` applied to an edited frame instead of a run folder."""
    from unittest import mock

    with mock.patch("rodbench.report.data.merge_frames", return_value=frame):
        return load_results("edited")


def test_labels_tell_budget_kinds_and_presets_apart():
    import pandas as pd

    from rodbench.report.data import solver_labels

    frame = pd.DataFrame({
        "solver": ["bottom-up", "bottom-up", "ga", "ga:tuned"],
        "solver_params": ["{}", "{}", "{}", '{"cxpb":0.5}'],
        "budget_evals": [1000, None, None, None],
        "budget_work": [None, 1000.0, 1000.0, 1000.0],
    })
    assert list(solver_labels(frame)) == ["bottom-up@evals", "bottom-up@work", "ga", "ga:tuned"]


def test_a_parameter_a_row_does_not_record_counts_as_the_default():
    """Runs of ``statics`` from before its ``criterion`` and ``margin`` existed are the same
    variant as runs that record their defaults; a parameter set apart from the defaults is
    still told apart."""
    import json

    import pandas as pd

    from rodbench.benchmark.solver import registry
    from rodbench.report.data import solver_labels

    defaults = registry["statics"].parameters
    other = {**defaults, "criterion": "straightest"}
    frame = pd.DataFrame({
        "solver": ["statics"] * 3,
        "solver_params": [json.dumps({"max_iter": defaults["max_iter"]}), json.dumps(defaults),
                          json.dumps(other)],
        "budget_evals": [None] * 3,
        "budget_work": [1000.0] * 3,
    })
    labels = list(solver_labels(frame))
    assert labels[0] == labels[1] == "statics[criterion=least-stress]"
    assert labels[2] == "statics[criterion=straightest]"


def _buckling_ratio() -> float:
    """``dl_over_lgb`` at which an upright 12-node column buckles, by bisection."""
    from rodbench.model.inextensible import solve_static

    lo, hi = 0.05, 1.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        bent = np.abs(solve_static(np.zeros(10), mid, np.pi / 2).turning).max() > 1e-9
        lo, hi = (lo, mid) if bent else (mid, hi)
    return lo


def test_the_margin_column_tells_a_column_near_buckling_from_a_stiff_one():
    from rodbench.benchmark.problem import Problem
    from rodbench.model.geometry import turning_to_xy
    from rodbench.report.data import with_margin

    lo = _buckling_ratio()
    upright = turning_to_xy(np.zeros(10), np.pi / 2)
    problems = {f"c/{name}@0": Problem("c", name, 0, upright, ratio)
                for name, ratio in (("near", 0.998 * lo), ("stiff", 0.5 * lo))}
    frame = pd.DataFrame({"problem": list(problems), "solved": True,
                          "natural": json.dumps([0.0] * 10)})
    assert with_margin(frame, problems)["holds_margin"].tolist() == [False, True]


def test_the_margin_column_checks_a_design_at_the_clamp_it_answered():
    from rodbench.benchmark.problem import Problem
    from rodbench.model.geometry import turning_to_xy
    from rodbench.report.data import with_margin

    upright = turning_to_xy(np.zeros(10), np.pi / 2)
    # upright, the column is about to buckle; clamped horizontally it is a stiff cantilever
    problem = Problem("c", "measured", 0, upright, 0.998 * _buckling_ratio(), clamp_known=False)
    frame = pd.DataFrame({"problem": ["c/measured@0"] * 2, "solved": True,
                          "natural": json.dumps([0.0] * 10),
                          "clamp": [None, json.dumps([0.0, 0.0, 0.0])]})
    assert with_margin(frame, {"c/measured@0": problem})["holds_margin"].tolist() == [False, True]


def test_inline_code_is_html_code_in_the_report(report):
    """Every `x` of the Markdown report is <code>x</code> in the HTML, never a backtick."""
    markdown = (report / "report.md").read_text()
    html = (report / "index.html").read_text()
    spans = set(re.findall(r"`([^`]+)`", markdown))
    assert spans, "the report has no inline code to render"
    assert "`" not in html
    for span in spans:
        assert f"<code>{escape(span)}</code>" in html


def test_inline_html_escapes_then_marks_code():
    assert inline_html("run `a<b` & `c`") == "run <code>a&lt;b</code> &amp; <code>c</code>"
    assert inline_html("no code, a lone ` stays") == "no code, a lone ` stays"
    assert plain_text('`x` "y"') == "x &quot;y&quot;"


@pytest.mark.parametrize("count", [3, 10, 20, 24, 60])
def test_every_label_of_a_report_gets_its_own_colour(count):
    # the committed reference report has 24 solver labels: tab20 alone repeats four
    palette = colors([f"solver-{i:02d}" for i in range(count)])
    assert len(set(palette.values())) == count


def test_the_verdict_compares_solvers_only_on_the_targets_they_all_ran():
    from rodbench.report.verdict import verdict_paragraphs

    everywhere = _frame({"exact": (0.2, 1e-16), "fast": (1e-4, 1e-13)}).assign(family="a")
    # 'fast' does not run on family b, where 'exact' is far off: pooled, 'exact' would look
    # worse than 'fast' overall although it wins on every target both ran
    elsewhere = _frame({"exact": (0.2, 1e-2)}).assign(family="b")
    elsewhere["problem"] = "q" + elsewhere["problem"]
    held, = verdict_paragraphs(pd.concat([everywhere, elsewhere], ignore_index=True))
    first, second = held.split(". On the ")
    assert first.startswith("On the 2 targets a rod holds (family a; 10 tasks), `exact` comes "
                            "closest (median error 1e-16")
    assert second == ("2 targets a rod holds (family b; 5 tasks), only `exact` ran: median "
                      "error 0.01 in 200 ms a task.")


@pytest.mark.slow
def test_designs_are_judged_in_their_own_scene():
    from rodbench.benchmark.suites import make_problem
    from rodbench.model.inextensible import solve_static
    from rodbench.report.data import design_forward

    tip = make_problem("tip-loaded", "mass-00")
    solve = design_forward(tip, None)
    reached = solve(tip.natural, tip.dl_over_lgb, tip.theta0).xy
    # in its scene the true natural shape holds the target; without the tip mass it does not
    assert np.abs(reached - tip.target).max() < 1e-9
    assert np.abs(solve_static(tip.natural, tip.dl_over_lgb, tip.theta0).xy
                  - tip.target).max() > 1e-2
    thick = make_problem("thickness", "smooth-n41")
    assert design_forward(thick, None) is None  # a row without its radii cannot be re-solved
    solve = design_forward(thick, json.dumps(thick.tags["parameters"]))
    natural = np.asarray(thick.tags["natural"], dtype=float) if "natural" in thick.tags \
        else np.zeros(thick.n_nodes - 2)
    xy = solve(natural, thick.dl_over_lgb, thick.theta0).xy
    assert np.abs(xy - thick.target).max() < 1e-9


def test_the_runner_records_a_design_space_answer_with_its_parameters(tmp_path):
    from rodbench.benchmark.suites import make_problem
    from rodbench.report.data import with_margin

    problem = make_problem("thickness", "smooth-n41")
    run_tasks(make_tasks([problem], ["statics"], seeds=1), tmp_path, workers=1, quiet=True)
    frame = load_results(tmp_path)
    parameters = json.loads(frame["parameters"].iloc[0])
    assert np.allclose(parameters, problem.tags["parameters"], rtol=1e-6)
    assert bool(frame["margin_holds"].iloc[0])  # the worker judged it in its own scene
    marked = with_margin(frame, {frame["problem"].iloc[0]: problem})
    assert marked["holds_margin"].iloc[0] == 1.0  # a stiff rod, judged in its own scene
    old = frame.assign(margin=np.nan, margin_holds=pd.NA, margin_deviation=np.nan)
    assert with_margin(old, {frame["problem"].iloc[0]: problem})["holds_margin"].iloc[0] == 1.0
    unrecorded = with_margin(old.assign(parameters=None), {frame["problem"].iloc[0]: problem})
    assert np.isnan(unrecorded["holds_margin"].iloc[0])


def test_a_worker_row_records_the_margin_of_its_design(run_folder):
    from rodbench.defaults import MARGIN

    frame = load_results(run_folder)
    tested = frame[frame["status"].isin(["done", "budget"])]
    untested = frame[~frame["status"].isin(["done", "budget"])]
    assert len(tested) and len(untested)
    assert (tested["margin"] == MARGIN).all()
    assert tested["margin_holds"].notna().all()
    solved = tested[tested["solved"]]
    # the test problems are stiff cantilevers: every solved design holds, near its own shape
    assert solved["margin_holds"].all()
    assert (solved["margin_deviation"] < 0.02).all()
    assert untested[["margin", "margin_holds", "margin_deviation"]].isna().all().all()


def test_the_report_reads_recorded_margins_without_solving(run_folder, tmp_path, monkeypatch):
    import rodbench.report.data as data

    def no_solve(*args, **kwargs):
        raise AssertionError("the report solved a design whose margin the row records")

    monkeypatch.setattr(data, "design_margin", no_solve)
    frame = load_results(run_folder)
    marked = data.with_margin(frame, merge_problems(run_folder))
    expected = np.where(frame["solved"], frame["margin_holds"].fillna(False).astype(float), 0.0)
    assert marked["holds_margin"].tolist() == expected.tolist()
    assert build_report(run_folder, out=tmp_path) == tmp_path / "index.html"


def test_a_row_written_before_the_margin_columns_is_solved_again(run_folder, monkeypatch):
    import rodbench.report.data as data

    calls = []

    def counted(*args, **kwargs):
        calls.append(args)
        return design_margin(*args, **kwargs)

    monkeypatch.setattr(data, "design_margin", counted)
    frame = load_results(run_folder)
    old = frame.assign(margin=np.nan, margin_holds=pd.NA, margin_deviation=np.nan)
    again = data.with_margin(old, merge_problems(run_folder))["holds_margin"]
    recorded = data.with_margin(frame, merge_problems(run_folder))["holds_margin"]
    assert len(calls) == int(frame["solved"].sum()) > 0  # one check per solved design
    assert again.tolist() == recorded.tolist()  # the fallback agrees with the worker
    # a row tested for another margin than today's is solved again too
    calls.clear()
    data.with_margin(frame.assign(margin=0.05), merge_problems(run_folder))
    assert len(calls) == int(frame["solved"].sum())


def test_the_worker_judges_the_margin_in_the_problems_scene(tmp_path):
    from rodbench.benchmark.suites import make_problem

    tip = make_problem("tip-loaded", "mass-00")
    run_tasks(make_tasks([tip], ["statics"], seeds=1), tmp_path, workers=1, quiet=True)
    row = load_results(tmp_path).iloc[0]
    check = design_margin(tip, np.asarray(json.loads(row["natural"])), tip.theta0)
    assert check.perturbed and bool(row["margin_holds"]) == check.holds
    assert row["margin_deviation"] == pytest.approx(check.deviation, rel=1e-9)
