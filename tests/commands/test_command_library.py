"""The library functions the commands call, and the one output option of the commands.

``list``, ``show``, ``run`` and ``tune`` print what :func:`rodbench.list_families` (and the
other listings), :func:`rodbench.problem_figure`, :func:`rodbench.run_suite` and
:func:`rodbench.tune_preset` return; ``bench`` registers a sub-command per row of the studies'
table. Every command that writes takes ``-o/--output``; ``--out`` still works where it did.
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest
from runner_helpers import make_problems, plugin_solvers

import rodbench
from rodbench import cli
from rodbench.benchmark import tuning
from rodbench.benchmark.family import get_family
from rodbench.benchmark.solver import registry
from rodbench.benchmark.suites import SUITES, family_names, get_problem
from rodbench.cli import _Parser
from rodbench.commands import bench
from rodbench.errors import InputError
from rodbench.runner import suite_run
from rodbench.runner.store import load_rows
from rodbench.studies.study import Option, Study
from rodbench.studies.table import STUDIES


# -- list ------------------------------------------------------------------------------
def test_the_listings_are_the_registered_families_suites_and_instances():
    families = rodbench.list_families()
    assert [f.name for f in families] == family_names()
    for entry in families:
        family = get_family(entry.name)
        assert entry.n_instances == len(family.instances())
        assert entry.description == family.description
    assert [s.label for s in rodbench.list_suites()] == [s.label for s in SUITES.values()]
    instances = rodbench.list_instances("infeasible")
    assert [i.name for i in instances] == [
        f"infeasible/{name}" for name in get_family("infeasible").instances()]
    first = get_problem(instances[0].name)
    assert instances[0].n_nodes == first.n_nodes
    assert instances[0].description == first.description
    with pytest.raises(InputError, match="nope"):
        rodbench.list_instances("nope")


def test_the_solver_listing_is_the_registry_then_its_namespaces():
    entries = {entry.name: entry for entry in rodbench.list_solvers()}
    for name in registry:
        cls = registry[name]
        entry = entries.pop(name)
        assert entry.family == cls.family and entry.parameters == cls.parameters
        assert entry.available == cls.available() and entry.names is None
    assert set(entries) == {f"{prefix}:NAME" for prefix in registry.namespaces}
    for prefix, base in registry.namespaces.items():
        assert entries[f"{prefix}:NAME"].names == base.names


# -- show ------------------------------------------------------------------------------
def test_problem_figure_draws_the_target_the_truth_and_the_clean_target():
    problem = get_problem("noisy/smooth-sparse")
    figure = rodbench.problem_figure(problem)
    (ax,) = figure.axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert {"target (deformed)", "true natural (undeformed)", "clean target",
            "clamped edge"} <= set(lines)
    np.testing.assert_array_equal(lines["target (deformed)"].get_xydata(), problem.target)
    np.testing.assert_array_equal(lines["clean target"].get_xydata(), problem.clean_target)
    assert ax.get_title().startswith(f"{problem.name}@{problem.seed}: N = {problem.n_nodes}")


def test_show_into_a_folder_that_does_not_exist_is_one_sentence(tmp_path, capsys):
    path = tmp_path / "missing" / "p.png"
    assert cli.main(["show", "hard/soft-1", "-o", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("rodbench show: error: -o ")
    assert "Traceback" not in err


# -- run -------------------------------------------------------------------------------
@pytest.fixture
def test_suite(monkeypatch):
    """The runner tests' solvers registered, and two small problems as every suite."""
    monkeypatch.setattr(suite_run, "load_suite", lambda name: make_problems(2))
    with plugin_solvers():
        yield


def test_run_suite_runs_the_tasks_of_a_suite_and_resumes(tmp_path, test_suite):
    out = tmp_path / "run"
    summary = rodbench.run_suite("smoke", ["test-exact"], out, seeds=1, workers=1)
    assert (summary.n_tasks, summary.n_run, summary.counts) == (2, 2, {"done": 2})
    rows = load_rows(out)
    assert {row["suite"] for row in rows} == {SUITES["smoke"].label}
    assert {row["budget_work"] for row in rows} == {rodbench.defaults.BUDGET_WORK}
    again = rodbench.run_suite("smoke", ["test-exact"], out, seeds=1, workers=1)
    assert (again.n_run, again.n_skipped) == (0, 2) and len(load_rows(out)) == 2


