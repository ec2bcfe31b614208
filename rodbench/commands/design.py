"""``rodbench design``: the natural shape that sags under gravity into a target shape.

A thin wrapper of :func:`rodbench.design`: the command reads its options, calls the function
(which does every check), writes the natural shape and, on request, the summary as JSON and
the figure.
"""

from __future__ import annotations

import argparse
import sys

from rodbench.commands import SUMMARIES
from rodbench.commands._common import (
    MISSED_STATUS,
    add_material_arguments,
    add_output_argument,
    check_input_file,
    check_inputs_kept,
    check_output_folder,
    material_keywords,
    save_plot,
)
from rodbench.commands._scene import add_scene_arguments, scene_keyword
from rodbench.defaults import (
    AUTO_SOLVER,
    CRITERIA,
    DESIGN_TIME_LIMIT_S,
    FABRICATION_TOLERANCE,
    INFEASIBLE_SOLVER,
    MARGIN,
    RADIUS_OVER_DL,
    SPACE_SOLVER,
    THICKNESS_SOLVER,
    THICKNESS_SPACE,
)
from rodbench.errors import InputError
from rodbench.jsonable import strict_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "design",
        help=SUMMARIES["design"],
        description="Read a target deformed shape as CSV (x,y a line, header optional; "
        "from the clamp to the free end) and write the natural (undeformed) "
        "shape whose static equilibrium under gravity matches it, in the same units and "
        "frame. The points are fitted as measurements (clamp, length and noise fitted unless "
        "given). When the design misses the target (no rod holds it, the rod loaded from "
        "its natural shape settles elsewhere, or the budget runs out), says by how much and "
        "why on stderr (the first line says it, the lines after give the details), writes "
        "the closest design that holds with the stiffness margin and exits with status 5; "
        "says so too where the natural or deformed shape passes through itself "
        "at the rod's radius. With --resample the polyline is "
        "resampled instead, and the default solver smooths to the noise it estimates.",
    )
    p.add_argument("target", metavar="TARGET.csv", help="target deformed shape")
    add_output_argument(p, metavar="NATURAL.csv", required=True,
                        help="where to write the natural shape")
    add_material_arguments(p)
    p.add_argument("--solver", metavar="NAME", default="auto",
                   help=f"solver (default auto: {AUTO_SOLVER} where a rod holds the target and "
                   f"the loaded rod reaches it, else {INFEASIBLE_SOLVER}; see: rodbench list "
                   "solvers); SOLVER:PRESET uses a preset written by rodbench tune (e.g. ga:tuned)")
    measured = p.add_argument_group(
        "measurement", "without --resample the points are observations of the rod, fitted "
        "node to node when about one edge apart, else by their distance to the rod's curve")
    measured.add_argument("--n-nodes", type=int, metavar="N",
                          help="nodes of the rod (default: one per point, 101 past 1001 points)")
    measured.add_argument("--length", type=float, metavar="L",
                          help="rod length, the target's units (default: fitted)")
    measured.add_argument("--clamp-point", metavar="X,Y",
                          help="clamp position, the target's units (default: fitted)")
    measured.add_argument("--clamp-angle", type=float, metavar="RAD",
                          help="clamp angle, radians (default: fitted)")
    measured.add_argument("--noise", type=float, metavar="SIGMA",
                          help="noise per coordinate, the target's units (default: estimated "
                          "by generalised cross-validation)")
    p.add_argument("--radius-over-dl", type=float, metavar="R",
                   help="rod radius over edge length for the self-contact check with "
                   f"--dl-over-lgb (default: {RADIUS_OVER_DL:g} assumed, the paper's rods, and "
                   "contact only reported; given, a design that passes through itself is "
                   "replaced by the closest one found clear of itself)")
    add_scene_arguments(p)
    p.add_argument("--criterion", choices=CRITERIA, default="least-stress",
                   help="with --far-end, how the design is chosen among the exact designs "
                   "(the far support's reaction is free): least-stress, the least sum of "
                   "squared bending moments once assembled (default), or straightest, the "
                   "natural shape closest to straight")
    p.add_argument("--fabrication-tolerance", type=float, default=FABRICATION_TOLERANCE,
                   metavar="TOL",
                   help="with a material: the largest distance of the made rod from the target, "
                   f"over L, that reaches it (default {FABRICATION_TOLERANCE:g})")
    p.add_argument("--margin", type=float, default=MARGIN, metavar="M",
                   help="relative error of Young's modulus the design must tolerate "
                   f"(default {MARGIN:g})")
    p.add_argument("--budget-evals", type=int, metavar="N", help="largest number of forward solves")
    p.add_argument("--budget-work", type=float, metavar="W",
                   help="largest work in full-rod solves (an n-node sub-rod solve counts n/N)")
    p.add_argument("--time-limit", type=float, metavar="S",
                   help=f"wall-time budget, seconds (default {DESIGN_TIME_LIMIT_S:g} when no "
                   "budget is given; solvers spend what they are given unless they reach the "
                   "target or a stationary point first)")
    p.add_argument("--seed", type=int, default=0, help="seed of randomised solvers (default 0)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the target, the deformed design, the natural shape and the "
                   "turning angles")
    p.add_argument("--space", metavar="SPACE",
                   help="design in a space a workshop can make: arcs:K (K circular arcs, "
                   "lengths and curvatures free) or spline:K (natural curvature a spline "
                   f"through K values); solver auto runs {SPACE_SOLVER} there, and the summary "
                   "gives the parameters (for arcs, each arc's length and radius); or "
                   "thickness, a radius per edge of a rod of given --youngs-modulus and "
                   f"--density, by the bottom-up moment balance ({THICKNESS_SOLVER})")
    p.add_argument("--radius-range", metavar="R_MIN,R_MAX",
                   help="with --space thickness: bounds on every edge's radius, m")
    p.add_argument("--natural", metavar="NATURAL.csv",
                   help="with --space thickness: the given natural shape (default straight)")
    p.add_argument("--export", action="append", default=[], metavar="NATURAL.svg|.stl|.csv",
                   help="also write the natural shape to make it from, coordinates read as "
                   "metres: .svg at 1:1 in mm stroked with the rod's diameter, .stl a "
                   "watertight tube of its radius; with --space arcs:K, .csv the table of "
                   "arcs (start, length, radius, curvature, turns; the shape's units); repeat "
                   "for several")
    p.add_argument("--json", action="store_true",
                   help="write the summary to stdout as one JSON object")
    p.set_defaults(func=run)


