"""Fixed-target and fixed-budget views of the anytime traces, beside the ECDFs.

Fixed target: the expected running time of COCO (Hansen et al., "COCO: performance
assessment", 2016, its ERT or aRT). For a target error ``t`` and the ``n`` tasks of a solver,

    ERT(t) = (sum over tasks of the cost until the trace first reached t, or the task's whole
              cost where it never did) / (number of tasks that reached t),

infinite where none did. The cost is counted in forward solves (``n_evals``) and in seconds;
a task that failed before it returned counts the cost its trace recorded.

Fixed budget: the median over tasks of the best error a trace had reached within a budget of
work (full-rod solves: the measure most runs are bounded by; forward solves for rows without
a work record), infinite for a task with nothing evaluated by then.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from rodbench.report.data import TRACE_ERROR, TRACE_EVALS, TRACE_SECONDS, TRACE_WORK, traces
from rodbench.report.kinds import TargetKind
from rodbench.report.tables import Cell, Table
from rodbench.report.units import unit_symbol

ERT_TARGETS = (1e-3, 1e-6, 1e-9)
"""Targets of the ERT tables."""
FIXED_BUDGETS = (10.0, 100.0, 1000.0, 10000.0)
"""Work budgets (full-rod solves) of the fixed-budget tables."""


def expected_running_time(runs: list[np.ndarray], costs: np.ndarray, column: int,
                          target: float) -> tuple[float, int]:
    """COCO's ERT of ``target`` over the runs' traces (module docstring) in the trace column
    ``column``, where ``costs`` is each run's whole cost in that column; and the number of
    runs that reached the target."""
    total, successes = 0.0, 0
    for trace, cost in zip(runs, costs, strict=True):
        hit = np.flatnonzero(trace[:, TRACE_ERROR] <= target) if len(trace) else []
        if len(hit):
            total += float(trace[hit[0], column])
            successes += 1
        else:
            total += float(cost) if math.isfinite(cost) else 0.0
    return (total / successes if successes else math.inf), successes


def _whole_cost(trace: np.ndarray, recorded: float, column: int) -> float:
    last = float(trace[-1, column]) if len(trace) else 0.0
    return max(recorded, last) if math.isfinite(recorded) else last


def best_within(trace: np.ndarray, budget: float) -> float:
    """The best error a trace reached within ``budget`` work (forward solves where its work is
    not recorded); infinite before its first point."""
    if not len(trace):
        return math.inf
    spent = trace[:, TRACE_WORK]
    if np.isnan(spent).any():
        spent = trace[:, TRACE_EVALS]
    within = trace[spent <= budget, TRACE_ERROR]
    return float(within.min()) if within.size else math.inf


def _cost_columns(rows: pd.DataFrame, runs: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    evals = np.array([_whole_cost(t, float(e) if pd.notna(e) else math.nan, TRACE_EVALS)
                      for t, e in zip(runs, rows["n_evals"], strict=True)])
    seconds = np.array([_whole_cost(t, float(s) if pd.notna(s) else math.nan, TRACE_SECONDS)
                        for t, s in zip(runs, rows["wall_time_s"], strict=True)])
    return evals, seconds


def _number(x: float) -> str:
    return f"{x:.3g}" if math.isfinite(x) else "inf"


def ert_table(kind: TargetKind) -> Table:
    """ERT in forward solves and in seconds at :data:`ERT_TARGETS`, per solver of ``kind``,
    with the tasks that reached each target."""
    body = []
    for label, rows in kind.rows.groupby("label", sort=True):
        runs = traces(rows)
        evals, seconds = _cost_columns(rows, runs)
        cells = [Cell(f"`{label}`"), Cell(str(len(rows)))]
        for target in ERT_TARGETS:
            by_evals, hits = expected_running_time(runs, evals, TRACE_EVALS, target)
            by_time, _ = expected_running_time(runs, seconds, TRACE_SECONDS, target)
            cells.append(Cell(f"{_number(by_evals)} / {_number(by_time)} ({hits}/{len(rows)})"))
        body.append(tuple(cells))
    header = ("Solver", "Tasks", *(f"ERT ≤ {t:.0e}: solves / {unit_symbol()} (reached)"
                                   for t in ERT_TARGETS))
    note = ("Expected running time as COCO defines it: the cost of every task until its trace "
            "first reached the target, or its whole cost where it never did, summed and "
            "divided by the tasks that reached it (inf: none did). Scored against the target "
            "the solver saw.")
    return Table(f"ert-{kind.stem}", f"Fixed target (ERT): {kind.title}", header,
                 tuple(body), note)


def fixed_budget_table(kind: TargetKind) -> Table:
    """Median best error within each of :data:`FIXED_BUDGETS` work, and at the end, per
    solver of ``kind``."""
    body = []
    for label, rows in kind.rows.groupby("label", sort=True):
        runs = traces(rows)
        cells = [Cell(f"`{label}`"), Cell(str(len(rows)))]
        for budget in (*FIXED_BUDGETS, math.inf):
            best = np.array([best_within(t, budget) for t in runs])
            cells.append(Cell(f"{np.median(best):.2e}" if best.size else "—"))
        body.append(tuple(cells))
    header = ("Solver", "Tasks", *(f"Within {b:g} work" for b in FIXED_BUDGETS), "At the end")
    note = ("Median over tasks of the best error so far (eq. 7, plus 1 for an unstable or "
            "unconverged shape) within a budget of work in full-rod solves (forward solves "
            "for rows without a work record); inf: nothing evaluated by then.")
    return Table(f"fixed-budget-{kind.stem}", f"Fixed budget: {kind.title}", header,
                 tuple(body), note)
