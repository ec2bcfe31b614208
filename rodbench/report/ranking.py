"""A ranking across families with its test: mean ranks, the Friedman test and the Nemenyi
critical difference (Demšar, "Statistical comparisons of classifiers over multiple data
sets", JMLR 7, 2006).

Over the ``N`` problems of a kind of target and the ``k`` solvers that ran on every one of them,
each problem ranks the solvers by their median error on it (rank 1 the closest, ties sharing
the mean of their ranks, a failed task's infinite error last). The Friedman test
(:func:`scipy.stats.friedmanchisquare`) asks whether the mean ranks differ more than chance
would make them; the Nemenyi critical difference

    CD = q_alpha / sqrt(2) * sqrt(k (k + 1) / (6 N)),

``q_alpha`` the studentized range quantile at ``alpha`` = 0.05 for ``k`` groups, is the least
difference of two mean ranks that the post-hoc test calls significant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.stats import friedmanchisquare, rankdata, studentized_range

from rodbench.report.kinds import TargetKind
from rodbench.report.tables import Cell, Table

ALPHA = 0.05
"""Level of the Friedman test and of the critical difference."""
MIN_PROBLEMS = 3
"""Fewest problems a ranking is shown for."""


@dataclass(frozen=True)
class Ranking:
    """Mean ranks of ``k`` solvers over ``n`` problems, the Friedman test and the CD."""

    mean_ranks: pd.Series
    n_problems: int
    statistic: float
    p_value: float
    critical_difference: float


def rank_matrix(rows: pd.DataFrame, score: str) -> pd.DataFrame:
    """Problems x solvers: each solver's median score on each problem, over the solvers that
    ran on every problem."""
    medians = rows.groupby(["problem", "label"])[score].median().unstack("label")
    return medians.dropna(axis=1)


def nemenyi_cd(k: int, n: int, alpha: float = ALPHA) -> float:
    """The Nemenyi critical difference of mean ranks for ``k`` solvers over ``n`` problems."""
    q = studentized_range.ppf(1.0 - alpha, k, np.inf) / math.sqrt(2.0)
    return float(q * math.sqrt(k * (k + 1) / (6.0 * n)))


def rank(rows: pd.DataFrame, score: str) -> Ranking | None:
    """The ranking of the solvers of ``rows`` (None with fewer than 3 solvers or
    :data:`MIN_PROBLEMS` problems)."""
    matrix = rank_matrix(rows, score)
    n, k = matrix.shape
    if k < 3 or n < MIN_PROBLEMS:
        return None
    ranks = np.vstack([rankdata(row) for row in matrix.to_numpy(float)])
    mean = pd.Series(ranks.mean(axis=0), index=matrix.columns).sort_values(kind="stable")
    columns = [np.nan_to_num(matrix[c].to_numpy(float), posinf=1e300) for c in matrix.columns]
    if all(np.array_equal(columns[0], c) for c in columns[1:]):
        statistic, p_value = 0.0, 1.0
    else:
        statistic, p_value = (float(v) for v in friedmanchisquare(*columns))
    return Ranking(mean, n, statistic, p_value, nemenyi_cd(k, n))


def ranking_table(kind: TargetKind) -> Table | None:
    """The ranking of one kind of target as a table, its test stated in the note."""
    ranking = rank(kind.rows, kind.score)
    if ranking is None:
        return None
    best = float(ranking.mean_ranks.iloc[0])
    body = tuple(
        (Cell(str(i)), Cell(f"`{label}`", i == 1), Cell(f"{value:.2f}", i == 1),
         Cell("yes" if value - best <= ranking.critical_difference else "no"))
        for i, (label, value) in enumerate(ranking.mean_ranks.items(), start=1))
    families = sorted(kind.rows["family"].unique())
    verdict = ("the mean ranks differ" if ranking.p_value < ALPHA
               else "the mean ranks do not differ significantly")
    p_text = "<0.001" if ranking.p_value < 1e-3 else f"{ranking.p_value:.3f}"
    note = (f"Over the {ranking.n_problems} problems (families {', '.join(families)}) and the "
            f"{len(ranking.mean_ranks)} solvers that ran on every one: each problem ranks the "
            "solvers by their median error on it (1 closest, ties share their mean rank). "
            f"Friedman test: chi-square {ranking.statistic:.1f}, p {p_text}: {verdict} at "
            f"{ALPHA:g}. Nemenyi critical difference at {ALPHA:g}: "
            f"{ranking.critical_difference:.2f}; a solver marked no ranks significantly "
            "below the first.")
    across = "across families" if len(families) > 1 else "across problems"
    return Table(f"ranking-{kind.stem}", f"Ranking {across}: {kind.title}",
                 ("Place", "Solver", "Mean rank", "Within CD of the first"), body, note)