def _radius_range(text: str | None) -> tuple[float, float] | None:
    """``R_MIN,R_MAX`` as two numbers, or None."""
    if text is None:
        return None
    try:
        low, high = (float(v) for v in text.split(","))
    except ValueError:
        raise InputError(f"--radius-range takes R_MIN,R_MAX in m, got {text!r}") from None
    return low, high


def run_thickness(args: argparse.Namespace) -> int:
    """``design --space thickness``: the radius per edge, written beside the natural shape."""
    given = [option for option, value in (
        ("--dl-over-lgb", args.dl_over_lgb), ("--radius", args.radius), ("--plot", args.plot),
        ("--export", args.export or None), ("--n-nodes", args.n_nodes),
        ("--length", args.length), ("--clamp-point", args.clamp_point),
        ("--clamp-angle", args.clamp_angle), ("--noise", args.noise),
        ("--yield-strain", args.yield_strain)) if value is not None]
    if scene_keyword(args)["scene"] is not None:
        given.append("a scene")
    if args.solver != "auto":
        given.append("--solver")
    if given:
        raise InputError(f"--space thickness designs a radius per edge of an equally spaced "
                         f"target for --youngs-modulus and --density alone; drop {given[0]}")
    if args.youngs_modulus is None or args.density is None:
        raise InputError("--space thickness needs the material: --youngs-modulus and --density")
    check_input_file(args.target)
    from rodbench.api import design
    from rodbench.model.geometry import write_shape_csv

    made = design(args.target, space=THICKNESS_SPACE,
                  rod={"youngs_modulus": args.youngs_modulus, "density": args.density,
                       "gravity": args.gravity},
                  natural=args.natural, resample=args.resample,
                  radius_range=_radius_range(args.radius_range))
    write_shape_csv(args.output, made.natural_xy)
    print(strict_json(made.to_dict()) if args.json else f"wrote {args.output}: {made}")
    for what, found in (("natural", made.natural_self_contact),
                        ("deformed", made.deformed_self_contact)):
        if found:
            print(f"rodbench design: {args.target}: the {what} shape passes through itself at "
                  "the largest radius.", file=sys.stderr)
    return 0 if made.result.ok else MISSED_STATUS


def run(args: argparse.Namespace) -> int:
    check_output_folder("-o", args.output)
    check_inputs_kept(args)
    if args.space == THICKNESS_SPACE:
        return run_thickness(args)
    for option in ("radius_range", "natural"):
        if getattr(args, option) is not None:
            raise InputError(f"--{option.replace('_', '-')} goes with --space thickness")
    check_output_folder("--plot", args.plot)
    tables = [path for path in args.export if path.lower().endswith(".csv")]
    if tables and not (args.space or "").startswith("arcs"):
        raise InputError(f"--export {tables[0]}: an arc table needs --space arcs:K")
    check_input_file(args.target)
    from rodbench.api import design
    from rodbench.model.geometry import write_shape_csv
    from rodbench.pipeline.export import check_export, export_shape
    from rodbench.pipeline.space import arc_lines, write_arcs_csv

    for path in args.export:
        if path not in tables:
            check_export(path)
    result = design(
        args.target,
        **material_keywords(args),
        solver=args.solver,
        budget_evals=args.budget_evals,
        budget_work=args.budget_work,
        time_limit=args.time_limit,
        seed=args.seed,
        resample=args.resample,
        noise=args.noise,
        margin=args.margin,
        n_nodes=args.n_nodes,
        length=args.length,
        clamp_point=None if args.clamp_point is None else args.clamp_point.split(","),
        clamp_angle=args.clamp_angle,
        radius_over_dl=args.radius_over_dl,
        **scene_keyword(args),
        criterion=args.criterion,
        space=args.space,
        fabrication_tolerance=args.fabrication_tolerance,
    )
    write_shape_csv(args.output, result.natural_xy)
    for path in args.export:
        if path in tables:
            write_arcs_csv(path, result.space)
        else:
            export_shape(path, result.natural_xy, result.contact.radius.radius)
    if args.plot is not None:
        save_plot(args.plot, result.plot())
    if args.json:
        print(strict_json(result.to_dict()))
    else:
        print(f"wrote {args.output}: {result}")
        if result.held:
            print(f"held at both ends: {result.message}")
        for line in arc_lines(result.space):
            print(line)
    if result.verdict:
        from rodbench.pipeline.verdict import written_words

        wrote = written_words(result.reached, result.natural_turning, result.n_evals,
                              result.solver, result.message)
        headline, _, details = result.verdict.partition("\n")
        print(f"rodbench design: {args.target}: {headline}; {wrote}.", file=sys.stderr)
        for line in details.splitlines():
            print(f"  {line}", file=sys.stderr)
    return 0 if result.reached else MISSED_STATUS
