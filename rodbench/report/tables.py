"""Report tables: per-solver error and time summaries, and stability counts.

A :class:`Table` holds formatted cells with a bold flag and renders to Markdown, HTML and CSV.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import ranksums

from rodbench.defaults import MARGIN
from rodbench.inverse.margin import SHAPE_TOL
from rodbench.report.data import TARGETS, order
from rodbench.report.markup import inline_html


@dataclass(frozen=True)
class Cell:
    """A formatted table cell, in bold when it holds the best value of its column."""

    text: str
    bold: bool = False


@dataclass(frozen=True)
class Table:
    """A titled table of cells; ``name`` is its file stem under ``tables/``."""

    name: str
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    note: str = ""

    def markdown(self) -> str:
        """The table as a Markdown pipe table, bold cells in ``**``."""

        def cell(c: Cell) -> str:
            text = c.text.replace("|", "\\|")
            return f"**{text}**" if c.bold and text else text

        lines = ["| " + " | ".join(self.header) + " |",
                 "|" + "|".join("---" for _ in self.header) + "|"]
        lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in self.rows]
        return "\n".join(lines)

    def html(self) -> str:
        """The table as an HTML ``<table>``, bold cells in ``<b>``."""

        def cell(c: Cell) -> str:
            text = inline_html(c.text)
            return f"<td><b>{text}</b></td>" if c.bold else f"<td>{text}</td>"

        head = "".join(f"<th>{inline_html(h)}</th>" for h in self.header)
        body = "\n".join("<tr>" + "".join(cell(c) for c in row) + "</tr>" for row in self.rows)
        return f"<table>\n<thead><tr>{head}</tr></thead>\n<tbody>\n{body}\n</tbody>\n</table>"

    def write_csv(self, path: Path) -> None:
        """The table's text, without emphasis, as CSV."""
        with path.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(self.header)
            writer.writerows([c.text for c in row] for row in self.rows)


# -- formatting ------------------------------------------------------------------------
def _sci(x: float) -> str:
    return f"{x:.2e}" if math.isfinite(x) else "—"


def _seconds(x: float) -> str:
    return f"{x:.3g}" if math.isfinite(x) else "—"


def _percent(x: float) -> str:
    return f"{100 * x:.0f}%" if math.isfinite(x) else "—"


def _p_value(p: float) -> str:
    if not math.isfinite(p):
        return "—"
    return "<0.001" if p < 1e-3 else f"{p:.3f}"


def _iqr(values: np.ndarray) -> float:
    with np.errstate(invalid="ignore"):
        q25, q75 = np.percentile(values, [25, 75])
    return float(q75 - q25) if math.isfinite(q25) and math.isfinite(q75) else math.nan


def _bold_best(values: list[float], best: float) -> list[bool]:
    """Which values equal ``best`` (none when ``best`` is not finite)."""
    return [math.isfinite(best) and v == best for v in values]


# -- tables ----------------------------------------------------------------------------
MIN_RANK_SUM_TASKS = 5
"""Fewest tasks per solver for which the rank-sum test is shown (below it, "—"; a table in
which no solver has that many leaves the column out)."""
SUMMARY_HEADER = (
    "Solver", "Tasks", "Median error", "IQR error", "Median time (s)", "IQR time (s)",
    *(f"Error ≤ {t:.0e}" for t in TARGETS), f"Holds {MARGIN:.0%} margin", "Rank-sum p vs best",
)
MARGIN_COLUMN, RANK_SUM_COLUMN = SUMMARY_HEADER[-2:]


def _rank_sum_text(scores: dict[str, np.ndarray], label: str, best: str) -> str:
    """Two-sided Wilcoxon rank-sum p-value of ``label``'s scores against ``best``'s."""
    if label == best:
        return "best"
    if min(len(scores[label]), len(scores[best])) < MIN_RANK_SUM_TASKS:
        return "—"
    if np.array_equal(scores[label], scores[best]):
        return "1.000"
    return _p_value(float(ranksums(scores[label], scores[best]).pvalue))


