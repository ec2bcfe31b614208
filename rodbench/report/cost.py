"""The report's budget-and-cost table: what each solver was given, what it spent, and where
its time went (forward solves or the solver's own work, e.g. an Optuna sampler)."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd

from rodbench.report.data import order
from rodbench.report.tables import Cell, Table

COST_HEADER = (
    "Solver", "Tasks", "Budget", "Budget spent", "Median evaluations", "Median work",
    "Median time (s)", "Median forward time (s)", "Median solver time (s)",
    "Solver share of time",
)


def _budget_text(rows: pd.DataFrame) -> str:
    """The budgets of a solver's rows, e.g. ``1e+05 work, 30 s``; several are joined by ``/``."""
    texts = set()
    for evals, work, limit in zip(rows["budget_evals"], rows["budget_work"],
                                  rows["time_limit_s"], strict=True):
        parts = []
        if pd.notna(evals):
            parts.append(f"{float(evals):.3g} evals")
        if pd.notna(work):
            parts.append(f"{float(work):.3g} work")
        if pd.notna(limit):
            parts.append(f"{float(limit):g} s")
        texts.add(", ".join(parts) or "none")
    return " / ".join(sorted(texts))


def _median(values: pd.Series) -> float:
    array = values.to_numpy(dtype=float, na_value=np.nan)
    return float(np.nanmedian(array)) if np.isfinite(array).any() else math.nan


def _number(x: float, digits: str = ".3g") -> str:
    return "—" if not math.isfinite(x) else format(x, digits)


def tuning_notes(frame: pd.DataFrame) -> list[str]:
    """One sentence per tuned preset in the rows: its solver, tuning suite, trials, budget."""
    notes = []
    for label, text in sorted({(lb, p) for lb, p in zip(frame["label"], frame["preset"],
                                                          strict=True) if isinstance(p, str)}):
        preset = json.loads(text)
        tuning = preset.get("tuning", {})
        notes.append(
            f"`{label}`: tuned by `rodbench tune` on suite {tuning.get('suite')} "
            f"({tuning.get('n_problems')} problems), {tuning.get('trials')} Optuna trials of "
            f"{tuning.get('budget')} each, {tuning.get('seconds', math.nan):.0f} s in all; "
            f"parameters {json.dumps(preset.get('params', {}), sort_keys=True)}."
        )
    return notes


def cost_table(frame: pd.DataFrame, name: str, title: str) -> Table:
    """Per solver: its budget, the share of tasks that spent it, the median evaluations, work
    (full-rod solves) and wall time, and how the time splits between forward solves and the
    solver's own work (a sampler that costs milliseconds a trial shows here)."""
    rows = []
    for label in order(frame):
        mine = frame[frame["label"] == label]
        wall = _median(mine["wall_time_s"])
        forward = _median(mine["forward_time_s"])
        solver = _median(mine["solver_time_s"])
        total = mine["wall_time_s"].sum()
        share = mine["solver_time_s"].sum() / total if total > 0 else math.nan
        rows.append((
            Cell(label),
            Cell(str(len(mine))),
            Cell(_budget_text(mine)),
            Cell(f"{(mine['status'] == 'budget').mean():.0%}"),
            Cell(_number(_median(mine["n_evals"]), ".4g")),
            Cell(_number(_median(mine["work"]), ".4g")),
            Cell(_number(wall)),
            Cell(_number(forward)),
            Cell(_number(solver)),
            Cell("—" if not math.isfinite(share) else f"{share:.0%}"),
        ))
    note = ("Work counts a solve of an n-node (sub-)rod as n/N of a full solve. Solver time is "
            "the wall time outside forward solves: the method's own work (sampling, linear "
            "algebra, bookkeeping). Budget spent: tasks that stopped at their budget.")
    return Table(name, title, COST_HEADER, tuple(rows), note)
