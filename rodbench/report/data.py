"""The results of a run folder as the report reads them.

A task counts as *solved* when it returned a design (status done or budget) whose forward
solve is a converged, stable equilibrium. Its *score* is its eq. (7) error when solved and
infinity otherwise, so that failed tasks and designs no rod can hold rank last.
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np
import pandas as pd

from rodbench.benchmark.objective import Forward
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import solver_registry
from rodbench.benchmark.space import space_of
from rodbench.defaults import MARGIN
from rodbench.model.inextensible import solve_static
from rodbench.model.scene_static import solve_scene
from rodbench.runner.margins import design_margin
from rodbench.runner.merge import RunFolders, merge_frames

TARGETS = (1e-3, 1e-4, 1e-6, 1e-9)
"""Error targets of the success-rate columns."""
ECDF_TARGETS = tuple(10.0 ** -np.arange(3.0, 9.01, 0.5))
"""Targets of the ECDFs: 1e-1 to 1e-9, two per decade."""
ERROR_FLOOR = 1e-17
"""Errors below this are drawn at it on log axes."""


def _budget_kind(evals: object, work: object) -> str:
    """``"evals"``, ``"work"`` or ``"time"``: which budget a row ran under besides its time."""
    if pd.notna(evals):
        return "evals"
    return "work" if pd.notna(work) else "time"


def _with_defaults(solver: str, params: dict) -> dict:
    """``params`` with the solver's declared defaults for those a row does not record: a
    parameter added after the run (as ``statics``' ``criterion`` for rods held at both ends)
    does not make the same run look like another variant."""
    if solver not in solver_registry:
        return params
    return {**solver_registry[solver].parameters, **params}


def solver_labels(frame: pd.DataFrame) -> pd.Series:
    """Display name per row: the solver, plus the parameters that differ when it ran with
    several parameter sets (a parameter a row does not record counting as the solver's
    default), plus the kind of budget (``@evals``, ``@work``) when it ran under several
    kinds."""
    labels = frame["solver"].astype(object).copy()
    kinds = pd.Series([_budget_kind(e, w) for e, w in zip(frame["budget_evals"],
                                                           frame["budget_work"], strict=True)],
                      index=frame.index)
    for solver, rows in frame.groupby("solver"):
        variants = rows["solver_params"].unique()
        if len(variants) < 2:
            continue
        params = {v: _with_defaults(str(solver), json.loads(v)) for v in variants}
        if len({json.dumps(p, sort_keys=True) for p in params.values()}) < 2:
            continue
        varying = sorted(k for k in set().union(*params.values())
                         if len({json.dumps(p.get(k)) for p in params.values()}) > 1)
        for variant, p in params.items():
            text = ",".join(f"{k}={p.get(k)}" for k in varying)
            labels[rows.index[rows["solver_params"] == variant]] = f"{solver}[{text}]"
    for _, rows in frame.groupby("solver"):
        if kinds[rows.index].nunique() > 1:
            labels[rows.index] = labels[rows.index] + "@" + kinds[rows.index]
    return labels.astype(str)


def load_results(directories: RunFolders) -> pd.DataFrame:
    """The results of a run folder, or of several merged, with the report's columns added.

    Added columns: ``label`` (see :func:`solver_labels`), ``solved`` and ``score`` (see the
    module docstring), ``has_clean`` (the task's problem has a clean target: some row of it
    has a ``clean_error``), ``clean_score`` (the score against the clean target; NaN without
    one), ``failed`` (status error or timeout).

    Raises
    ------
    InputError
        When a folder holds no results, or the folders cannot be merged
        (:func:`~rodbench.runner.merge.merge_frames`).
    """
    frame = merge_frames(directories)
    returned = frame["status"].isin(["done", "budget"]).to_numpy()
    converged = frame["design_converged"].fillna(False).to_numpy(dtype=bool)
    stable = frame["design_stable"].fillna(False).to_numpy(dtype=bool)
    solved = returned & converged & stable
    error = frame["error"].to_numpy(dtype=float, na_value=np.nan)
    clean_error = frame["clean_error"].to_numpy(dtype=float, na_value=np.nan)
    has_clean = frame.groupby("problem")["clean_error"].transform(lambda s: s.notna().any())
    has_clean = has_clean.to_numpy(dtype=bool)
    return frame.assign(
        label=solver_labels(frame),
        solved=solved,
        score=np.where(solved, error, np.inf),
        has_clean=has_clean,
        clean_score=np.where(has_clean, np.where(solved, clean_error, np.inf), np.nan),
        failed=frame["status"].isin(["error", "timeout"]).to_numpy(),
    )


TRACE_EVALS, TRACE_SECONDS, TRACE_ERROR, TRACE_WORK = range(4)
"""Columns of a trace array: evaluations, seconds, best error, work (full-rod solves)."""


def traces(frame: pd.DataFrame) -> list[np.ndarray]:
    """Anytime trace of each row as an array of shape (k, 4): n_evals, seconds, best error,
    work. Rows written before work was recorded (three numbers a point) get NaN work."""
    out = []
    for text in frame["trace"]:
        points = json.loads(text) if isinstance(text, str) else None
        trace = np.full((len(points or ()), 4), np.nan)
        for i, point in enumerate(points or ()):
            trace[i, : len(point)] = point
        out.append(trace)
    return out


def run_lengths(
    trace: np.ndarray, targets: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Evaluations, seconds and work at which a trace first reached each target (inf: never)."""
    evals = np.full(len(targets), np.inf)
    seconds = np.full(len(targets), np.inf)
    work = np.full(len(targets), np.inf)
    for i, target in enumerate(targets):
        hit = np.flatnonzero(trace[:, TRACE_ERROR] <= target)
        if hit.size:
            evals[i], seconds[i], work[i] = trace[hit[0], [TRACE_EVALS, TRACE_SECONDS, TRACE_WORK]]
    return evals, seconds, work


def order(frame: pd.DataFrame) -> list[str]:
    """Labels in a stable order: by median score, then name."""
    medians = frame.groupby("label")["score"].median()
    return sorted(medians.index, key=lambda label: (medians[label], label))


def design_problem(problem: Problem, parameters: object) -> Problem | None:
    """The problem a row's design is scored in: ``problem`` itself, or where its design space
    sets the scene (thickness), ``problem`` posed in the scene of the row's ``parameters``
    (JSON); None where those are not recorded (rows written before the column existed)."""
    space = space_of(problem)
    if space is None or not space.designs_scene:
        return problem
    if not isinstance(parameters, str):
        return None
    return space.posed(problem, np.asarray(json.loads(parameters), dtype=float))


def design_forward(problem: Problem, parameters: object) -> Forward | None:
    """The static solve ``(natural, dl_over_lgb, theta0)`` a row's design is scored with, in
    the scene of :func:`design_problem`; None where that cannot be rebuilt, so the design
    cannot be judged again."""
    posed = design_problem(problem, parameters)
    if posed is None:
        return None
    scene = posed.scene
    if scene is None:
        return solve_static
    return lambda natural, dl_over_lgb, theta0: solve_scene(natural, dl_over_lgb, theta0,
                                                            scene)


def design_clamp(problem: Problem, clamp: object) -> tuple[np.ndarray, float]:
    """Clamp point and angle of a row's design: its own (the ``clamp`` column, JSON
    ``[x, y, angle]``) where it answered one, else the target's node 0 and first edge."""
    if isinstance(clamp, str):
        x, y, angle = json.loads(clamp)
        return np.array([x, y]), float(angle)
    return problem.target[0], problem.theta0


def _recorded_margin(frame: pd.DataFrame) -> np.ndarray:
    """Per row, 1.0 or 0.0 where the worker recorded whether the design holds
    :data:`~rodbench.defaults.MARGIN` (the ``margin_holds`` column of a row tested for that
    margin), NaN where it did not (rows written before the column, or tested for another
    margin)."""
    recorded = np.full(len(frame), np.nan)
    if "margin_holds" not in frame or "margin" not in frame:
        return recorded
    holds = frame["margin_holds"].astype("boolean")
    known = (holds.notna() & (frame["margin"] == MARGIN)).fillna(False).to_numpy(dtype=bool)
    recorded[known] = holds[known].to_numpy(dtype=float)
    return recorded


def with_margin(frame: pd.DataFrame, problems: Mapping[str, Problem]) -> pd.DataFrame:
    """``frame`` with ``holds_margin`` as a number: 1.0 where the row's design holds when E
    is :data:`~rodbench.defaults.MARGIN` lower and higher, 0.0 where it does not or the row
    has no solved design, NaN where that is not recorded and the design cannot be solved
    again (its problem or its parameters are not recorded).

    A row the worker tested for the margin (:mod:`rodbench.runner.margins`) is read as it
    stands; only a row written before (no ``margin_holds``) is solved again, three forward
    solves in its own scene (:func:`design_problem`,
    :func:`~rodbench.runner.margins.design_margin`).
    """
    holds = np.zeros(len(frame))
    recorded = _recorded_margin(frame)
    clamps = frame["clamp"] if "clamp" in frame else [None] * len(frame)
    parameters = frame["parameters"] if "parameters" in frame else [None] * len(frame)
    for i, (pid, solved, text, clamp, p) in enumerate(zip(
            frame["problem"], frame["solved"], frame["natural"], clamps, parameters,
            strict=True)):
        if not solved or not isinstance(text, str):
            continue
        if not np.isnan(recorded[i]):
            holds[i] = recorded[i]
            continue
        problem = problems.get(pid)
        posed = None if problem is None else design_problem(problem, p)
        if posed is None:
            holds[i] = np.nan
            continue
        theta0 = design_clamp(problem, clamp)[1]
        holds[i] = float(design_margin(posed, np.asarray(json.loads(text), dtype=float),
                                       theta0).holds)
    return frame.assign(holds_margin=holds)
