"""``rodbench tune``: tune a solver's hyperparameters on the training suite into a preset.

A wrapper of :func:`rodbench.tune_preset`.
"""

from __future__ import annotations

import argparse
import sys

from rodbench.benchmark.tuning import tune_preset
from rodbench.commands import SUMMARIES
from rodbench.defaults import (
    TUNE_BUDGET_WORK,
    TUNE_PRESET_NAME,
    TUNE_SUITE,
    TUNE_TIME_LIMIT_S,
    TUNE_TRIALS,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "tune",
        help=SUMMARIES["tune"],
        description="Tune the hyperparameters a solver declares in its search space with "
        "Optuna (TPE; the first trial is the defaults) on a training suite, scoring each "
        "parameter set by the mean log10 eq. (7) error over its problems under the given "
        "budget, and save the best as the preset SOLVER:NAME, which run --solvers and design "
        f"--solver accept. The default suite, {TUNE_SUITE}, shares no instance with the "
        "test suites.",
    )
    p.add_argument("solver", metavar="SOLVER", help="registered solver name")
    p.add_argument("--suite", metavar="NAME", default=TUNE_SUITE,
                   help=f"training suite (default {TUNE_SUITE})")
    p.add_argument("--trials", type=int, default=TUNE_TRIALS, metavar="K",
                   help=f"Optuna trials (default {TUNE_TRIALS})")
    p.add_argument("--budget-evals", type=int, metavar="N", help="forward solves per solve")
    p.add_argument("--budget-work", type=float, metavar="W",
                   help=f"work per solve in full-rod solves (default {TUNE_BUDGET_WORK:g} "
                   "when no budget is given)")
    p.add_argument("--time-limit", type=float, default=TUNE_TIME_LIMIT_S, metavar="S",
                   help=f"seconds per solve (default {TUNE_TIME_LIMIT_S:g})")
    p.add_argument("--name", default=TUNE_PRESET_NAME,
                   help=f"preset name (default {TUNE_PRESET_NAME})")
    p.add_argument("--presets", metavar="DIR",
                   help="preset folder (default $RODBENCH_PRESETS, else ./presets)")
    p.add_argument("--seed", type=int, default=0, help="seed of the sampler and the solves")
    p.set_defaults(func=run)


def _warn(message: str) -> None:
    print(f"rodbench tune: {message}", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    tuned = tune_preset(args.solver, args.suite, name=args.name, trials=args.trials,
                        seed=args.seed, budget_evals=args.budget_evals,
                        budget_work=args.budget_work, time_limit=args.time_limit,
                        presets=args.presets, warn=_warn)
    result = tuned.result
    print(
        f"tuned {tuned.solver} on suite {tuned.suite} ({tuned.n_problems} problems): "
        f"{result.trials} trials of {tuned.budget} per solve in {result.seconds:.0f} s; mean "
        f"log10 error {result.score:.3f} (defaults {result.default_score:.3f}).\n"
        f"preset: {tuned.path} (use it as {tuned.label})"
    )
    return 0