def _without_columns(header: tuple[str, ...], rows: list[tuple[Cell, ...]],
                     drop: set[str]) -> tuple[tuple[str, ...], tuple[tuple[Cell, ...], ...]]:
    keep = [i for i, h in enumerate(header) if h not in drop]
    return (tuple(header[i] for i in keep),
            tuple(tuple(row[i] for i in keep) for row in rows))


def summary_table(frame: pd.DataFrame, name: str, title: str) -> Table:
    """Median and IQR of error and wall time per solver, success rates, rank-sum test.

    The best solver has the lowest median score (failed and unsolved tasks count as an
    infinite error); the last column is the two-sided Wilcoxon rank-sum p-value of each
    solver's scores against the best solver's, shown where both have at least
    :data:`MIN_RANK_SUM_TASKS` tasks, and left out of a table where no other solver has (the
    note says so). The margin column is left out where the rows were not tested for it. The
    best value of each column is in bold: the best median time only among solvers with a
    finite median error, success rates only when above zero.
    """
    labels = order(frame)
    groups = {label: frame[frame["label"] == label] for label in labels}
    scores = {label: g["score"].to_numpy(dtype=float) for label, g in groups.items()}
    times = {label: g["wall_time_s"].to_numpy(dtype=float, na_value=np.nan)
             for label, g in groups.items()}
    best = labels[0]
    stats = {
        "median_error": [float(np.median(scores[lb])) for lb in labels],
        "median_time": [float(np.nanmedian(times[lb])) for lb in labels],
        **{t: [float(np.mean(scores[lb] <= t)) for lb in labels] for t in TARGETS},
    }
    pairs = list(zip(stats["median_time"], stats["median_error"], strict=True))
    fastest = min((t for t, e in pairs if math.isfinite(e)), default=math.nan)
    bold = {
        "median_error": _bold_best(stats["median_error"], min(stats["median_error"])),
        "median_time": [math.isfinite(e) and t == fastest for t, e in pairs],
        **{t: _bold_best(stats[t], max(stats[t]) or math.nan) for t in TARGETS},
    }
    rows = []
    p_texts = [_rank_sum_text(scores, label, best) for label in labels]
    for i, label in enumerate(labels):
        rows.append((
            Cell(label),
            Cell(str(len(scores[label]))),
            Cell(_sci(stats["median_error"][i]), bold["median_error"][i]),
            Cell(_sci(_iqr(scores[label]))),
            Cell(_seconds(stats["median_time"][i]), bold["median_time"][i]),
            Cell(_seconds(_iqr(times[label]))),
            *(Cell(_percent(stats[t][i]), bold[t][i]) for t in TARGETS),
            Cell(_percent(float(groups[label]["holds_margin"].mean()))
                 if "holds_margin" in frame else "—"),
            Cell(p_texts[i]),
        ))
    note = ("Failed tasks and designs that are not a converged, stable equilibrium count as an "
            "infinite error (shown as —).")
    drop = set()
    if "holds_margin" in frame:
        note += (f" Holds {MARGIN:.0%} margin: the share of tasks whose design is still a "
                 f"converged, stable equilibrium within {SHAPE_TOL:g} L of its shape when E is "
                 f"{MARGIN:.0%} lower and {MARGIN:.0%} higher, solved in the design's scene; "
                 "tasks whose scene is not recorded (design-space parameters of older rows) are "
                 "left out of the share.")
    else:
        drop.add(MARGIN_COLUMN)
    if all(text in ("best", "—") for text in p_texts):
        drop.add(RANK_SUM_COLUMN)
        counts = sorted({len(v) for v in scores.values()})
        span = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]} to {counts[-1]}"
        note += (f" No rank-sum column: the test needs at least {MIN_RANK_SUM_TASKS} tasks of "
                 f"a solver and as many of the best one; the solvers here have {span} tasks.")
    header, table_rows = _without_columns(SUMMARY_HEADER, rows, drop)
    return Table(name, title, header, table_rows, note)


