"""Options shared by the commands: the material and resampling of the commands that read a
rod shape, the output option of every command that writes, and writing a figure.

The commands pass the material on to :func:`rodbench.design` and :func:`rodbench.forward`,
which do every check, so that the command line and Python give the same error sentences.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rodbench.errors import InputError
from rodbench.model.parameters import STANDARD_GRAVITY

if TYPE_CHECKING:
    from matplotlib.figure import Figure

MISSED_STATUS = 5
"""Exit status of a command whose answer misses its target (a design that does not reach its
target shape): the answer is still written and its JSON printed, so a script tells a miss from
a hit by the status alone (docs/guide/command-line.md, "Exit status")."""


def add_material_arguments(parser: argparse.ArgumentParser) -> None:
    """``--dl-over-lgb X`` or ``--youngs-modulus E --radius r --density rho [--gravity g]
    [--yield-strain EPS]``."""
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
    add_yield_strain_argument(group)
    parser.add_argument("--resample", type=int, metavar="N",
                        help="first resample the polyline to N equally spaced nodes")


def add_yield_strain_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """``--yield-strain EPS``: the material's elastic-limit strain (``args.yield_strain``)."""
    parser.add_argument("--yield-strain", type=float, metavar="EPS",
                        help="the material's elastic-limit strain (e.g. 0.02 for 2%%): a "
                        "design whose loaded rod bends further, r |kappa - kappabar|, is a "
                        "miss (default: not checked; rodbench/data/materials.csv has "
                        "typical values)")


def material_keywords(args: argparse.Namespace) -> dict[str, Any]:
    """The material options as the keywords ``dl_over_lgb`` and ``rod`` of the functions.

    The rod's fields go as given, a mapping that the functions check and make a
    :class:`~rodbench.Rod` of.
    """
    physical = {"youngs_modulus": args.youngs_modulus, "radius": args.radius,
                "density": args.density, "gravity": args.gravity,
                "yield_strain": args.yield_strain}
    given = {name: value for name, value in physical.items() if value is not None}
    return {"dl_over_lgb": args.dl_over_lgb, "rod": given or None}


OLD_OUTPUT_SPELLING = "--out"
"""The output option's former spelling in ``run``, ``bench`` and ``paper``: still accepted,
hidden from ``--help`` (deprecated; docs/guide/command-line.md)."""


def add_output_argument(parser: argparse.ArgumentParser, *, metavar: str, help: str,
                        default: str | None = None, required: bool = False,
                        old_spelling: bool = False) -> None:
    """``-o/--output``, the one spelling of where a command writes (``args.output``).

    With ``old_spelling``, :data:`OLD_OUTPUT_SPELLING` is accepted too, as a hidden alias.
    """
    parser.add_argument("-o", "--output", metavar=metavar, default=default, required=required,
                        help=help)
    if old_spelling:
        parser.add_argument(OLD_OUTPUT_SPELLING, dest="output", metavar=metavar,
                            default=argparse.SUPPRESS, help=argparse.SUPPRESS)


def check_input_file(path: str) -> None:
    """A shape file the command reads must exist: refused before the model is imported, in
    the words of :func:`rodbench.model.geometry.read_shape_csv`."""
    if not Path(path).exists():
        raise InputError(f"{path}: no such file")
    if Path(path).is_dir():
        raise InputError(f"{path}: is a directory, not a CSV file")


def check_output_folder(option: str, path: str | None) -> None:
    """A file the command will write must go to a folder that exists."""
    if path is not None and not Path(path).resolve().parent.is_dir():
        raise InputError(f"{option} {path}: its folder does not exist")


INPUTS = {"target": "target", "natural": "natural shape", "scene": "scene file",
          "radius_profile": "radius profile"}
"""The files ``design`` and ``forward`` read: their argument names and how the user gave them."""
OUTPUTS = {"output": "-o", "plot": "--plot", "export": "--export"}
"""The files ``design`` and ``forward`` write, likewise."""


def check_inputs_kept(args: argparse.Namespace) -> None:
    """Raise :class:`InputError` where a file the command would write is one it reads (the
    same path once resolved, or the same file): writing it would lose the input."""
    read = [(name, Path(path).resolve()) for key, name in INPUTS.items()
            for path in [getattr(args, key, None)] if isinstance(path, str)]
    for key, option in OUTPUTS.items():
        given = getattr(args, key, None)
        for path in [given] if isinstance(given, str) else given or []:
            written = Path(path).resolve()
            for name, source in read:
                if written == source or (written.exists() and source.exists()
                                         and written.samefile(source)):
                    raise InputError(f"{option} {path} is the {name} the command reads: writing "
                                     "it would overwrite that file; give another path")


def save_plot(path: str | Path, figure: Figure, option: str = "--plot") -> None:
    """Write the figure that ``option PATH`` asks for; a file that cannot be written is one
    sentence."""
    try:
        figure.savefig(path, dpi=120)
    except (OSError, ValueError) as exc:
        raise InputError(f"{option} {path}: cannot write the plot ({exc})") from None
