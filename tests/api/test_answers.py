"""Answers that say what they are: the reach rule, strict JSON, the exit status of a miss, the
answer written where the budget ends first, and a command line that answers without the model.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from dataclasses import replace

import numpy as np
import pytest

import rodbench
from rodbench.api.shapes import load_shape
from rodbench.defaults import DESIGN_MAX_NODES
from rodbench.inverse.reach import EXACT_TOLERANCE, given_precision, reach_tolerance, reaches
from rodbench.model.geometry import read_shape_csv, turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import error_eq7
from rodbench.pipeline.designability import target_reach
from rodbench.pipeline.options import SOLVER_TIME_FLOOR_S, design_options, remaining_time
from rodbench.pipeline.steps import CONTACT_HEADLINE
from rodbench.pipeline.verdict import HEADLINE_CHARS, written_words

HOOK = solve_static(0.3 * np.sin(np.linspace(0.0, 3.0, 40)), 0.15, 0.4).xy * 0.005
"""A hook in metres: 42 nodes 5 mm apart, 0.205 m long."""


def _written(path, xy: np.ndarray, decimals: int) -> None:
    with open(path, "w") as handle:
        handle.write("x,y\n")
        handle.writelines(f"{x:.{decimals}f},{y:.{decimals}f}\n" for x, y in xy)


def _strict(text: str) -> dict:
    def refuse(constant: str) -> None:
        raise ValueError(f"not strict JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


# -- the reach rule ----------------------------------------------------------------------
def test_the_precision_of_the_numbers_given(tmp_path):
    _written(tmp_path / "nine.csv", HOOK, 9)
    assert given_precision(read_shape_csv(tmp_path / "nine.csv")) == pytest.approx(5e-10)
    _written(tmp_path / "four.csv", HOOK, 4)
    assert given_precision(read_shape_csv(tmp_path / "four.csv")) == pytest.approx(5e-5)
    # a computed array: float64's round-off of its largest number
    assert given_precision(HOOK) <= 4 * np.finfo(float).eps * np.abs(HOOK).max()


def test_a_2_6e_9_m_miss_on_a_target_given_to_1e_9_m_is_reached(tmp_path):
    _written(tmp_path / "nine.csv", HOOK, 9)
    target = read_shape_csv(tmp_path / "nine.csv")
    length = float(np.hypot(*np.diff(target, axis=0).T).sum())
    normal = np.array([0.0, 1.0])
    s = np.linspace(0.0, 1.0, target.shape[0])[:, None]
    for tip_miss, given, expected in ((2.6e-9, target, True), (2.6e-7, target, False),
                                      (2.6e-9, HOOK, False)):
        deformed = given + tip_miss * s * normal  # the miss grows to the free end
        tolerance = reach_tolerance(EXACT_TOLERANCE, given_precision(given), given.shape[0],
                                    length)
        assert reaches(error_eq7(deformed, given), tolerance) is expected, (tip_miss, expected)
    assert not reaches(0.0, 1.0, converged=False)


def test_design_and_designable_take_the_rule_of_the_numbers_given(tmp_path):
    _written(tmp_path / "nine.csv", HOOK, 9)
    result = rodbench.design(tmp_path / "nine.csv", dl_over_lgb=0.15)
    rule = reach_tolerance(EXACT_TOLERANCE, 5e-10, result.n_nodes, result.length)
    assert result.tolerance == pytest.approx(rule, rel=1e-9) and rule > EXACT_TOLERANCE
    assert result.reached and result.verdict.split("\n")[0] == CONTACT_HEADLINE
    assert len(CONTACT_HEADLINE) <= HEADLINE_CHARS
    answer = rodbench.designable(tmp_path / "nine.csv")
    shape = load_shape(tmp_path / "nine.csv")
    assert answer.reach_tolerance == target_reach(shape) > EXACT_TOLERANCE
    assert _strict(json.dumps(answer.to_dict()))["reach_tolerance"] == answer.reach_tolerance
    plotted = [line for line in answer.plot().axes[0].lines
               if line.get_label() == "reached (eq. 7 tolerance)"]
    assert plotted[0].get_ydata()[0] == answer.reach_tolerance


# -- strict JSON and the exit status ---------------------------------------------------------
def test_a_held_design_prints_strict_json_and_a_hit_exits_0(tmp_path, run_cli):
    natural = turning_to_xy(0.15 * np.sin(np.linspace(0.0, 3.0, 38)), theta0=0.4, dl=0.01)
    far = [float(v) for v in natural[0] + np.array([0.7, -0.3]) * 0.39]
    write_shape_csv(tmp_path / "n.csv", natural)
    status, _, _ = run_cli("forward", tmp_path / "n.csv", "-o", tmp_path / "d.csv",
                           "--dl-over-lgb", 0.05, "--far-end", f"{far[0]!r},{far[1]!r}")
    assert status == 0
    status, out, _ = run_cli("design", tmp_path / "d.csv", "-o", tmp_path / "x.csv",
                             "--dl-over-lgb", 0.05, "--far-end", f"{far[0]!r},{far[1]!r}",
                             "--json")
    summary = _strict(out)  # the closed form's smallest pivot is NaN for a held rod: null
    assert summary["closed_form"]["smallest_pivot"] is None
    assert status == (0 if summary["reached"] else 5)


def test_a_miss_exits_5_and_still_writes_and_prints(tmp_path, run_cli):
    write_shape_csv(tmp_path / "curl.csv", 0.01 * turning_to_xy(np.full(6, 0.25)))
    status, out, err = run_cli("design", tmp_path / "curl.csv", "-o", tmp_path / "n.csv",
                               "--dl-over-lgb", 0.6, "--budget-evals", 100, "--json")
    assert status == 5 and _strict(out)["reached"] is False
    assert read_shape_csv(tmp_path / "n.csv").shape == (8, 2) and "no rod can hold it" in err


# -- budgets -------------------------------------------------------------------------------
def test_the_time_limit_is_the_whole_designs():
    options = design_options("auto", None, 0.01, None, None, 10.0, 0)
    assert remaining_time(options).time_limit <= 10.0
    late = replace(options, started=time.perf_counter() - 60.0)
    assert remaining_time(late).time_limit == SOLVER_TIME_FLOOR_S
    unlimited = design_options("auto", None, 0.01, 100, None, None, 0)
    assert remaining_time(unlimited).time_limit is None


def test_the_message_names_the_answer_written():
    straight = np.zeros(5)
    bent = np.full(5, 0.1)
    assert "straight rod" in written_words(False, straight, 0, "closest-stable", "")
    assert "closed-form design" in written_words(
        False, bent, 0, "gauss-newton", "time limit spent; the closed-form design answered instead")
    assert written_words(False, bent, 0, "statics", "") == (
        "wrote the statics design, which no search refined")
    assert written_words(False, bent, 9, "gauss-newton", "") == "wrote the closest design found"
    assert written_words(True, straight, 0, "gauss-newton", "") == "wrote the design"


def test_a_design_of_more_nodes_than_a_design_takes_is_refused(tmp_path, run_cli):
    write_shape_csv(tmp_path / "hook.csv", HOOK)
    status, out, err = run_cli("design", tmp_path / "hook.csv", "-o", tmp_path / "n.csv",
                               "--dl-over-lgb", 0.001, "--resample", DESIGN_MAX_NODES + 1)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert f"at most {DESIGN_MAX_NODES}" in err


# -- a quick command line ----------------------------------------------------------------------
@pytest.mark.parametrize("argv", [["--help"], ["design", "missing.csv", "-o", "x.csv",
                                               "--dl-over-lgb", "0.1"]])
def test_help_and_a_refusal_import_neither_numba_nor_scipy(argv, tmp_path):
    code = ("import sys\nfrom rodbench.cli import main\n"
            "try:\n    status = main(sys.argv[1:])\nexcept SystemExit as exc:\n"
            "    status = exc.code\n"
            "heavy = sorted({m.split('.')[0] for m in sys.modules} & {'numba', 'scipy'})\n"
            "print(status, heavy, file=sys.stderr)\n")
    done = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True,
                          cwd=tmp_path, check=False)
    status, heavy = done.stderr.strip().splitlines()[-1].split(" ", 1)
    assert heavy == "[]" and int(status) in (0, 2), done.stderr
    if argv[0] == "design":
        assert "missing.csv: no such file" in done.stderr


def test_the_package_imports_its_names_when_asked():
    assert set(rodbench.__all__) == {*rodbench._EXPORTS, "__version__"}
    assert all(callable(getattr(rodbench, name)) or name == "interop"
               for name in rodbench._EXPORTS)
    assert math.isfinite(rodbench.error_eq7(HOOK, HOOK))