STABILITY_HEADER = (
    "Family", "Solver", "Tasks", "Error", "Timeout", "Budget spent", "Not converged",
    "Unstable",
)


def stability_table(frame: pd.DataFrame) -> Table:
    """Per family and solver: how often a task failed, timed out, ran out of budget, or
    returned a design whose forward solve did not converge or was unstable."""
    rows = []
    for family, fam in frame.groupby("family", sort=True):
        for label in order(fam):
            g = fam[fam["label"] == label]
            returned = g[g["status"].isin(["done", "budget"])]
            converged = returned["design_converged"].fillna(False).astype(bool)
            stable = returned["design_stable"].fillna(False).astype(bool)
            counts = (
                int((g["status"] == "error").sum()),
                int((g["status"] == "timeout").sum()),
                int((g["status"] == "budget").sum()),
                int((~converged).sum()),
                int((converged & ~stable).sum()),
            )
            rows.append((Cell(str(family)), Cell(label), Cell(str(len(g))),
                         *(Cell(str(c), c > 0) for c in counts)))
    note = ("Counts of tasks; non-zero counts are in bold. Budget spent is not a failure: the "
            "best design found within the budget is scored.")
    return Table("stability", "Failures and budget use per family and solver", STABILITY_HEADER,
                 tuple(rows), note)


BEST_KNOWN_HEADER = ("Problem", "Best known", "Found by", "Solver", "Error",
                     "Gap (designs that hold)", f"Holds {MARGIN:.0%} margin")


def _gap_cell(mine: pd.DataFrame, best: float) -> Cell:
    """Gap to the best known of the median score of the designs that hold the margin,
    ``error / best - 1``; "none holds" where none does. A design that does not hold is no
    answer to compare with one that does, however close it comes."""
    holding = mine.loc[mine["holds_margin"] == 1.0, "score"].to_numpy(dtype=float)
    if mine["holds_margin"].isna().all():
        return Cell("—")
    if holding.size == 0:
        return Cell("none holds")
    gap = float(np.median(holding)) / best - 1.0
    if not math.isfinite(gap):
        return Cell("—")
    return Cell(f"{100 * gap:+.0f}%" if abs(gap) >= 0.005 else "+0%", gap <= 0)


def best_known_table(frame: pd.DataFrame, best_known: dict[str, tuple[float, str]]) -> Table:
    """Per problem with a best-known error (``"family/instance" -> (error, found by)``) and
    per solver: the median score, the gap to the best known of its designs that hold with
    the margin (``holds_margin``; see :func:`_gap_cell`), and the share that hold."""
    rows = []
    key = frame["family"].astype(str) + "/" + frame["instance"].astype(str)
    for problem, rows_of in frame[key.isin(best_known)].groupby(key, sort=True):
        best, found_by = best_known[str(problem)]
        for label in order(rows_of):
            mine = rows_of[rows_of["label"] == label]
            rows.append((Cell(str(problem)), Cell(_sci(best)), Cell(found_by),
                         Cell(label), Cell(_sci(float(np.median(mine["score"])))),
                         _gap_cell(mine, best),
                         Cell(_percent(float(mine["holds_margin"].mean())))))
    note = ("Best-known errors are the lowest eq. (7) errors found by long runs whose design "
            "holds with a 1% stiffness margin (problems/infeasible.py). The gap is that of the "
            "median error of the solver's designs that hold with that margin, and \"none "
            "holds\" where none does: a closer design that does not hold is no better answer "
            "(the Error column is the median of all its designs). A gap at or below zero is in "
            "bold.")
    return Table("best-known", "Gap to the best-known design", BEST_KNOWN_HEADER,
                 tuple(rows), note)
