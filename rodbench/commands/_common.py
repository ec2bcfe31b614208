"""Options shared by the commands that read a rod shape: the material and resampling.

The commands pass them on to :func:`rodbench.design` and :func:`rodbench.forward`, which do
every check, so that the command line and Python give the same error sentences.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rodbench.errors import InputError
from rodbench.model.parameters import STANDARD_GRAVITY

if TYPE_CHECKING:
    from matplotlib.figure import Figure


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
    """The material options as the keywords ``dl_over_lgb`` and ``rod`` of the functions.

    The rod's fields go as given, a mapping that the functions check and make a
    :class:`~rodbench.Rod` of.
    """
    physical = {"youngs_modulus": args.youngs_modulus, "radius": args.radius,
                "density": args.density, "gravity": args.gravity}
    given = {name: value for name, value in physical.items() if value is not None}
    return {"dl_over_lgb": args.dl_over_lgb, "rod": given or None}


def check_output_folder(option: str, path: str | None) -> None:
    """A file the command will write must go to a folder that exists."""
    if path is not None and not Path(path).resolve().parent.is_dir():
        raise InputError(f"{option} {path}: its folder does not exist")


def save_plot(path: str, figure: Figure) -> None:
    """Write ``--plot PATH``; a file that cannot be written is one sentence."""
    try:
        figure.savefig(path, dpi=120)
    except (OSError, ValueError) as exc:
        raise InputError(f"--plot {path}: cannot write the plot ({exc})") from None
