"""``rodbench design``: the natural shape that sags under gravity into a target shape."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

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
from rodbench.model.geometry import (
    check_shape,
    read_shape_csv,
    turning_to_xy,
    write_shape_csv,
)
from rodbench.model.inextensible import solve_static
from rodbench.model.inverse import natural_from_target
from rodbench.model.margin import DEFAULT_MARGIN, check_margin
from rodbench.model.measured import MeasuredFit, fit_measured

DEFAULT_SOLVER = "auto"
"""The closed form (``statics``) where a rod holds the fitted target, else ``closest-stable``:
round-off on targets a rod can hold, the closest design that holds with the margin on others."""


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
                   help=f"solver (default {DEFAULT_SOLVER}: statics where a rod holds the "
                   "target, else closest-stable; see: rodbench list solvers)")
    measured = p.add_argument_group(
        "measurement", "without --resample the points are observations of the rod, fitted "
        "node to node when about one edge apart, else by their distance to the rod's curve")
    measured.add_argument("--n-nodes", type=int, metavar="N",
                          help="nodes of the rod (default: one per point)")
    measured.add_argument("--length", type=float, metavar="L",
                          help="rod length, the target's units (default: fitted)")
    measured.add_argument("--clamp-point", metavar="X,Y",
                          help="clamp position, the target's units (default: fitted)")
    measured.add_argument("--clamp-angle", type=float, metavar="RAD",
                          help="clamp angle, radians (default: fitted)")
    measured.add_argument("--noise", type=float, metavar="SIGMA",
                          help="noise per coordinate, the target's units (default: estimated; "
                          "0 for points equally spaced to 1e-6)")
    p.add_argument("--margin", type=float, default=DEFAULT_MARGIN, metavar="M",
                   help="relative error of Young's modulus the design must tolerate when no rod "
                   f"holds the target (default {DEFAULT_MARGIN:g})")
    p.add_argument("--budget-evals", type=int, metavar="N", help="largest number of forward solves")
    p.add_argument("--time-limit", type=float, metavar="S", help="wall-time budget, seconds")
    p.add_argument("--seed", type=int, default=0, help="seed of randomised solvers (default 0)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the target, the deformed design, the natural shape and the "
                   "turning angles")
    p.add_argument("--json", action="store_true",
                   help="write the summary to stdout as one JSON object")
    p.set_defaults(func=run)


def _check_solver(name: str) -> None:
    try:
        cls = registry[name]
    except KeyError as exc:
        raise InputError(exc.args[0]) from None
    if not cls.available():
        raise InputError(f"solver {name!r} needs {', '.join(cls.requires)}, which is not installed")


def _check_arguments(args: argparse.Namespace) -> None:
    if args.budget_evals is not None and args.budget_evals < 1:
        raise InputError(f"--budget-evals must be at least 1, got {args.budget_evals}")
    if args.time_limit is not None and not (math.isfinite(args.time_limit) and args.time_limit > 0):
        raise InputError(f"--time-limit must be positive and finite, got {args.time_limit:g}")
    if not (math.isfinite(args.margin) and 0.0 <= args.margin < 1.0):
        raise InputError(f"--margin must be in [0, 1), got {args.margin:g}")
    if args.solver != DEFAULT_SOLVER:
        _check_solver(args.solver)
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


def _summary(result: SolveResult, stable_target: bool) -> dict:
    return {
        "solver": result.solver,
        "error": result.score.error,
        "max_deviation": result.score.max_deviation,
        "stable_target": stable_target,
        "n_evals": result.n_evals,
        "wall_time_s": result.wall_time_s,
    }


def _clamp_point(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise InputError(f"--clamp-point must be two numbers X,Y, got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"--clamp-point must be finite, got {text!r}")
    return x, y


def _observed_shape(args: argparse.Namespace) -> tuple[Shape, MeasuredFit]:
    """The rod fitted to the target's points as observations (:mod:`rodbench.model.measured`)."""
    points = read_shape_csv(args.target)
    try:
        points = check_shape(points, require_equal_spacing=False)
    except InputError as exc:
        raise InputError(f"{args.target}: {exc}") from None
    fit = fit_measured(points, n_nodes=args.n_nodes, length=args.length,
                       clamp_point=_clamp_point(args.clamp_point),
                       clamp_angle=args.clamp_angle, noise=args.noise)
    shape = Shape(xy=fit.xy, origin=fit.clamp_point, theta0=fit.clamp_angle,
                  turning=fit.turning, dl=fit.dl)
    return shape, fit


def _measurement(fit: MeasuredFit) -> dict:
    return {
        "noise": fit.noise,
        "noise_estimated": fit.noise_estimated,
        "clamp_point": [float(v) for v in fit.clamp_point],
        "clamp_angle": fit.clamp_angle,
        "clamp_fitted": fit.clamp_point_fitted or fit.clamp_angle_fitted,
        "node_to_node": fit.node_to_node,
        "alpha": fit.alpha,
    }


def run(args: argparse.Namespace) -> int:
    fit = None
    if args.resample is None:
        shape, fit = _observed_shape(args)
    else:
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
    solver = args.solver
    if solver == DEFAULT_SOLVER:
        solver = "statics" if stable_target else "closest-stable"
    parameters = registry[solver].parameters
    params = {"margin": args.margin} if "margin" in parameters else {}
    if args.resample is not None and "noise" in parameters:
        params["noise"] = "auto"
    result = run_solver(
        solver,
        problem,
        params=params,
        seed=args.seed,
        budget_evals=args.budget_evals,
        time_limit=args.time_limit,
    )
    natural_xy = shape.to_frame(turning_to_xy(result.natural, shape.theta0))
    write_shape_csv(args.output, natural_xy)
    if args.plot is not None:
        deformed = solve_static(result.natural, problem.dl_over_lgb, shape.theta0)
        _plot(args.plot, shape, result.natural, natural_xy, deformed)
    summary = _summary(result, stable_target)
    margin = check_margin(result.natural, problem.dl_over_lgb, args.margin,
                          lambda x, d: solve_static(x, d, shape.theta0))
    summary.update(margin=args.margin, margin_held=margin.holds)
    if fit is not None:
        summary.update(_measurement(fit))
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"wrote {args.output}: {shape.xy.shape[0]} nodes, dl/L_gb = "
            f"{material.dl_over_lgb:.4g}, solver {result.solver}, error {result.score.error:.3g} "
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
