"""``rodbench forward``: the deformed shape of a natural shape under gravity."""

from __future__ import annotations

import argparse

import numpy as np

from rodbench.commands._common import add_material_arguments, read_shape, resolve_material
from rodbench.errors import InputError, SolveError
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.validation import check_real

DEFAULT_RADIUS_OVER_DL = 0.1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "forward",
        help="deform a natural shape under gravity",
        description="Read a natural (undeformed) shape as CSV (header x,y, node 0 clamped, "
        "first edge clamped) and write the deformed shape under gravity, in the same units "
        "and frame.",
    )
    p.add_argument("natural", metavar="NATURAL.csv", help="natural shape")
    p.add_argument("-o", "--output", metavar="DEFORMED.csv", required=True,
                   help="where to write the deformed shape")
    add_material_arguments(p)
    p.add_argument("--model", choices=("static", "der"), default="static",
                   help="inextensible statics (default) or the paper's dynamic DER model")
    p.add_argument("--radius-over-dl", type=float, metavar="R",
                   help="DER only, nondimensional inputs: rod radius over edge length "
                   f"(default {DEFAULT_RADIUS_OVER_DL}); with physical inputs it is r / dl")
    p.set_defaults(func=run)


def _solve(args: argparse.Namespace, turning, theta0: float, material, dl: float) -> Equilibrium:
    if args.model == "static":
        if args.radius_over_dl is not None:
            raise InputError("--radius-over-dl applies to --model der only")
        eq = solve_static(turning, material.dl_over_lgb, theta0)
        if not eq.ok:
            what = "did not converge" if not eq.converged else "ended at an unstable equilibrium"
            raise SolveError(
                f"the static solve {what} (full-load Newton, then load continuation from "
                f"zero gravity; relative residual {eq.residual:.2g})"
            )
        return eq
    from rodbench.model.der import simulate_der

    if material.radius is not None:
        if args.radius_over_dl is not None:
            raise InputError("--radius-over-dl is r / dl with physical inputs; leave it out")
        radius_over_dl = material.radius / dl
    else:
        radius_over_dl = (
            DEFAULT_RADIUS_OVER_DL if args.radius_over_dl is None else args.radius_over_dl
        )
        radius_over_dl = check_real("--radius-over-dl", radius_over_dl, "positive")
    eq = simulate_der(turning, material.dl_over_lgb, theta0, radius_over_dl=radius_over_dl)
    if not eq.ok:
        what = "did not come to rest" if not eq.converged else "came to rest at an unstable state"
        raise SolveError(
            f"the DER relaxation {what} after {eq.iterations} time steps "
            f"(relative residual {eq.residual:.2g})"
        )
    return eq


def run(args: argparse.Namespace) -> int:
    shape = read_shape(args.natural, args.resample)
    material = resolve_material(args, shape.dl)
    eq = _solve(args, shape.turning, shape.theta0, material, shape.dl)
    write_shape_csv(args.output, shape.to_frame(eq.xy))
    tip_moved = float(np.hypot(*(shape.to_frame(eq.xy)[-1] - shape.xy[-1])))
    length = (shape.xy.shape[0] - 1) * shape.dl
    print(
        f"wrote {args.output}: {shape.xy.shape[0]} nodes, dl/L_gb = {material.dl_over_lgb:.4g}, "
        f"model {args.model}, {eq.iterations} iterations, tip moved {tip_moved:.4g} "
        f"(the CSV's units; {tip_moved / length:.3g} of the rod length)"
    )
    return 0
