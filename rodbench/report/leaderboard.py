"""The leaderboards the report opens with: per kind of target, every solver's median error and
time with bootstrap 95% intervals, the closest, the fastest and the front between them.

The interval of a median is the percentile bootstrap over the solver's tasks:
:data:`BOOTSTRAP_RESAMPLES` resamples with replacement, drawn with the fixed seed
:data:`BOOTSTRAP_SEED` (so a report is the same every time it is built), the 2.5% and 97.5%
quantiles of the resampled medians (the lower and higher order statistic, so an infinite
error, a failed task, stays infinite instead of becoming NaN). The front is the Pareto front
of the solvers' median time and error (:func:`~rodbench.report.figures.pareto_front`): no
solver on it is both closer and faster than another.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from rodbench.report.figures import pareto_front
from rodbench.report.kinds import TargetKind
from rodbench.report.tables import Cell, Table
from rodbench.report.units import time_label, unit_symbol

BOOTSTRAP_RESAMPLES = 2000
"""Bootstrap resamples of each median."""
BOOTSTRAP_SEED = 0
"""Seed of the bootstrap's generator."""
LEVEL = 0.95
"""Coverage of the intervals."""


def median_interval(values: np.ndarray, rng: np.random.Generator) -> tuple[float, float, float]:
    """The median of ``values`` (NaN left out) and its percentile-bootstrap interval."""
    values = np.asarray(values, dtype=float)
    values = values[~np.isnan(values)]
    if values.size == 0:
        return math.nan, math.nan, math.nan
    resampled = np.median(values[rng.integers(0, values.size, (BOOTSTRAP_RESAMPLES,
                                                                values.size))], axis=1)
    tail = (1.0 - LEVEL) / 2.0
    low = float(np.quantile(resampled, tail, method="lower"))
    high = float(np.quantile(resampled, 1.0 - tail, method="higher"))
    return float(np.median(values)), low, high


def _sci(x: float) -> str:
    return f"{x:.2e}" if math.isfinite(x) else "inf" if x == math.inf else "—"


def _time(x: float) -> str:
    return f"{x:.3g}" if math.isfinite(x) else "—"


def _interval(low: float, high: float, text) -> str:
    return f"[{text(low)}, {text(high)}]"


def medians_with_intervals(kind: TargetKind) -> pd.DataFrame:
    """Per solver of ``kind``: tasks, share solved, median error and time and their
    intervals, sorted by median error, then time."""
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    records = []
    for label, rows in kind.rows.groupby("label", sort=True):
        error = median_interval(rows[kind.score].to_numpy(float), rng)
        time = median_interval(rows["wall_time_s"].to_numpy(float), rng)
        records.append({"label": str(label), "tasks": len(rows),
                        "solved": float(np.isfinite(rows[kind.score].to_numpy(float)).mean()),
                        "error": error[0], "error_low": error[1], "error_high": error[2],
                        "time": time[0], "time_low": time[1], "time_high": time[2]})
    table = pd.DataFrame.from_records(records)
    return table.sort_values(["error", "time", "label"], kind="stable").reset_index(drop=True)


def front_of(medians: pd.DataFrame) -> list[str]:
    """The solvers on the front of median time and error, fastest first."""
    finite = medians[np.isfinite(medians["error"]) & np.isfinite(medians["time"])]
    return [finite["label"].iloc[i] for i in pareto_front(finite["time"].to_numpy(),
                                                          finite["error"].to_numpy())]


def leaderboard(kind: TargetKind) -> Table:
    """The leaderboard table of one kind of target."""
    medians = medians_with_intervals(kind)
    front = front_of(medians)
    closest, fastest = (front[-1], front[0]) if front else (None, None)
    rows = []
    for m in medians.itertuples():
        role = ", ".join(r for r, who in (("closest", closest), ("fastest", fastest))
                         if who == m.label)
        rows.append((
            Cell(f"`{m.label}`", m.label in (closest, fastest)),
            Cell(str(m.tasks)), Cell(f"{100 * m.solved:.0f}%"),
            Cell(_sci(m.error), m.label == closest),
            Cell(_interval(m.error_low, m.error_high, _sci)),
            Cell(_time(m.time), m.label == fastest),
            Cell(_interval(m.time_low, m.time_high, _time)),
            Cell(role or ("front" if m.label in front else "")),
        ))
    n = kind.rows["problem"].nunique()
    families = sorted(kind.rows["family"].unique())
    if front:
        summary = (f"Closest: `{closest}`; fastest on the front: `{fastest}`; the front of "
                   f"median time and error, fastest first: "
                   f"{', '.join(f'`{f}`' for f in front)}.")
    else:
        summary = "No solver has a finite median error here."
    note = (f"{n} problems of {'family' if len(families) == 1 else 'families'} "
            f"{', '.join(families)}, solvers by median error. {summary} Brackets: "
            f"bootstrap {LEVEL:.0%} intervals of the medians ({BOOTSTRAP_RESAMPLES} "
            f"resamples of each solver's tasks, seed {BOOTSTRAP_SEED}). Times in "
            f"{unit_symbol()}.")
    return Table(f"leaderboard-{kind.stem}", f"Leaderboard: {kind.title}",
                 ("Solver", "Tasks", "Solved", "Median error", "Error 95% interval",
                  f"Median {time_label('time')}", "Time 95% interval", "Front"),
                 tuple(rows), note)

