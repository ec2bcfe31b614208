"""Options shared by the commands that read a rod shape: the material and resampling.

The commands pass them on to :func:`rodbench.design` and :func:`rodbench.forward`, which do
every check, so that the command line and Python give the same error sentences.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rodbench.api.material import BOTH_MATERIALS
from rodbench.errors import InputError
from rodbench.model.parameters import STANDARD_GRAVITY, Rod


def add_material_arguments(parser: argparse.ArgumentParser) -> None:
    """``--dl-over-lgb X`` or ``--youngs-modulus E --radius r --density rho [--gravity g]``."""
    group = parser.add_argument_group(
        "material", "either --dl-over-lgb, or the physical inputs (SI units; dl from the CSV)"
    )
    group.add_argument("--dl-over-lgb", type=float, metavar="X",
                       help="edge length over the gravito-bending length (paper eq. 5)")
    group.add_argument("--youngs-modulus", type=float, metavar="E", help="Young's modulus, Pa")
    group.add_argument("--radius", type=float, metavar="R", help="cross-section radius, m")
    group.add_argument("--density", type=float, metavar="RHO", help="density, kg/m^3")
    group.add_argument("--gravity", type=float, metavar="G", default=None,
                       help=f"gravitational acceleration, m/s^2 (default {STANDARD_GRAVITY})")
    parser.add_argument("--resample", type=int, metavar="N",
                        help="first resample the polyline to N equally spaced nodes")


def material_keywords(args: argparse.Namespace) -> dict[str, Any]:
    """The material options as the keywords ``dl_over_lgb`` and ``rod`` of the functions."""
    physical = (args.youngs_modulus, args.radius, args.density, args.gravity)
    if all(value is None for value in physical):
        return {"dl_over_lgb": args.dl_over_lgb, "rod": None}
    if args.dl_over_lgb is not None:
        raise InputError(BOTH_MATERIALS)
    gravity = STANDARD_GRAVITY if args.gravity is None else args.gravity
    return {"dl_over_lgb": None,
            "rod": Rod(args.youngs_modulus, args.radius, args.density, gravity)}


def check_output_folder(option: str, path: str | None) -> None:
    """A file the command will write must go to a folder that exists."""
    if path is not None and not Path(path).resolve().parent.is_dir():
        raise InputError(f"{option} {path}: its folder does not exist")
