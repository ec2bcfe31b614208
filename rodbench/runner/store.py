"""The results store of a run folder: one JSON line per finished task, plus Parquet and CSV.

``DIR/results.jsonl`` is the record. Each finished task is appended as one line with a single
``os.write`` on an ``O_APPEND`` descriptor followed by ``fsync``, so a killed run loses at most
the tasks that were in flight and never leaves half a row behind a whole one.
``DIR/results.parquet`` and ``DIR/results.csv`` are written from it at the end of a run, with the
columns of :data:`SCHEMA` in that order. ``DIR/problems.jsonl`` holds each problem's arrays
(target, true natural shape, clean target) once, for the report's galleries.
"""

from __future__ import annotations

import fcntl
import json
import os
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.errors import InputError
from rodbench.jsonable import strict_json

if TYPE_CHECKING:
    import pandas as pd

RESULTS_JSONL = "results.jsonl"
RESULTS_PARQUET = "results.parquet"
RESULTS_CSV = "results.csv"
PROBLEMS_JSONL = "problems.jsonl"
LOCK_FILE = ".lock"


class Column(NamedTuple):
    """One column of the results table: its name, kind and meaning.

    ``kind`` is ``str``, ``int``, ``float``, ``bool`` or ``json`` (a JSON document kept as a
    string, in ``results.jsonl`` too). Any column may be null (``None`` in JSON, missing in
    Parquet) where it does not apply, e.g. ``error`` of a task that timed out.
    """

    name: str
    kind: str
    description: str


SCHEMA: tuple[Column, ...] = (
    Column("run_id", "str", "id of the `run` invocation that wrote the row (UTC time + random)"),
    Column("task_key", "str", "hash of the task's coordinates; unique in a run folder"),
    Column("suite", "str", "suite the task was run under, NAME@vVERSION"),
    Column("problem", "str", "problem id, family/instance@seed"),
    Column("family", "str", "problem family"),
    Column("instance", "str", "instance id within the family"),
    Column("problem_seed", "int", "seed the instance was generated from"),
    Column("solver", "str", "registered solver name"),
    Column("solver_params", "json", "the solver's hyperparameters, defaults included"),
    Column("preset", "json", "the tuned preset (`SOLVER:NAME`) the parameters came from, with "
           "its tuning suite, trials and budget (null: the defaults)"),
    Column("repeat", "int", "repeat index, 0 to --seeds minus 1"),
    Column("seed", "int", "task seed: sha256 of (problem, solver, params, repeat)"),
    Column("budget_evals", "int", "evaluation budget: forward solves (null: none)"),
    Column("budget_work", "float", "work budget: full-rod solves, an n-node solve counting n/N "
           "(null: none)"),
    Column("time_limit_s", "float", "time limit of the task, seconds"),
    Column("n_nodes", "int", "number of rod nodes N"),
    Column("dl_over_lgb", "float", "edge length over the gravito-bending length"),
    Column("stable_target", "bool", "some natural shape holds the target stably (null: unknown)"),
    Column("status", "str", "done, budget (stopped by its budget), timeout (killed), error"),
    Column("message", "str", "why a task stopped early or failed; empty when done"),
    Column("error", "float", "paper eq. (7) error of the design against the target"),
    Column("max_deviation", "float", "largest node distance over the rod length"),
    Column("natural_error", "float", "RMS turning-angle error against the true natural shape"),
    Column("clean_error", "float", "eq. (7) error against the clean target (noisy instances)"),
    Column("design_converged", "bool", "the design's forward solve converged"),
    Column("design_stable", "bool", "the design's forward solve is a stable equilibrium"),
    Column("margin", "float", "relative change of Young's modulus the design was tested for "
           "at task time (`rodbench.defaults.MARGIN`; null in rows written before the margin "
           "was recorded, which the report checks again)"),
    Column("margin_holds", "bool", "the design holds with that margin: converged and stable "
           "with E that much lower and higher, near the same shape (false where the design is "
           "not a converged, stable equilibrium)"),
    Column("margin_deviation", "float", "largest node distance over the rod length between "
           "the design's shape and its shape at the perturbed E (null: a solve failed or the "
           "design was not tested)"),
    Column("n_evals", "int", "forward solves the solver used"),
    Column("n_node_evals", "int", "forward solves weighted by their number of nodes"),
    Column("work", "float", "work the solver used: n_node_evals / N, in full-rod solves"),
    Column("wall_time_s", "float", "wall time of the solve (until the kill for a timeout)"),
    Column("forward_time_s", "float", "wall time inside forward solves"),
    Column("solver_time_s", "float", "wall time outside forward solves: the solver's (or "
           "sampler's) own work"),
    Column("trace", "json", "anytime trace [[n_evals, seconds, best_error, work], ...], ending "
           "at the returned design; best_error is eq. (7) plus 1 for an unstable or unconverged "
           "shape"),
    Column("natural", "json", "the design: natural turning angles, radians"),
    Column("clamp", "json", "the design's own clamp [x, y, angle] in the target's frame, where "
           "the problem's clamp was measured (null: the target's node 0 and first edge)"),
    Column("parameters", "json", "the design's parameters in the problem's design space "
           "(its tags['space']: arc fractions and curvatures, spline values, radius ratios); "
           "null where the problem has no design space"),
    Column("started_at", "str", "UTC time the task started, ISO 8601"),
    Column("rodbench_version", "str", "rodbench version of the worker"),
    Column("versions", "json", "Python and dependency versions of the worker"),
    Column("machine", "str", "host, architecture, OS, CPU model and count of the worker"),
    Column("commit", "str", "git commit of the worker's rodbench source tree; `vVERSION` where "
           "the package is not a git checkout (`rodbench.provenance`)"),
    Column("commit_dirty", "bool", "the checkout's tracked files differed from `commit` "
           "(null: not a git checkout)"),
    Column("yardstick_s", "float", "the worker's machine speed at its start: median seconds of "
           "a fixed computation that never changes across releases (`rodbench.yardstick`); "
           "times divided by it compare machines"),
)
"""The columns of a results row, in order."""

