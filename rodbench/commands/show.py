"""``rodbench show PROBLEM``: plot a problem's target (and what else is known) to a PNG."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.commands._scene import draw_scene
from rodbench.model.geometry import turning_to_xy


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "show",
        help="plot a problem's target shape to a PNG",
        description="Plot the target deformed shape of a problem, with its true natural shape "
        "where known and the clean target of noisy instances. PROBLEM is family/instance or "
        "family/instance@seed (see 'rodbench list instances FAMILY' for the ids).",
    )
    p.add_argument("problem", metavar="PROBLEM", help="family/instance[@seed]")
    p.add_argument("-o", "--output", metavar="FILE.png",
                   help="where to write the plot (default: FAMILY_INSTANCE.png here)")
    p.set_defaults(func=run)


def plot_problem(problem: Problem, path: Path) -> None:
    """Draw the target, the clean target, the measured polyline and the natural shape (dl)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 5.6))
    ax = fig.subplots()
    if problem.natural is not None:
        natural = turning_to_xy(problem.natural, problem.theta0, origin=tuple(problem.target[0]))
        ax.plot(*natural.T, "-", color="0.6", lw=1.2, label="true natural (undeformed)")
    if problem.clean_target is not None:
        ax.plot(*problem.clean_target.T, "-", color="tab:green", lw=1.2, label="clean target")
    if "polyline" in problem.tags:
        ax.plot(*np.asarray(problem.tags["polyline"]).T, "x", color="tab:orange", ms=4,
                label="measured points")
    ax.plot(*problem.target.T, ".-", color="tab:blue", ms=3, lw=0.8, label="target (deformed)")
    ax.plot(*problem.target[:2].T, "-", color="k", lw=3, label="clamped edge")
    draw_scene(ax, problem.scene, problem.target)
    feasible = {True: "feasible", False: "infeasible", None: "feasibility unknown"}
    scene = "" if problem.scene is None else f"\n{problem.scene.describe()}"
    ax.set_title(f"{problem.name}@{problem.seed}: N = {problem.n_nodes}, "
                 f"dl/L_gb = {problem.dl_over_lgb:.4g}, {feasible[problem.feasible]}{scene}",
                 fontsize=10)
    ax.set_xlabel("x / dl")
    ax.set_ylabel("y / dl")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def run(args: argparse.Namespace) -> int:
    from rodbench.benchmark.suites import get_problem

    problem = get_problem(args.problem)
    default = f"{problem.family}_{problem.instance}.png"
    path = Path(args.output if args.output is not None else default)
    plot_problem(problem, path)
    extra = "" if problem.natural is None else ", true natural shape"
    if problem.clean_target is not None:
        extra += ", clean target"
    spread = float(np.ptp(problem.target, axis=0).max())
    print(f"wrote {path}: {problem.name}, {problem.n_nodes} nodes, extent {spread:.3g} dl, "
          f"target{extra}")
    return 0
