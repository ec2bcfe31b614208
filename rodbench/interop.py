"""rodbench problems in the optimisation community's frameworks: IOHexperimenter (``ioh``).

:func:`ioh_problem` wraps a problem's :class:`~rodbench.benchmark.blackbox.BlackBox` as an ``ioh``
real single-objective problem, so ``ioh``'s loggers (IOHanalyzer's format) and the
optimisers written for ``ioh`` run on rodbench suites. The values it logs are the counted
objective's: the eq. (7) error of each evaluated natural shape (docs/physics.md, section 6),
plus the penalty where no converged, stable equilibrium holds it. :func:`read_ioh` loads what
an ``ioh.logger.Analyzer`` wrote as one table. ``ioh`` is an optional package,
``pip install ioh``; the manual's page "Other frameworks" runs a whole suite.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rodbench.benchmark.blackbox import BlackBox, blackbox
from rodbench.benchmark.problem import Problem
from rodbench.errors import InputError

if TYPE_CHECKING:
    import pandas as pd

IOH_INSTALL = "rodbench.interop.ioh_problem needs ioh, which is not installed: pip install ioh"
"""The one sentence :func:`ioh_problem` raises where ``ioh`` is missing."""


def ioh_name(problem: Problem) -> str:
    """The ``ioh`` name of a problem: ``rodbench_FAMILY_INSTANCE_sSEED``, safe in file names
    (``ioh``'s loggers make one folder per problem name)."""
    text = f"rodbench_{problem.family}_{problem.instance}_s{problem.seed}"
    return re.sub(r"[^A-Za-z0-9_.-]", "-", text)


def ioh_problem(
    problem: Problem | BlackBox | str,
    *,
    budget_evals: int | None = None,
    budget_work: float | None = None,
    time_limit: float | None = None,
) -> Any:
    """``problem`` as an ``ioh`` problem (``ioh.problem.RealSingleObjective``), minimised.

    Each call of the ``ioh`` problem is one counted evaluation of the black box underneath.
    Its bounds are the black box's, its dimension N - 2; where the optimum is known (a rod
    holds the noiseless target, its natural shape given) ``ioh`` is told the optimum
    ``(natural, 0.0)``, so its loggers record when the target is hit.

    Parameters
    ----------
    problem : Problem, BlackBox or str
        The instance, its name (``family/instance[@seed]``), or a black box from
        :func:`rodbench.blackbox` to keep its counts and best point at hand.
    budget_evals, budget_work, time_limit : optional
        Budgets of the black box made here (not with a :class:`BlackBox`).

    Raises
    ------
    InputError
        Where ``ioh`` is not installed (:data:`IOH_INSTALL`), or budgets come with a black
        box that has its own.
    """
    if importlib.util.find_spec("ioh") is None:
        raise InputError(IOH_INSTALL)
    import ioh

    if isinstance(problem, BlackBox):
        if (budget_evals, budget_work, time_limit) != (None, None, None):
            raise InputError("a BlackBox has its budgets; give budgets with a problem instead")
        box = problem
    else:
        box = blackbox(problem, budget_evals=budget_evals, budget_work=budget_work,
                       time_limit=time_limit)
    optimum = {}
    natural = box.problem.natural
    if box.optimum is not None and natural is not None:
        optimum["calculate_objective"] = lambda instance, dimension: (natural, box.optimum)
    return ioh.wrap_problem(
        box, name=ioh_name(box.problem), dimension=box.dimension, lb=box.lower, ub=box.upper,
        **optimum,
    )


def read_ioh(folder: str | os.PathLike) -> pd.DataFrame:
    """The improvements an ``ioh.logger.Analyzer`` logged in ``folder``, one row each.

    The logger writes one ``IOHprofiler_*.json`` per problem, naming its data files; each
    data file holds the runs on that problem one after the other, each headed by a line of
    column names (``evaluations raw_y``, then ``x0 x1...`` with ``store_positions``).

    Returns
    -------
    pandas.DataFrame
        Columns ``problem`` (the ``ioh`` name, :func:`ioh_name`), ``algorithm``,
        ``dimension``, ``run`` (0, 1... per problem and dimension), ``evaluations``, ``raw_y``
        and the logged positions ``x0``... where there are.

    Raises
    ------
    InputError
        When ``folder`` holds no ``IOHprofiler_*.json``.
    """
    import pandas as pd

    folder = Path(folder)
    indexes = sorted(folder.glob("IOHprofiler_*.json"))
    if not indexes:
        raise InputError(f"{folder} holds no IOHprofiler_*.json: is it an ioh logger's folder?")
    frames = []
    for index in indexes:
        meta = json.loads(index.read_text())
        for scenario in meta["scenarios"]:
            for run, (header, values) in enumerate(_runs(folder / scenario["path"])):
                columns = dict(zip(header, values.T, strict=True))
                columns["evaluations"] = columns["evaluations"].astype(int)
                frames.append(pd.DataFrame({
                    "problem": meta["function_name"], "algorithm": meta["algorithm"]["name"],
                    "dimension": scenario["dimension"], "run": run, **columns}))
    return pd.concat(frames, ignore_index=True)


def _runs(path: Path) -> list[tuple[list[str], np.ndarray]]:
    """The runs of one ``ioh`` data file, split at their header lines: each run's column
    names and its values, shape (improvements, columns)."""
    runs: list[tuple[list[str], list[list[float]]]] = []
    for line in path.read_text().splitlines():
        fields = line.split()
        if not fields:
            continue
        if fields[0] == "evaluations":
            runs.append((fields, []))
        else:
            runs[-1][1].append([float(v) for v in fields])
    return [(header, np.array(rows, dtype=float).reshape(-1, len(header)))
            for header, rows in runs]
