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
from rodbench.benchmark.solver import registry
from rodbench.benchmark.space import space_of
from rodbench.model.inextensible import solve_static
from rodbench.model.scene_static import solve_scene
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
    if solver not in registry:
        return params
    return {**registry[solver].parameters, **params}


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


def design_forward(problem: Problem, parameters: object) -> Forward | None:
    """The static solve ``(natural, dl_over_lgb, theta0)`` a row's design is scored with: in
    the problem's scene, or where its design space sets the scene (thickness), in the scene
    of the row's ``parameters`` (JSON); None where those are not recorded (rows written
    before the column existed), so the design cannot be judged again."""
    space = space_of(problem)
    if space is not None and space.designs_scene:
        if not isinstance(parameters, str):
            return None
        problem = space.posed(problem, np.asarray(json.loads(parameters), dtype=float))
    scene = problem.scene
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


REPORT_MARGIN = 0.01
"""Stiffness margin the report tests every design for (as ``closest-stable`` keeps it)."""


def with_margin(frame: pd.DataFrame, problems: Mapping[str, Problem]) -> pd.DataFrame:
    """``frame`` with ``holds_margin``: 1.0 where the row's design holds when E is
    :data:`REPORT_MARGIN` lower and higher (:func:`rodbench.inverse.margin.assess_margin`),
    solved in its own scene (:func:`design_forward`), 0.0 where it does not or the row has no
    solved design, NaN where the design cannot be solved again (its problem or its
    parameters are not recorded)."""
    from rodbench.inverse.margin import assess_margin

    holds = np.zeros(len(frame))
    clamps = frame["clamp"] if "clamp" in frame else [None] * len(frame)
    parameters = frame["parameters"] if "parameters" in frame else [None] * len(frame)
    for i, (pid, solved, text, clamp, p) in enumerate(zip(
            frame["problem"], frame["solved"], frame["natural"], clamps, parameters,
            strict=True)):
        problem = problems.get(pid)
        if not solved or not isinstance(text, str):
            continue
        forward = None if problem is None else design_forward(problem, p)
        if forward is None:
            holds[i] = np.nan
            continue
        theta0 = design_clamp(problem, clamp)[1]
        check = assess_margin(np.asarray(json.loads(text), dtype=float), problem.dl_over_lgb,
                              REPORT_MARGIN, lambda x, r, t=theta0, f=forward: f(x, r, t))
        holds[i] = float(check.holds)
    return frame.assign(holds_margin=holds)