COLUMNS: tuple[str, ...] = tuple(c.name for c in SCHEMA)
_KINDS = {c.name: c.kind for c in SCHEMA}
_DTYPES = {"str": "str", "json": "str", "int": "Int64", "float": "float64", "bool": "boolean"}


def schema_markdown() -> str:
    """:data:`SCHEMA` as a Markdown table (column, kind, meaning): docs/guide/results-schema.md."""
    lines = ["| Column | Kind | Meaning |", "|---|---|---|"]
    lines += [f"| `{c.name}` | {c.kind} | {c.description} |" for c in SCHEMA]
    return "\n".join(lines)


# -- writing ---------------------------------------------------------------------------
def dumps(value: Any) -> str:
    """Canonical JSON: sorted keys, no spaces, non-finite floats as null."""
    return strict_json(value, sort_keys=True, separators=(",", ":"))


def _line(record: Mapping[str, Any]) -> str:
    """One JSON line, keys in the record's order."""
    return strict_json(record, separators=(",", ":")) + "\n"


def append_line(path: Path, record: Mapping[str, Any]) -> None:
    """Append one JSON line with a single ``os.write`` on an ``O_APPEND`` fd, then fsync."""
    data = _line(record).encode()
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        if os.write(fd, data) != len(data):
            raise OSError(f"short write to {path}")
        os.fsync(fd)
    finally:
        os.close(fd)


