"""Run folders from Python: their results as a DataFrame, and their report.

``rodbench run`` writes one row per task to ``DIR/results.jsonl`` with the columns of
:data:`rodbench.runner.store.SCHEMA` (docs/guide/results-schema.md); ``rodbench report``
writes the report. These functions do the same from Python, for one run folder or several.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

from rodbench.runner.merge import RunFolders, merge_frames
from rodbench.runner.store import SCHEMA

if TYPE_CHECKING:
    import pandas as pd

JSON_COLUMNS: tuple[str, ...] = tuple(c.name for c in SCHEMA if c.kind == "json")
"""Columns that hold a JSON document as a string."""


def load_results(directories: RunFolders, *, decode_json: bool = False) -> pd.DataFrame:
    """The results of a run folder (or of several, merged) as a DataFrame.

    Parameters
    ----------
    directories : path or sequence of paths
        Run folders written by ``rodbench run``. Several merge when every suite they ran has
        the same version in all of them.
    decode_json : bool, default False
        Decode the JSON columns (``solver_params``, ``preset``, ``trace``, ``natural``,
        ``versions``) into Python objects; otherwise they stay JSON strings, as in
        ``results.parquet``.

    Returns
    -------
    pandas.DataFrame
        One row per task, the schema's columns in order, typed (``str``, nullable ``Int64``
        and ``boolean``, ``float64``).

    Raises
    ------
    InputError
        When a folder holds no results or the folders ran a suite at different versions.

    Examples
    --------
    >>> import rodbench, tempfile
    >>> from rodbench.runner import make_tasks, run_tasks
    >>> from rodbench.benchmark.suites import get_problem
    >>> folder = tempfile.mkdtemp()
    >>> tasks = make_tasks([get_problem("paper-special/parabola")], ["statics"])
    >>> _ = run_tasks(tasks, folder, workers=1, quiet=True)
    >>> frame = rodbench.load_results(folder, decode_json=True)
    >>> frame[["problem", "solver", "status"]].values.tolist()
    [['paper-special/parabola@0', 'statics', 'done']]
    >>> bool(frame["error"].iloc[0] < 1e-12), type(frame["natural"].iloc[0]).__name__
    (True, 'list')
    """
    import pandas as pd

    frame = merge_frames(directories)
    if not decode_json:
        return frame
    return frame.assign(**{
        name: pd.Series([None if pd.isna(text) else json.loads(text) for text in frame[name]],
                        index=frame.index, dtype=object)
        for name in JSON_COLUMNS
    })


def write_report(
    directories: RunFolders, out: str | os.PathLike | None = None
) -> Path:
    """Write the report of a run folder, or of several merged; returns ``index.html``'s path.

    Parameters
    ----------
    directories : path or sequence of paths
        Run folders written by ``rodbench run``.
    out : path, optional
        Report folder; default ``DIR/report`` for one run folder (required for several).

    Returns
    -------
    pathlib.Path
        ``OUT/index.html``; ``OUT/report.md`` lies beside it.

    Raises
    ------
    InputError
        As :func:`load_results`, and when the report folder cannot be written.
    """
    from rodbench.report import build_report

    return build_report(directories, out)
