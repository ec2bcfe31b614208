"""A run folder in IOHprofiler's format, for IOHanalyzer: ``rodbench export DIR --format ioh``.

IOHexperimenter's ``ioh.logger.Analyzer`` writes, per algorithm folder, one meta file
``IOHprofiler_f{ID}_{NAME}.json`` per function (its id and name, ``maximization``, the
algorithm's name and info, the logged ``attributes`` and per dimension a scenario: the data
file's path and per run its instance, evaluations and best point) and, per function and
dimension, a data file ``data_f{ID}_{NAME}/IOHprofiler_f{ID}_DIM{D}.dat`` that holds the runs
one after the other, each headed by the line ``evaluations raw_y`` and followed by a line per
improvement of the best value (:data:`IOH_FORMAT_VERSION` is the ``ioh`` release whose output
this was checked against).

:func:`export_ioh` writes one such algorithm folder per solver label of the run folders:
a function is a problem (its ``ioh`` name, :func:`rodbench.interop.ioh_name`, ids numbered
from 1 in the order of the problems' ids), the dimension is the number of natural turning
angles (N - 2), the instance is the problem's seed, a run is a task (a repeat), and its lines
are the points of the task's anytime trace where its best error fell (the improvements
``ioh`` logs): forward solves so far and the best eq. (7) error so far (plus 1 for an
unstable or unconverged shape, as the objective counts it). A task that left no trace
(killed, or failed before its first evaluation) is left out and counted.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from rodbench.errors import InputError
from rodbench.interop import ioh_name
from rodbench.report.data import TRACE_ERROR, TRACE_EVALS, load_results, traces
from rodbench.runner.merge import RunFolders, folders, merge_problems

IOH_FORMAT_VERSION = "0.4.2"
"""The ``ioh`` release whose ``Analyzer`` output the exported files follow (its ``version``)."""
ATTRIBUTES = ("evaluations", "raw_y")
"""The columns of a data file."""


@dataclass(frozen=True)
class Exported:
    """What :func:`export_ioh` wrote: the folder, the algorithm folders, the runs written and
    the tasks left out for want of a trace."""

    directory: Path
    algorithms: tuple[str, ...]
    n_runs: int
    n_left_out: int


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", text).strip("-") or "x"


def _run_lines(trace) -> list[str]:
    """A run's header and its improvements: the trace's points where the best error fell, one
    a count of evaluations (the returned design's score, the trace's last point, can better
    its last evaluation's at the same count)."""
    points: list[tuple[int, float]] = []
    for point in trace:
        evals, error = max(int(point[TRACE_EVALS]), 1), float(point[TRACE_ERROR])
        if points and error >= points[-1][1]:
            continue
        if points and evals <= points[-1][0]:
            points[-1] = (points[-1][0], error)
        else:
            points.append((evals, error))
    return [" ".join(ATTRIBUTES), *(f"{e} {y:.10e}" for e, y in points)]


def _meta(function_id: int, name: str, algorithm: str, info: str, suite: str,
          scenarios: list[dict]) -> str:
    return json.dumps({
        "version": IOH_FORMAT_VERSION,
        "suite": suite,
        "function_id": function_id,
        "function_name": name,
        "maximization": False,
        "algorithm": {"name": algorithm, "info": info},
        "attributes": list(ATTRIBUTES),
        "scenarios": scenarios,
    }, indent=1)


def export_ioh(directories: RunFolders, out: str | os.PathLike) -> Exported:
    """Write the tasks of run folders as IOHprofiler data under ``out``, one folder per
    solver label (the module docstring says the layout).

    Raises
    ------
    InputError
        When a folder holds no results, or ``out`` cannot be written.
    """
    paths = folders(directories)
    frame = load_results(paths)
    problems = merge_problems(paths)
    out = Path(out)
    ids = {pid: i + 1 for i, pid in enumerate(sorted(frame["problem"].unique()))}
    all_traces = traces(frame)
    frame = frame.assign(_trace=pd.Series(all_traces, index=frame.index, dtype=object))
    n_runs = n_left_out = 0
    algorithms = []
    try:
        for label, rows in frame.groupby("label", sort=True):
            folder = out / _safe(str(label))
            algorithms.append(folder.name)
            versions = ", ".join(sorted(set(rows["rodbench_version"].dropna().astype(str))))
            info = f"rodbench {versions or 'unknown'}, run folder {paths[0].name}"
            for pid, task_rows in rows.groupby("problem", sort=True):
                kept = task_rows[[len(t) > 0 for t in task_rows["_trace"]]]
                n_left_out += len(task_rows) - len(kept)
                if kept.empty:
                    continue
                problem = problems.get(str(pid))
                name = ioh_name(problem) if problem is not None else _safe(f"rodbench_{pid}")
                fid = ids[pid]
                scenarios = []
                for n_nodes, runs in kept.groupby("n_nodes", sort=True):
                    dimension = int(n_nodes) - 2
                    path = f"data_f{fid}_{name}/IOHprofiler_f{fid}_DIM{dimension}.dat"
                    lines, records = [], []
                    for _, row in runs.sort_values("repeat").iterrows():
                        trace = row["_trace"]
                        lines += _run_lines(trace)
                        best = int(trace[:, TRACE_ERROR].argmin())
                        natural = (json.loads(row["natural"])
                                   if isinstance(row["natural"], str) else [])
                        records.append({
                            "instance": int(row["problem_seed"]),
                            "evals": int(row["n_evals"]) if pd.notna(row["n_evals"])
                            else max(int(trace[-1, TRACE_EVALS]), 1),
                            "best": {"evals": max(int(trace[best, TRACE_EVALS]), 1),
                                     "y": float(trace[best, TRACE_ERROR]), "x": natural},
                        })
                    (folder / path).parent.mkdir(parents=True, exist_ok=True)
                    (folder / path).write_text("\n".join(lines) + "\n")
                    scenarios.append({"dimension": dimension, "path": path, "runs": records})
                    n_runs += len(records)
                suite = str(task_rows["suite"].iloc[0])
                (folder / f"IOHprofiler_f{fid}_{name}.json").write_text(
                    _meta(fid, name, str(label), info, suite, scenarios) + "\n")
    except OSError as exc:
        raise InputError(f"cannot write the export to {out}: {exc.strerror}") from None
    return Exported(out, tuple(algorithms), n_runs, n_left_out)
