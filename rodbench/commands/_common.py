"""Options and input handling shared by the commands that read a rod shape."""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.model.geometry import check_shape, read_shape_csv, resample_polyline, xy_to_turning
from rodbench.model.parameters import STANDARD_GRAVITY, dl_over_lgb_from_physical
from rodbench.validation import check_real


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


@dataclass(frozen=True)
class Material:
    """The governing number and, for physical inputs, the radius in metres."""

    dl_over_lgb: float
    radius: float | None = None


def resolve_material(args: argparse.Namespace, dl: float) -> Material:
    """The material of the command line, for a shape with edge length ``dl`` (its units)."""
    physical = {
        "--youngs-modulus": args.youngs_modulus,
        "--radius": args.radius,
        "--density": args.density,
    }
    given = [k for k, v in physical.items() if v is not None]
    if args.dl_over_lgb is not None:
        if given or args.gravity is not None:
            raise InputError("give either --dl-over-lgb or the physical inputs, not both")
        return Material(check_real("--dl-over-lgb", args.dl_over_lgb, "positive"))
    if not given:
        raise InputError(
            "give --dl-over-lgb X, or --youngs-modulus E --radius r --density rho"
        )
    missing = [k for k, v in physical.items() if v is None]
    if missing:
        raise InputError(f"physical inputs need {', '.join(missing)} as well")
    values = {k: check_real(k, v, "positive") for k, v in physical.items()}
    gravity = (
        STANDARD_GRAVITY if args.gravity is None
        else check_real("--gravity", args.gravity, "positive")
    )
    ratio = dl_over_lgb_from_physical(
        values["--youngs-modulus"], values["--radius"], values["--density"], dl, gravity
    )
    return Material(ratio, values["--radius"])


@dataclass(frozen=True)
class Shape:
    """A rod shape read from a CSV: its frame (origin, clamp angle, edge length) and angles."""

    xy: np.ndarray
    origin: np.ndarray
    theta0: float
    turning: np.ndarray
    dl: float

    def to_frame(self, xy_in_dl: np.ndarray) -> np.ndarray:
        """Coordinates in units of ``dl`` with node 0 at the origin -> this shape's frame."""
        return self.origin + self.dl * np.asarray(xy_in_dl)


def read_shape(path: str, resample: int | None) -> Shape:
    """Read, optionally resample, and validate a shape CSV."""
    xy = read_shape_csv(path)
    if resample is not None:
        xy = resample_polyline(xy, resample)
    try:
        xy = check_shape(xy)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None
    theta0, turning, dl = xy_to_turning(xy)
    if np.any(np.abs(turning) >= math.pi - 1e-9):
        i = int(np.argmax(np.abs(turning))) + 1
        raise InputError(f"{path}: the rod folds back on itself at node {i} (turning angle pi)")
    return Shape(xy=xy, origin=xy[0].copy(), theta0=theta0, turning=turning, dl=dl)
