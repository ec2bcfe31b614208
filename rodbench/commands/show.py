"""``rodbench show PROBLEM``: plot a problem's target (and what else is known) to a PNG.

The figure is :func:`rodbench.problem_figure`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from rodbench.benchmark.drawing import problem_figure
from rodbench.benchmark.suites import get_problem
from rodbench.commands import SUMMARIES
from rodbench.commands._common import add_output_argument, save_plot


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "show",
        help=SUMMARIES["show"],
        description="Plot the target deformed shape of a problem, with its true natural shape "
        "where known and the clean target of noisy instances. PROBLEM is family/instance or "
        "family/instance@seed (see 'rodbench list instances FAMILY' for the ids).",
    )
    p.add_argument("problem", metavar="PROBLEM", help="family/instance[@seed]")
    add_output_argument(p, metavar="FILE.png",
                        help="where to write the plot (default: FAMILY_INSTANCE.png here)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    problem = get_problem(args.problem)
    default = f"{problem.family}_{problem.instance}.png"
    path = Path(args.output if args.output is not None else default)
    save_plot(path, problem_figure(problem), option="-o")
    extra = "" if problem.natural is None else ", true natural shape"
    if problem.clean_target is not None:
        extra += ", clean target"
    spread = float(np.ptp(problem.target, axis=0).max())
    print(f"wrote {path}: {problem.name}, {problem.n_nodes} nodes, extent {spread:.3g} dl, "
          f"target{extra}")
    return 0
