"""``rodbench design``: the natural shape that sags under gravity into a target shape."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from rodbench.benchmark.presets import split_label
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult, registry, run_solver
from rodbench.commands._common import (
    Shape,
    add_material_arguments,
    read_shape,
    resolve_material,
)
from rodbench.errors import InputError
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.model.inverse import natural_from_target
from rodbench.runner.tasks import resolve_preset

DEFAULT_TIME_LIMIT_S = 10.0
"""Time budget of a design given no budget: a solver that cannot reach the target (no rod
holds it, or a heuristic) spends it searching for a closer design."""
DEFAULT_SOLVER = "gauss-newton"
"""Levenberg-Marquardt with the exact Jacobian from the closed-form start: round-off accuracy
on targets a rod can hold, the closest stable design on the others."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "design",
        help="find the natural shape that deforms into a target under gravity",
        description="Read a target deformed shape as CSV (header x,y, node 0 clamped, first "
        "edge clamped, equal spacing unless --resample) and write the natural (undeformed) "
        "shape whose static equilibrium under gravity matches it, in the same units and "
        "frame. When no rod can hold the target, says so on stderr and still writes the "
        "closest design found. With --resample the target counts as measured: the default "
        "solver then smooths the design to the noise level it estimates from the target.",
    )
    p.add_argument("target", metavar="TARGET.csv", help="target deformed shape")
    p.add_argument("-o", "--output", metavar="NATURAL.csv", required=True,
                   help="where to write the natural shape")
    add_material_arguments(p)
    p.add_argument("--solver", metavar="NAME", default=DEFAULT_SOLVER,
                   help=f"solver (default {DEFAULT_SOLVER}; see: rodbench list solvers); "
                   "SOLVER:PRESET uses a preset written by rodbench tune (e.g. ga:tuned)")
    p.add_argument("--budget-evals", type=int, metavar="N", help="largest number of forward solves")
    p.add_argument("--budget-work", type=float, metavar="W",
                   help="largest work in full-rod solves (an n-node sub-rod solve counts n/N)")
    p.add_argument("--time-limit", type=float, metavar="S",
                   help=f"wall-time budget, seconds (default {DEFAULT_TIME_LIMIT_S:g} when no "
                   "budget is given; solvers spend what they are given unless they reach the "
                   "target or a stationary point first)")
    p.add_argument("--seed", type=int, default=0, help="seed of randomised solvers (default 0)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the target, the deformed design, the natural shape and the "
                   "turning angles")
    p.add_argument("--json", action="store_true",
                   help="write the summary to stdout as one JSON object")
    p.set_defaults(func=run)


def _check_arguments(args: argparse.Namespace) -> None:
    if args.budget_evals is not None and args.budget_evals < 1:
        raise InputError(f"--budget-evals must be at least 1, got {args.budget_evals}")
    if args.budget_work is not None and not (math.isfinite(args.budget_work)
                                             and args.budget_work >= 1):
        raise InputError(f"--budget-work must be at least 1 and finite, got {args.budget_work:g}")
    if args.time_limit is not None and not (math.isfinite(args.time_limit) and args.time_limit > 0):
        raise InputError(f"--time-limit must be positive and finite, got {args.time_limit:g}")
    try:
        cls = registry[split_label(args.solver)[0]]
    except KeyError as exc:
        raise InputError(exc.args[0]) from None
    if not cls.available():
        raise InputError(
            f"solver {args.solver!r} needs {', '.join(cls.requires)}, which is not installed"
        )
    for option, path in (("-o", args.output), ("--plot", args.plot)):
        if path is not None and not Path(path).resolve().parent.is_dir():
            raise InputError(f"{option} {path}: its folder does not exist")


def _plot(
    path: str, shape: Shape, natural: np.ndarray, natural_xy: np.ndarray, deformed: Equilibrium
) -> None:
    """Target, deformed design and natural shape beside the turning angles along the rod."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4.5), layout="constrained")
    shapes, angles = fig.subplots(1, 2)
    shapes.plot(*shape.xy.T, "o", ms=3, color="black", label="target")
    shapes.plot(*shape.to_frame(deformed.xy).T, "-", color="tab:red", label="design, deformed")
    shapes.plot(*natural_xy.T, "--", color="tab:blue", label="design, natural")
    shapes.set_aspect("equal", adjustable="datalim")
    shapes.set(xlabel="x", ylabel="y", title="shapes")
    shapes.legend()
    nodes = np.arange(1, natural.size + 1)
    angles.plot(nodes, shape.turning, "o", ms=3, color="black", label="target")
    angles.plot(nodes, deformed.turning, "-", color="tab:red", label="design, deformed")
    angles.plot(nodes, natural, "--", color="tab:blue", label="design, natural")
    angles.set(xlabel="node", ylabel="turning angle, rad", title="turning angles")
    angles.legend()
    try:
        fig.savefig(path, dpi=120)
    except (OSError, ValueError) as exc:
        raise InputError(f"--plot {path}: cannot write the plot ({exc})") from None


def _summary(result: SolveResult, label: str, stable_target: bool) -> dict:
    return {
        "solver": label,
        "error": result.score.error,
        "max_deviation": result.score.max_deviation,
        "stable_target": stable_target,
        "n_evals": result.n_evals,
        "wall_time_s": result.wall_time_s,
    }


def _time_limit(args: argparse.Namespace) -> float | None:
    """``--time-limit``, else :data:`DEFAULT_TIME_LIMIT_S` when no other budget is given."""
    if args.time_limit is None and args.budget_evals is None and args.budget_work is None:
        return DEFAULT_TIME_LIMIT_S
    return args.time_limit


def run(args: argparse.Namespace) -> int:
    shape = read_shape(args.target, args.resample)
    material = resolve_material(args, shape.dl)
    _check_arguments(args)
    problem = Problem(
        family="design",
        instance=Path(args.target).stem,
        seed=args.seed,
        target=(shape.xy - shape.origin) / shape.dl,
        dl_over_lgb=material.dl_over_lgb,
    )
    stable_target = natural_from_target(problem.target, problem.dl_over_lgb).stable
    solver, preset = resolve_preset(args.solver)
    measured = args.resample is not None and "noise" in registry[solver].parameters
    params = {**(preset["params"] if preset else {}), **({"noise": "auto"} if measured else {})}
    result = run_solver(
        solver,
        problem,
        params=params,
        seed=args.seed,
        budget_evals=args.budget_evals,
        time_limit=_time_limit(args),
        budget_work=args.budget_work,
    )
    natural_xy = shape.to_frame(turning_to_xy(result.natural, shape.theta0))
    write_shape_csv(args.output, natural_xy)
    if args.plot is not None:
        deformed = solve_static(result.natural, problem.dl_over_lgb, shape.theta0)
        _plot(args.plot, shape, result.natural, natural_xy, deformed)
    summary = _summary(result, args.solver, stable_target)
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"wrote {args.output}: {shape.xy.shape[0]} nodes, dl/L_gb = "
            f"{material.dl_over_lgb:.4g}, solver {args.solver}, error {result.score.error:.3g} "
            f"(eq. 7), max deviation {result.score.max_deviation:.3g} L, "
            f"{result.n_evals} forward solves, {result.wall_time_s:.3g} s"
        )
    if not stable_target:
        print(
            f"rodbench design: no rod can hold {args.target} as a stable equilibrium at "
            f"dl/L_gb = {material.dl_over_lgb:.4g}; wrote the closest design found "
            f"(error {result.score.error:.3g}).",
            file=sys.stderr,
        )
    return 0
