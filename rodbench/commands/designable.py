"""``rodbench designable``: the range of dl/L_gb, and the materials, that can make a target.

A thin wrapper of :func:`rodbench.designable`: the command reads its options, calls the
function (which does every check) and prints the range, the material answers and, on request,
the JSON summary and the figure.
"""

from __future__ import annotations

import argparse

from rodbench.commands import SUMMARIES
from rodbench.commands._common import (
    add_yield_strain_argument,
    check_input_file,
    check_output_folder,
    save_plot,
)
from rodbench.defaults import DESIGNABLE_RADIUS_BOUNDS, MARGIN, RADIUS_OVER_DL
from rodbench.jsonable import strict_json
from rodbench.model.parameters import STANDARD_GRAVITY


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "designable",
        help=SUMMARIES["designable"],
        description="Read a target shape as CSV (x,y a line, header optional; equally "
        "spaced nodes from the clamp; metres for the material answers) and find the range "
        "of dl/L_gb in which a "
        "design exists that is certified stable, that the slowly loaded rod reaches, that "
        "holds the stiffness margin and that is free of self-contact: a scan of dl/L_gb, each "
        "change bisected on the closed form. With --youngs-modulus and --density, the smallest "
        "radius; with --radius and --density, the smallest Young's modulus; with --materials, "
        "each material's smallest radius; with none of these nor --radius, each smallest radius of "
        "the typical materials shipped with rodbench (rodbench/data/materials.csv), within its "
        "elastic-limit strain.",
    )
    p.add_argument("target", metavar="TARGET.csv", help="target shape")
    p.add_argument("--radius-over-dl", type=float, metavar="R",
                   help=f"rod radius over edge length for the self-contact check (default: "
                   f"--radius over dl, else {RADIUS_OVER_DL:g}, the paper's rods)")
    p.add_argument("--youngs-modulus", type=float, metavar="E", help="Young's modulus, Pa")
    p.add_argument("--radius", type=float, metavar="R", help="rod radius, m")
    p.add_argument("--density", type=float, metavar="RHO", help="density, kg/m^3")
    p.add_argument("--gravity", type=float, metavar="G", default=STANDARD_GRAVITY,
                   help=f"gravitational acceleration, m/s^2 (default {STANDARD_GRAVITY})")
    add_yield_strain_argument(p)
    p.add_argument("--materials", metavar="MATERIALS.csv",
                   help="materials, header name,youngs_modulus,density or name,E,rho (SI), "
                   "optionally yield_strain and source: each one's smallest radius (default, "
                   "when no material is given: rodbench/data/materials.csv)")
    p.add_argument("--margin", type=float, default=MARGIN, metavar="M",
                   help=f"relative error of Young's modulus to hold (default {MARGIN:g})")
    p.add_argument("--resample", type=int, metavar="N",
                   help="first resample the polyline to N equally spaced nodes")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the eq. 7 error against dl/L_gb with the designable range")
    p.add_argument("--json", action="store_true",
                   help="write the summary to stdout as one JSON object")
    p.set_defaults(func=run)


def _material_line(answer) -> str:
    within = ("" if answer.yield_strain is None
              else f" within its yield strain {answer.yield_strain:g}")
    if not answer.designable and answer.smallest == "radius":
        low, high = DESIGNABLE_RADIUS_BOUNDS
        return (f"{answer.name}: not designable at any radius from {low:g} to {high:g} dl"
                f"{within}")
    if not answer.designable:
        return f"{answer.name}: not designable{within}"
    if answer.smallest == "radius":
        return (f"{answer.name}: designable from radius {answer.radius:.4g} m "
                f"(dl/L_gb = {answer.dl_over_lgb:.4g}){within}")
    if answer.smallest == "youngs_modulus":
        return (f"{answer.name}: designable from Young's modulus {answer.youngs_modulus:.4g} Pa "
                f"at radius {answer.radius:.4g} m (dl/L_gb = {answer.dl_over_lgb:.4g})")
    return f"{answer.name}: designable (dl/L_gb = {answer.dl_over_lgb:.4g})"


def run(args: argparse.Namespace) -> int:
    check_input_file(args.target)
    check_output_folder("--plot", args.plot)
    from rodbench.api import designable

    result = designable(args.target, radius_over_dl=args.radius_over_dl, radius=args.radius,
                        youngs_modulus=args.youngs_modulus, density=args.density,
                        gravity=args.gravity, materials=args.materials,
                        yield_strain=args.yield_strain, margin=args.margin,
                        resample=args.resample)
    if args.plot is not None:
        save_plot(args.plot, result.plot())
    if args.json:
        print(strict_json(result.to_dict()))
        return 0
    print(f"{args.target}: {result}")
    for answer in result.materials:
        print(f"  {_material_line(answer)}")
    return 0