def _repair(path: Path) -> None:
    """Cut a trailing partial line (left by a write cut short) so appends start clean."""
    if not path.exists() or path.stat().st_size == 0:
        return
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        with path.open("r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)


def _rewrite(path: Path, records: Iterable[Mapping[str, Any]]) -> None:
    """Replace a JSON-lines file atomically (temporary file, fsync, rename)."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w") as f:
        for record in records:
            f.write(_line(record))
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


# -- reading ---------------------------------------------------------------------------
def _read_lines(path: Path) -> Iterator[dict[str, Any]]:
    if not path.exists():
        return
    with path.open() as f:
        for line in f:
            if line.endswith("\n"):
                yield json.loads(line)


def load_rows(directory: str | os.PathLike) -> list[dict[str, Any]]:
    """Rows of ``DIR/results.jsonl``, one per task key (the last, should a key repeat)."""
    rows = {row["task_key"]: row for row in _read_lines(Path(directory) / RESULTS_JSONL)}
    return list(rows.values())


def to_frame(rows: Iterable[Mapping[str, Any]]) -> pd.DataFrame:
    """Rows as a DataFrame with the columns of :data:`SCHEMA`, in order and typed."""
    import pandas as pd  # here, not at the top: worker processes need no pandas

    frame = pd.DataFrame.from_records(list(rows), columns=list(COLUMNS))
    return frame.astype({name: _DTYPES[_KINDS[name]] for name in COLUMNS})


def load_frame(directory: str | os.PathLike) -> pd.DataFrame:
    """The results of a run folder as a typed DataFrame (see :func:`to_frame`)."""
    return to_frame(load_rows(directory))


def load_problems(directory: str | os.PathLike) -> dict[str, Problem]:
    """Problems recorded in ``DIR/problems.jsonl``, by problem id."""
    problems = {}
    for rec in _read_lines(Path(directory) / PROBLEMS_JSONL):
        problems[rec["problem"]] = Problem(
            family=rec["family"],
            instance=rec["instance"],
            seed=rec["seed"],
            target=np.asarray(rec["target"], dtype=float),
            dl_over_lgb=rec["dl_over_lgb"],
            natural=None if rec["natural"] is None else np.asarray(rec["natural"], dtype=float),
            clean_target=None
            if rec["clean_target"] is None
            else np.asarray(rec["clean_target"], dtype=float),
            feasible=rec["feasible"],
            description=rec["description"],
            clamp_known=rec.get("clamp_known", True),
        )
    return problems


def problem_id(problem: Problem) -> str:
    """``family/instance@seed``, the id of a problem in results and in ``get_problem``."""
    return f"{problem.name}@{problem.seed}"


# -- the store of one run folder -------------------------------------------------------
class ResultStore:
    """Append-only results of one run folder, held under an exclusive lock.

    Parameters
    ----------
    directory : path
        The run folder; created if missing.

    Raises
    ------
    InputError
        When the folder cannot be created or written, or another run holds it.
    """

    def __init__(self, directory: str | os.PathLike) -> None:
        self.directory = Path(directory)
        self.results = self.directory / RESULTS_JSONL
        self.problems = self.directory / PROBLEMS_JSONL
        self._lock_fd: int | None = None

    def __enter__(self) -> ResultStore:
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            self._lock_fd = os.open(self.directory / LOCK_FILE, os.O_WRONLY | os.O_CREAT, 0o644)
        except OSError as exc:
            raise InputError(f"cannot write to {self.directory}: {exc.strerror}") from None
        try:
            fcntl.flock(self._lock_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(self._lock_fd)
            raise InputError(f"another rodbench run is writing to {self.directory}") from None
        _repair(self.results)
        _repair(self.problems)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None

    def keys(self) -> set[str]:
        """Task keys already recorded."""
        return {row["task_key"] for row in _read_lines(self.results)}

    def append(self, row: Mapping[str, Any]) -> None:
        """Record one finished task; its keys must be exactly :data:`COLUMNS`."""
        if tuple(row) != COLUMNS:
            stray = sorted(set(row) ^ set(COLUMNS))
            raise ValueError(f"row columns differ from the schema ({stray} or their order)")
        append_line(self.results, row)

    def remove(self, keys: set[str]) -> int:
        """Drop the rows of these task keys (for ``--force``); returns how many went."""
        rows = list(_read_lines(self.results))
        kept = [row for row in rows if row["task_key"] not in keys]
        if len(kept) != len(rows):
            _rewrite(self.results, kept)
        return len(rows) - len(kept)

    def add_problems(self, problems: Iterable[Problem]) -> None:
        """Record the arrays of problems not yet in ``problems.jsonl``."""
        known = {rec["problem"] for rec in _read_lines(self.problems)}
        for problem in problems:
            pid = problem_id(problem)
            if pid in known:
                continue
            known.add(pid)
            append_line(self.problems, _problem_record(problem))

    def export(self) -> tuple[Path, Path]:
        """Write ``results.parquet`` and ``results.csv`` from ``results.jsonl`` (atomically)."""
        frame = load_frame(self.directory)
        paths = self.directory / RESULTS_PARQUET, self.directory / RESULTS_CSV
        for path, write in zip(paths, (frame.to_parquet, frame.to_csv), strict=True):
            tmp = path.with_name(path.name + ".tmp")
            write(tmp, index=False)
            os.replace(tmp, path)
        return paths


def _problem_record(problem: Problem) -> dict[str, Any]:
    def array(a: np.ndarray | None) -> list | None:
        return None if a is None else np.asarray(a).tolist()

    return {
        "problem": problem_id(problem),
        "family": problem.family,
        "instance": problem.instance,
        "seed": problem.seed,
        "dl_over_lgb": problem.dl_over_lgb,
        "target": array(problem.target),
        "natural": array(problem.natural),
        "clean_target": array(problem.clean_target),
        "feasible": problem.feasible,
        "description": problem.description,
        "clamp_known": problem.clamp_known,
    }

