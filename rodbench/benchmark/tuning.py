"""Hyperparameter tuning of a solver on training problems, with Optuna.

The score of a parameter set is the mean over the training problems of ``log10`` of the
design's eq. (7) error (plus :data:`~rodbench.benchmark.objective.PENALTY` when the design is
not a converged, stable equilibrium), each run under the same budget as a benchmark task: a
log-error mean weighs a gain from 1e-3 to 1e-4 like one from 1e-8 to 1e-9. The first trial is
the solver's defaults, so the tuned preset scores at least as well on the training problems.
The solves run in this process on one numba thread, as the runner's workers run them.
"""

from __future__ import annotations

import math
import os
import time
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numba

from rodbench.benchmark.objective import PENALTY
from rodbench.benchmark.presets import save_preset
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Range
from rodbench.benchmark.solver import available_solver, run_solver, solver_registry
from rodbench.benchmark.suites import TEST_SUITES, load_suite
from rodbench.defaults import (
    TUNE_BUDGET_WORK,
    TUNE_PRESET_NAME,
    TUNE_SUITE,
    TUNE_TIME_LIMIT_S,
    TUNE_TRIALS,
)
from rodbench.errors import InputError
from rodbench.validation import check_budgets


@contextmanager
def quiet_optuna() -> Iterator[Any]:
    """Import optuna with its logging at WARNING; restore the former verbosity after.

    Shared by the tuning study here and the Optuna solvers, whose trials would otherwise each
    log a line.
    """
    import optuna

    verbosity = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        yield optuna
    finally:
        optuna.logging.set_verbosity(verbosity)


ERROR_FLOOR = 1e-17
"""Errors below this count as this in the log-error score (round-off)."""


@dataclass(frozen=True)
class TuneResult:
    """The best parameters found, their score, the defaults' score, and the cost."""

    params: dict[str, Any]
    score: float
    default_score: float
    trials: int
    seconds: float


def score_params(
    solver: str, params: Mapping[str, Any], problems: Sequence[Problem], seed: int,
    budgets: Mapping[str, Any],
) -> float:
    """Mean ``log10`` error (penalised where the design is not stable) over ``problems``."""
    logs = []
    for k, problem in enumerate(problems):
        result = run_solver(solver, problem, params=params, seed=seed + k, **budgets)
        score = result.score
        error = score.error + (0.0 if score.converged and score.stable else PENALTY)
        logs.append(math.log10(max(error, ERROR_FLOOR)) if math.isfinite(error) else 1.0)
    return sum(logs) / len(logs)


def _default(value: Any, space: Any) -> bool:
    """The default lies in the search range, so it can be the first trial."""
    if isinstance(space, Range):
        return isinstance(value, int | float) and space.low <= value <= space.high
    return value in space.options


def tune(
    solver: str,
    problems: Sequence[Problem],
    *,
    trials: int,
    seed: int = 0,
    budget_evals: int | None = None,
    budget_work: float | None = None,
    time_limit: float | None = None,
) -> TuneResult:
    """Tune ``solver``'s ``search_space`` by TPE for ``trials`` trials on ``problems``.

    Raises
    ------
    InputError
        When the solver declares no search space or ``trials`` is below 1.
    """
    cls = solver_registry[solver]
    if not cls.search_space:
        raise InputError(f"solver {solver!r} declares no search space to tune")
    if trials < 1:
        raise InputError(f"the number of trials must be at least 1, got {trials}")
    budgets = {"budget_evals": budget_evals, "budget_work": budget_work,
               "time_limit": time_limit}
    start = time.perf_counter()
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        best, default_score = _study(cls, solver, problems, trials, seed, budgets)
    finally:
        numba.set_num_threads(threads)
    return TuneResult(dict(best.params), float(best.value), default_score, trials,
                      time.perf_counter() - start)