def test_run_suite_refuses_an_unknown_solver_before_it_runs(tmp_path, test_suite):
    with pytest.raises(InputError, match="no solver named nope; known solvers: "):
        rodbench.run_suite("smoke", ["test-exact", "nope"], tmp_path / "run")
    with pytest.raises(InputError, match="no solver to run"):
        rodbench.run_suite("smoke", [], tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_run_writes_where_either_spelling_says(tmp_path, test_suite, capsys):
    for spelling in ("-o", "--out"):
        out = tmp_path / spelling.strip("-")
        argv = ["run", "--solvers", "test-exact", "--seeds", "1", "--workers", "1", "--quiet",
                spelling, str(out)]
        assert cli.main(argv) == 0
        assert len(load_rows(out)) == 2
    capsys.readouterr()


# -- tune ------------------------------------------------------------------------------
def test_tune_preset_saves_the_best_parameters_and_warns_on_a_test_suite(tmp_path,
                                                                       monkeypatch):
    monkeypatch.setattr(tuning, "load_suite", lambda name: make_problems(1))
    said: list[str] = []
    tuned = rodbench.tune_preset("ga", "smoke", name="quick", trials=2, budget_evals=40,
                                 presets=tmp_path, warn=said.append)
    assert said == ["suite smoke is a test suite; a preset tuned on it is not a fair test "
                    "there."]
    assert tuned.path == tmp_path / "ga.quick.json" and tuned.label == "ga:quick"
    record = json.loads(tuned.path.read_text())
    assert record["params"] == tuned.result.params
    assert set(record["params"]) == set(registry["ga"].search_space)
    assert record["tuning"]["budget"] == tuned.budget == "40 evals, 10 s"
    assert record["tuning"]["trials"] == tuned.result.trials == 2
    assert tuned.n_problems == record["tuning"]["n_problems"] == 1
    assert tuned.result.score <= tuned.result.default_score
    with pytest.warns(UserWarning, match="is a test suite"):
        rodbench.tune_preset("ga", "smoke", name="again", trials=1, budget_evals=20,
                             presets=tmp_path)


def test_tune_preset_checks_its_input_before_it_tunes(tmp_path):
    for kwargs, message in [({"name": "no-dash"}, "a preset name is letters, digits and _"),
                            ({"budget_evals": 0}, "budget_evals"),
                            ({"suite": "nope"}, "no suite named 'nope'")]:
        with pytest.raises(InputError, match=message):
            rodbench.tune_preset("ga", presets=tmp_path, **kwargs)
    with pytest.raises(InputError, match="no solver named"):
        rodbench.tune_preset("nope", presets=tmp_path)
    assert not list(tmp_path.iterdir())


# -- bench -----------------------------------------------------------------------------
def test_bench_has_one_sub_command_per_study_in_the_tables_order():
    parser = cli.build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    (benches,) = [a for a in sub.choices["bench"]._actions
                  if isinstance(a, argparse._SubParsersAction)]
    assert list(benches.choices) == [study.name for study in STUDIES]
    assert len({study.name for study in STUDIES}) == len(STUDIES)


def test_a_study_gets_its_options_quick_and_the_folder_and_its_summary_is_printed(
        tmp_path, capsys):
    calls = []

    def run(*, draws, loud, quick, out):
        calls.append({"draws": draws, "loud": loud, "quick": quick, "out": out})
        return {"markdown": "| a |", "files": [f"{out}/toy.md", f"{out}/toy.json"]}

    study = Study("toy", "a toy", "A toy study.", run, (
        Option("--draws", "draws", type=int, default=8, metavar="D"),
        Option("--loud", "louder", switch=True),
    ))
    parser = _Parser(prog="rodbench")
    benches = parser.add_subparsers(dest="benchmark", parser_class=_Parser)
    bench._register_study(benches, study)
    for argv, expected in [
        (["toy", "--quick", "-o", str(tmp_path)], {"draws": 8, "loud": False, "quick": True}),
        (["toy", "--draws", "3", "--loud", "--output", str(tmp_path)],
         {"draws": 3, "loud": True, "quick": False}),
        (["toy", "--out", str(tmp_path)], {"draws": 8, "loud": False, "quick": False}),
    ]:
        args = parser.parse_args(argv)
        assert args.func(args) == 0
        assert calls.pop() == {**expected, "out": str(tmp_path)}
        assert capsys.readouterr().out == f"| a |\n\nwrote {tmp_path}/toy.md, {tmp_path}/toy.json\n"


def test_a_report_folder_that_cannot_be_made_is_one_sentence_before_the_study_runs(
        tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert cli.main(["bench", "spaces", "--quick", "-o", str(blocker / "bench")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "cannot write to it" in err
    assert "Traceback" not in err


# -- the output option -----------------------------------------------------------------
WRITERS = {
    "run": ["run"],
    "report": ["report", "DIR"],
    "design": ["design", "t.csv", "--dl-over-lgb", "0.1"],
    "forward": ["forward", "n.csv", "--dl-over-lgb", "0.1"],
    "show": ["show", "hard/soft-1"],
    "paper": ["paper"],
    **{f"bench {study.name}": ["bench", study.name] for study in STUDIES},
}
"""Every command that writes, with the other arguments it needs to parse."""
OLD_SPELLING = {"run", "paper", *(name for name in WRITERS if name.startswith("bench "))}
"""The commands that spelt the output option ``--out`` (still accepted, hidden)."""


@pytest.mark.parametrize("command", list(WRITERS))
def test_every_command_that_writes_takes_o_and_output(command, capsys):
    parser = cli.build_parser()
    spellings = ["-o", "--output", *(["--out"] if command in OLD_SPELLING else [])]
    for spelling in spellings:
        args = parser.parse_args([*WRITERS[command], spelling, "somewhere"])
        assert args.output == "somewhere", spelling
    with pytest.raises(SystemExit):
        parser.parse_args([*WRITERS[command], "--help"])
    shown = capsys.readouterr().out
    assert "-o " in shown and "--output" in shown and "--out " not in shown
