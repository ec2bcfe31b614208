"""An experiment as a file: the runs of a comparison, declared once, run by one command.

An experiment file (TOML, e.g. ``reports/experiment.toml``) has three tables::

    [experiment]
    seeds = 3                 # repeats of a randomised solver
    deterministic_seeds = 1   # repeats of a solver whose Solver.deterministic is true
    presets = "reference/presets"    # where SOLVER:NAME presets are read (optional)
    report = "reference/report"      # the report of every run folder (optional)

    [solvers]                 # named lists of solver labels
    gradient = ["statics", "gauss-newton"]

    [runs]                    # one line a run: a suite, solvers, a budget, into a folder
    reference = { suite = "reference", solvers = "gradient", budget_work = 30000, time_limit = 6 }

A run names a suite, its solvers (the name of a list of ``[solvers]``, or a list of labels), a
budget (``budget_work``, ``budget_evals`` or both), a ``time_limit`` in seconds, and optionally
the ``folder`` it writes to (default: the run's name) and ``workers``. Paths are relative to
the file's folder. Several runs may write to one folder (a second budget for one solver, say).
:func:`run_experiment` runs every run with :func:`~rodbench.runner.suite_run.run_suite`,
randomised solvers with ``seeds`` repeats and deterministic ones
(:attr:`~rodbench.benchmark.solver.Solver.deterministic`) with ``deterministic_seeds``; since a
run skips the tasks its folder already holds, running the experiment again resumes it.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rodbench.benchmark.presets import PRESETS_ENV, split_label
from rodbench.benchmark.solver import solver_registry
from rodbench.errors import InputError
from rodbench.runner.run import RunSummary
from rodbench.runner.suite_run import check_solver_labels, run_suite

_EXPERIMENT_KEYS = {"seeds", "deterministic_seeds", "presets", "report"}
_RUN_KEYS = {"suite", "solvers", "budget_work", "budget_evals", "time_limit", "folder",
             "workers"}


@dataclass(frozen=True)
class ExperimentRun:
    """One run of an experiment: a suite and solvers under one budget, into one folder."""

    name: str
    suite: str
    solvers: tuple[str, ...]
    folder: Path
    time_limit: float
    budget_work: float | None = None
    budget_evals: int | None = None
    workers: int | None = None


@dataclass(frozen=True)
class Experiment:
    """The runs of an experiment file and how many seeds each kind of solver gets."""

    path: Path
    runs: tuple[ExperimentRun, ...]
    seeds: int
    deterministic_seeds: int
    presets: Path | None
    report: Path | None

    @property
    def folders(self) -> list[Path]:
        """The run folders, each once, in the order the runs first name them."""
        return list(dict.fromkeys(run.folder for run in self.runs))


def _check_keys(where: str, table: Mapping[str, Any], allowed: set[str]) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise InputError(f"{where} has unknown key(s) {', '.join(unknown)}; known keys: "
                         f"{', '.join(sorted(allowed))}")


def _count(where: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InputError(f"{where} must be a whole number of at least 1, got {value!r}")
    return value


def _positive(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
        raise InputError(f"{where} must be a positive number, got {value!r}")
    return float(value)


def _solvers(name: str, value: Any, sets: Mapping[str, Any]) -> tuple[str, ...]:
    if isinstance(value, str):
        if value not in sets:
            known = ", ".join(sorted(sets)) or "none"
            raise InputError(f"run {name}: no solver list named {value!r} in [solvers] "
                             f"(it has {known})")
        value = sets[value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InputError(f"run {name}: solvers must be a list of solver labels or the name of "
                         "one in [solvers]")
    return tuple(value)


def _run(name: str, table: Any, sets: Mapping[str, Any], base: Path) -> ExperimentRun:
    if not isinstance(table, dict):
        raise InputError(f"run {name} must be a table ({name} = {{ suite = ..., ... }})")
    _check_keys(f"run {name}", table, _RUN_KEYS)
    for key in ("suite", "solvers", "time_limit"):
        if key not in table:
            raise InputError(f"run {name} has no {key}")
    if "budget_work" not in table and "budget_evals" not in table:
        raise InputError(f"run {name} has no budget (budget_work, budget_evals or both)")
    return ExperimentRun(
        name=name,
        suite=str(table["suite"]),
        solvers=_solvers(name, table["solvers"], sets),
        folder=base / str(table.get("folder", name)),
        time_limit=_positive(f"run {name}: time_limit", table["time_limit"]),
        budget_work=(None if "budget_work" not in table
                     else _positive(f"run {name}: budget_work", table["budget_work"])),
        budget_evals=(None if "budget_evals" not in table
                      else _count(f"run {name}: budget_evals", table["budget_evals"])),
        workers=None if "workers" not in table else _count(f"run {name}: workers",
                                                           table["workers"]),
    )


def load_experiment(path: str | os.PathLike) -> Experiment:
    """Read and check an experiment file (the module docstring says its form).

    Raises
    ------
    InputError
        For a file that cannot be read or is not TOML, an unknown key, a run without a
        suite, solvers, time limit or budget, or a bad number.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except OSError as exc:
        raise InputError(f"cannot read the experiment file {os.fspath(path)}: "
                         f"{exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{os.fspath(path)} is not a TOML file: {exc}") from None
    _check_keys(os.fspath(path), data, {"experiment", "solvers", "runs"})
    settings = data.get("experiment", {})
    _check_keys("[experiment]", settings, _EXPERIMENT_KEYS)
    runs = data.get("runs", {})
    if not runs:
        raise InputError(f"{os.fspath(path)} declares no run ([runs])")
    base = path.parent
    return Experiment(
        path=path,
        runs=tuple(_run(name, table, data.get("solvers", {}), base)
                   for name, table in runs.items()),
        seeds=_count("[experiment] seeds", settings.get("seeds", 1)),
        deterministic_seeds=_count("[experiment] deterministic_seeds",
                                   settings.get("deterministic_seeds", 1)),
        presets=base / settings["presets"] if "presets" in settings else None,
        report=base / settings["report"] if "report" in settings else None,
    )