def _study(
    cls: Any, solver: str, problems: Sequence[Problem], trials: int, seed: int,
    budgets: Mapping[str, Any],
) -> tuple[Any, float]:
    """Run the study; returns its best trial and the score of the defaults (trial 0)."""
    with quiet_optuna() as optuna:
        space = {name: r.distribution(optuna) for name, r in cls.search_space.items()}
        study = optuna.create_study(direction="minimize",
                                    sampler=optuna.samplers.TPESampler(seed=seed))
        defaults = {k: cls.parameters[k] for k, r in cls.search_space.items()
                    if _default(cls.parameters[k], r)}
        study.enqueue_trial(defaults, skip_if_exists=False)
        default_score = math.nan
        for _ in range(trials):
            trial = study.ask(space)
            value = score_params(solver, trial.params, problems, seed, budgets)
            if trial.number == 0:
                default_score = value
            study.tell(trial, value)
        return study.best_trial, default_score


@dataclass(frozen=True)
class TunedPreset:
    """A preset written by :func:`tune_preset`: where it is, and how it was found."""

    path: Path
    solver: str
    name: str
    suite: str
    n_problems: int
    budget: str
    seed: int
    result: TuneResult

    @property
    def label(self) -> str:
        """``SOLVER:NAME``, the label ``run`` and ``design`` accept for this preset."""
        return f"{self.solver}:{self.name}"


def budget_text(budget_evals: int | None, budget_work: float | None, time_limit: float) -> str:
    """The budget of each solve in words, as a preset records it (``120 evals, 10 s``)."""
    parts = [f"{budget_evals} evals" if budget_evals is not None else "",
             f"{budget_work:g} work" if budget_work else ""]
    return ", ".join([*(part for part in parts if part), f"{time_limit:g} s"])


def tune_preset(
    solver: str,
    suite: str = TUNE_SUITE,
    *,
    name: str = TUNE_PRESET_NAME,
    trials: int = TUNE_TRIALS,
    seed: int = 0,
    budget_evals: int | None = None,
    budget_work: float | None = None,
    time_limit: float = TUNE_TIME_LIMIT_S,
    presets: str | os.PathLike[str] | None = None,
    warn: Callable[[str], None] | None = None,
) -> TunedPreset:
    """Tune a solver on a named suite (:func:`tune`) and save the best as a preset.

    Parameters
    ----------
    solver : str
        A registered solver that declares a search space.
    suite : str
        The training suite; default ``train``, which shares no instance with the test suites.
    name : str
        The preset's name (letters, digits and ``_``): the solver runs with it as
        ``SOLVER:NAME``.
    trials : int
        Optuna trials; the first is the solver's defaults.
    seed : int
        Seed of the sampler and of the solves.
    budget_evals, budget_work, time_limit : optional
        The budget of each solve; with neither of the first two given,
        :data:`rodbench.defaults.TUNE_BUDGET_WORK` of work.
    presets : path-like, optional
        The preset folder (default ``$RODBENCH_PRESETS``, else ``./presets``).
    warn : callable, optional
        Called with one sentence when ``suite`` is a test suite, on which a preset is not a
        fair test; default :func:`warnings.warn`.

    Returns
    -------
    TunedPreset
        The preset's path and label, and the tuning's scores, trials and time.

    Raises
    ------
    InputError
        For an unknown or unavailable solver, one with no search space, a bad budget or
        preset name, an unknown suite, or a preset folder that cannot be written.
    """
    available_solver(solver)
    check_budgets(budget_evals, budget_work, time_limit)
    if not name.isidentifier():
        raise InputError(f"{name!r} is not a preset name: a preset name is letters, digits and _")
    if budget_work is None and budget_evals is None:
        budget_work = TUNE_BUDGET_WORK
    problems = load_suite(suite)
    if suite in TEST_SUITES:
        message = (f"suite {suite} is a test suite; a preset tuned on it is not a fair test "
                   "there.")
        if warn is None:
            warnings.warn(message, UserWarning, stacklevel=2)
        else:
            warn(message)
    result = tune(solver, problems, trials=trials, seed=seed, budget_evals=budget_evals,
                  budget_work=budget_work, time_limit=time_limit)
    budget = budget_text(budget_evals, budget_work, time_limit)
    path = save_preset(solver, name, result.params, {
        "suite": suite,
        "n_problems": len(problems),
        "trials": result.trials,
        "budget": budget,
        "seconds": result.seconds,
        "score": result.score,
        "default_score": result.default_score,
        "seed": seed,
    }, presets)
    return TunedPreset(path, solver, name, suite, len(problems), budget, seed, result)
