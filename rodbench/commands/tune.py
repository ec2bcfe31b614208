"""``rodbench tune``: tune a solver's hyperparameters on the training suite into a preset."""

from __future__ import annotations

import argparse
import sys

from rodbench.benchmark.presets import save_preset
from rodbench.benchmark.solver import available_solver
from rodbench.benchmark.suites import TEST_SUITES
from rodbench.benchmark.tuning import tune
from rodbench.commands.run import load_suite
from rodbench.defaults import (
    TUNE_BUDGET_WORK,
    TUNE_PRESET_NAME,
    TUNE_SUITE,
    TUNE_TIME_LIMIT_S,
    TUNE_TRIALS,
)
from rodbench.errors import InputError
from rodbench.validation import check_budgets


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "tune",
        help="tune a solver's hyperparameters into a named preset",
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


def _budget_text(evals: int | None, work: float | None, limit: float) -> str:
    parts = [f"{evals} evals" if evals is not None else "", f"{work:g} work" if work else ""]
    return ", ".join([*(x for x in parts if x), f"{limit:g} s"])


def run(args: argparse.Namespace) -> int:
    available_solver(args.solver)
    check_budgets(args.budget_evals, args.budget_work, args.time_limit)
    if not args.name.isidentifier():
        raise InputError(f"--name {args.name!r}: a preset name is letters, digits and _")
    work = args.budget_work
    if work is None and args.budget_evals is None:
        work = TUNE_BUDGET_WORK
    problems = load_suite(args.suite)
    if args.suite in TEST_SUITES:
        print(f"rodbench tune: suite {args.suite} is a test suite; a preset tuned on it is not "
              "a fair test there.", file=sys.stderr)
    result = tune(args.solver, problems, trials=args.trials, seed=args.seed,
                  budget_evals=args.budget_evals, budget_work=work, time_limit=args.time_limit)
    budget = _budget_text(args.budget_evals, work, args.time_limit)
    path = save_preset(args.solver, args.name, result.params, {
        "suite": args.suite,
        "n_problems": len(problems),
        "trials": result.trials,
        "budget": budget,
        "seconds": result.seconds,
        "score": result.score,
        "default_score": result.default_score,
        "seed": args.seed,
    }, args.presets)
    print(
        f"tuned {args.solver} on suite {args.suite} ({len(problems)} problems): "
        f"{result.trials} trials of {budget} per solve in {result.seconds:.0f} s; mean log10 "
        f"error {result.score:.3f} (defaults {result.default_score:.3f}).\n"
        f"preset: {path} (use it as {args.solver}:{args.name})"
    )
    return 0
