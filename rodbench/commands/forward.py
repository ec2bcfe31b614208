"""``rodbench forward``: the deformed shape of a natural shape under gravity.

A thin wrapper of :func:`rodbench.forward`: the command reads its options, calls the function
(which does every check) and writes the deformed shape.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from rodbench.commands import SUMMARIES
from rodbench.commands._common import (
    add_material_arguments,
    add_output_argument,
    check_input_file,
    check_inputs_kept,
    material_keywords,
)
from rodbench.commands._scene import add_scene_arguments, scene_keyword
from rodbench.defaults import DER_RADIUS_OVER_DL, MODELS
from rodbench.jsonable import strict_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "forward",
        help=SUMMARIES["forward"],
        description="Read a natural (undeformed) shape as CSV (x,y a line, header optional; "
        "node 0 clamped, first edge clamped) and write the deformed shape under gravity, in "
        "the same units and frame.",
    )
    p.add_argument("natural", metavar="NATURAL.csv", help="natural shape")
    add_output_argument(p, metavar="DEFORMED.csv", required=True,
                        help="where to write the deformed shape")
    add_material_arguments(p)
    add_scene_arguments(p)
    p.add_argument("--model", choices=MODELS, default="static",
                   help="inextensible statics (default) or the paper's dynamic DER model")
    p.add_argument("--radius-over-dl", type=float, metavar="R",
                   help="DER only, nondimensional inputs: rod radius over edge length "
                   f"(default {DER_RADIUS_OVER_DL}); with physical inputs it is r / dl")
    p.add_argument("--json", action="store_true",
                   help="write the summary to stdout as one JSON object (with a material: the "
                   "continuous rod's discretisation_error, over L and in the CSV's units)")
    p.set_defaults(func=run)


def _strain(args: argparse.Namespace, scene: dict | None, result) -> tuple[float, int] | None:
    """The loaded rod's largest bending strain and its node where the rod's radius is given
    (a radius profile's at each node), else None."""
    if args.radius is None:
        return None
    from rodbench.model.geometry import xy_to_turning
    from rodbench.pipeline.strain import worst_strain

    shape = result.natural_shape
    profile = None if scene is None else scene.get("radius_profile")
    radius = (np.full(shape.n_nodes - 2, args.radius) if profile is None
              else np.asarray(profile, dtype=float)[1:-1])
    return worst_strain(shape.turning, xy_to_turning(result.xy)[1], radius / shape.dl)


def run(args: argparse.Namespace) -> int:
    check_input_file(args.natural)
    check_inputs_kept(args)
    from rodbench.api import forward
    from rodbench.model.geometry import write_shape_csv

    scene = scene_keyword(args)
    result = forward(args.natural, **material_keywords(args), model=args.model,
                     radius_over_dl=args.radius_over_dl, resample=args.resample, **scene)
    write_shape_csv(args.output, result.xy)
    strain = _strain(args, scene["scene"], result)
    if args.json:
        summary = {**result.to_dict(), "max_strain": None if strain is None else strain[0]}
        print(strict_json(summary))
        return 0
    print(
        f"wrote {args.output}: {result.natural_shape.n_nodes} nodes, dl/L_gb = "
        f"{result.dl_over_lgb:.4g}, model {args.model}, {result.equilibrium.iterations} "
        f"iterations, tip moved {result.tip_displacement:.4g} (the CSV's units; "
        f"{result.tip_displacement / result.natural_shape.length:.3g} of the rod length)"
        + ("" if strain is None else f", max strain {strain[0]:.3g}")
    )
    if result.message:
        print(f"note: {result.message}")
    if strain is not None and args.yield_strain is not None and strain[0] > args.yield_strain:
        from rodbench.pipeline.strain import strain_sentence

        place = strain[1] * result.natural_shape.dl
        print(f"rodbench forward: {args.natural}: the loaded rod "
              f"{strain_sentence(strain[0], args.yield_strain, place)}.", file=sys.stderr)
    return 0
