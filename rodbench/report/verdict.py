"""The verdict the report opens with: per kind of target, which solver comes closest, which is
fastest, and at what cost, read off the Pareto front of the solvers' median time and error.

The kinds are targets a rod holds, targets no rod holds (the problem's ``stable_target``),
targets whose feasibility is not recorded, and measured targets scored against their clean
shape (``has_clean``). One sentence each, for the kinds the results hold. Medians are compared
only between solvers that ran on the same targets: where solvers ran on different targets of a
kind (a report of several run folders, or solvers that claim only some scenes or design
spaces), the kind's targets are split by the set of solvers that ran on them, one sentence per
set, naming its families.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pandas as pd

from rodbench.defaults import MARGIN
from rodbench.report.data import order
from rodbench.report.figures import pareto_front
from rodbench.report.units import time_unit

Kind = tuple[tuple[str, str], Callable[[pd.DataFrame], pd.Series], str]
"""What the targets are (one, several), which rows are of that kind, and the column that
scores them."""


def _feasibility(frame: pd.DataFrame, value: bool | None) -> pd.Series:
    known = frame["stable_target"] if "stable_target" in frame else pd.Series(None, frame.index)
    measured = frame["has_clean"].astype(bool)
    if value is None:
        return known.isna() & ~measured
    return (known.fillna(not value).astype(bool) == value) & ~measured


KINDS: tuple[Kind, ...] = (
    (("target a rod holds", "targets a rod holds"), lambda f: _feasibility(f, True), "score"),
    (("target no rod holds", "targets no rod holds"), lambda f: _feasibility(f, False),
     "score"),
    (("target whose feasibility is not recorded", "targets whose feasibility is not recorded"),
     lambda f: _feasibility(f, None), "score"),
    (("measured target, scored against the clean shape it was measured from",
      "measured targets, scored against the clean shapes they were measured from"),
     lambda f: f["has_clean"].astype(bool), "clean_score"),
)
NO_ROD_HOLDS = KINDS[1][0]
"""The kind whose sentence says how many designs hold the stiffness margin."""


def seconds_text(seconds: float) -> str:
    """A duration for a sentence: ``0.12 ms``, ``150 ms``, ``3.2 s``; in yardsticks where the
    report's times are (:mod:`~rodbench.report.units`)."""
    if time_unit() != "s":
        return f"{seconds:.3g} yardsticks"
    if seconds < 1.0:
        return f"{seconds * 1e3:.2g} ms" if seconds < 1e-3 else f"{seconds * 1e3:.3g} ms"
    return f"{seconds:.3g} s"


def _medians(rows: pd.DataFrame, column: str) -> pd.DataFrame:
    """Per solver: median score, median wall time and share of designs holding the margin,
    in the report's order."""
    labels = order(rows.assign(score=rows[column]))
    data = [(rows.loc[rows["label"] == label, column].median(),
             np.nanmedian(rows.loc[rows["label"] == label, "wall_time_s"].to_numpy(float)),
             rows.loc[rows["label"] == label, "holds_margin"].mean()
             if "holds_margin" in rows else math.nan)
            for label in labels]
    return pd.DataFrame(data, index=labels, columns=["error", "time", "holds"])


def _at(medians: pd.DataFrame, label: str, margin: bool) -> str:
    m = medians.loc[label]
    text = f"median error {m['error']:.2g} in {seconds_text(m['time'])} a task"
    if margin and math.isfinite(m["holds"]):
        text += f", {m['holds']:.0%} of its designs holding the {MARGIN:.0%} margin"
    return text


def kind_sentence(rows: pd.DataFrame, what: tuple[str, str], column: str,
                  families: bool = False) -> str:
    """One sentence on ``rows``: the closest and the fastest solver on the front of median
    time and error, and those between them; with ``families``, the scope names the
    families of the targets."""
    medians = _medians(rows, column)
    finite = medians[np.isfinite(medians["error"]) & np.isfinite(medians["time"])]
    n = rows["problem"].nunique()
    scope = f"On the {n} {what[1]}" if n > 1 else f"On the one {what[0]}"
    tasks = f"{len(rows)} tasks"
    if families:
        names = sorted(rows["family"].unique())
        tasks = f"{'family' if len(names) == 1 else 'families'} {', '.join(names)}; {tasks}"
    scope += f" ({tasks})"
    if len(finite) == 1 and len(medians) == 1:
        label = finite.index[0]
        return (f"{scope}, only `{label}` ran: "
                f"{_at(medians, label, what == NO_ROD_HOLDS)}.")
    if finite.empty:
        return (f"{scope}, no solver returned a converged, stable design on most of its tasks: "
                "every median error is infinite.")
    front = [finite.index[i] for i in pareto_front(finite["time"].to_numpy(),
                                                   finite["error"].to_numpy())]
    margin = what == NO_ROD_HOLDS
    closest, fastest = front[-1], front[0]
    holding = _holding_clause(finite, closest) if margin else ""
    if closest == fastest:
        return (f"{scope}, `{closest}` is both closest and fastest: "
                f"{_at(medians, closest, margin)}{holding}.")
    between = front[1:-1]
    middle = (f"; {', '.join(f'`{b}`' for b in between)} "
              f"{'lies' if len(between) == 1 else 'lie'} between them on the front of median "
              "time and error") if between else ""
    return (f"{scope}, `{closest}` comes closest ({_at(medians, closest, margin)}) and "
            f"`{fastest}` is fastest ({_at(medians, fastest, margin)}){middle}{holding}.")


def _holding_clause(finite: pd.DataFrame, closest: str) -> str:
    """Where the closest solver's designs do not all hold the margin: the closest of those
    whose designs all do (a design that does not hold is no answer to a target no rod
    holds)."""
    if finite.loc[closest, "holds"] == 1.0:
        return ""
    holding = finite[finite["holds"] == 1.0]
    if holding.empty:
        return f"; no solver's designs all hold the {MARGIN:.0%} margin"
    best = holding["error"].idxmin()
    m = holding.loc[best]
    return (f"; of the solvers whose designs all hold the {MARGIN:.0%} margin, "
            f"`{best}` comes closest (median error {m['error']:.2g} in "
            f"{seconds_text(m['time'])} a task)")


def same_solvers(rows: pd.DataFrame) -> list[pd.DataFrame]:
    """``rows`` split by the set of solvers that ran on each problem, the set with the most
    problems first (ties: the one with more solvers)."""
    solvers = rows.groupby("problem")["label"].agg(frozenset)
    groups = solvers.groupby(solvers).groups
    ordered = sorted(groups.items(), key=lambda item: (-len(item[1]), -len(item[0])))
    return [rows[rows["problem"].isin(problems)] for _, problems in ordered]


def verdict_paragraphs(frame: pd.DataFrame) -> list[str]:
    """The report's opening paragraphs, one per kind in :data:`KINDS` that the results hold:
    :func:`kind_sentence` for each set of solvers that ran on the same targets of that kind
    (:func:`same_solvers`)."""
    paragraphs = []
    for what, select, column in KINDS:
        rows = frame[select(frame).to_numpy(dtype=bool)]
        if rows.empty:
            continue
        groups = same_solvers(rows)
        paragraphs.append(" ".join(kind_sentence(group, what, column,
                                                 families=len(groups) > 1)
                                   for group in groups))
    return paragraphs


def verdict(frame: pd.DataFrame) -> str:
    """:func:`verdict_paragraphs` as one text."""
    return " ".join(verdict_paragraphs(frame))
