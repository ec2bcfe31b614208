"""``rodbench reference``: run an experiment file and rebuild its report.

The experiment file (:mod:`rodbench.runner.experiment`; default ``reports/experiment.toml``,
the committed reference experiment) declares the runs; every run skips the tasks its folder
already holds, so the command resumes an interrupted experiment. The report of all its run
folders is written where the file's ``report`` says.
"""

from __future__ import annotations

import argparse
import os
import time

from rodbench.commands import SUMMARIES
from rodbench.runner.experiment import load_experiment, run_experiment
from rodbench.validation import argument_type

EXPERIMENT_FILE = "reports/experiment.toml"
"""The committed reference experiment, relative to the repository's root."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "reference",
        help=SUMMARIES["reference"],
        description="Run every run an experiment file declares (suite, solvers, budget, "
        "seeds: its seeds for randomised solvers, deterministic_seeds for deterministic "
        "ones) into its run folders, skipping the tasks they already hold, then write the "
        "report of all of them where the file's report key says.",
    )
    p.add_argument("experiment", nargs="?", default=EXPERIMENT_FILE, metavar="FILE",
                   help=f"experiment file, TOML (default {EXPERIMENT_FILE})")
    p.add_argument("--workers", type=argument_type(1), metavar="W",
                   help="tasks in parallel at most (default: the available CPUs)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    experiment = load_experiment(args.experiment)
    start = time.perf_counter()
    for item, summary in run_experiment(experiment, workers=args.workers, quiet=args.quiet):
        print(f"{item.name}: ran {summary.n_run} of {summary.n_tasks} tasks in "
              f"{summary.wall_time_s:.0f} s ({summary.n_skipped} already in "
              f"{os.fspath(item.folder)})")
    print(f"experiment {os.fspath(experiment.path)}: {time.perf_counter() - start:.0f} s")
    if experiment.report is not None:
        from rodbench.report import build_report

        print(f"report: {build_report(experiment.folders, experiment.report)}")
    return 0