def is_deterministic(label: str) -> bool:
    """Whether the solver of a label (``NAME`` or ``NAME:PRESET``) is deterministic."""
    return solver_registry[split_label(label)[0]].deterministic


@contextmanager
def _presets(directory: Path | None) -> Iterator[None]:
    """:envvar:`RODBENCH_PRESETS` set to ``directory`` for the experiment (workers inherit
    it), restored after."""
    old = os.environ.get(PRESETS_ENV)
    if directory is not None:
        os.environ[PRESETS_ENV] = os.fspath(directory)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(PRESETS_ENV, None)
        else:
            os.environ[PRESETS_ENV] = old


def seed_groups(experiment: Experiment, run: ExperimentRun) -> list[tuple[int, list[str]]]:
    """The run's solvers as (seeds, labels): the randomised ones with
    ``experiment.seeds``, the deterministic ones with ``experiment.deterministic_seeds``
    (groups without a solver left out)."""
    labels = check_solver_labels(run.solvers)
    groups = [(experiment.seeds, [s for s in labels if not is_deterministic(s)]),
              (experiment.deterministic_seeds, [s for s in labels if is_deterministic(s)])]
    return [(seeds, chosen) for seeds, chosen in groups if chosen]


def run_experiment(
    experiment: Experiment, *, workers: int | None = None, quiet: bool = True
) -> list[tuple[ExperimentRun, RunSummary]]:
    """Run every run of ``experiment`` into its folder, skipping the tasks already there.

    ``workers`` caps the tasks in parallel (a run's own ``workers`` is kept where it is
    lower). Returns each run with the summary of each of its seed groups.
    """
    done = []
    with _presets(experiment.presets):
        for run in experiment.runs:
            caps = [w for w in (workers, run.workers) if w is not None]
            for seeds, labels in seed_groups(experiment, run):
                summary = run_suite(
                    run.suite, labels, run.folder, seeds=seeds,
                    budget_evals=run.budget_evals, budget_work=run.budget_work,
                    time_limit=run.time_limit, workers=min(caps) if caps else None,
                    quiet=quiet,
                )
                done.append((run, summary))
    return done
