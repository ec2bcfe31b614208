"""The scene flags of ``design`` and ``forward``: ``--scene``, ``--tip-mass``, ``--buoyancy``,
``--radius-profile``, ``--far-end`` (docs/physics.md, section 10; :mod:`rodbench.api.scenes`)."""

from __future__ import annotations

import argparse
from typing import Any


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    """The scene's flags, in SI units with the physical inputs and as fractions of the
    rod's own with --dl-over-lgb."""
    group = parser.add_argument_group(
        "scene", "loads and a profile beyond the rod's own weight (clamped-free): SI units "
        "with the physical inputs, fractions of the rod's own with --dl-over-lgb")
    group.add_argument("--scene", metavar="FILE.toml",
                       help="a scene file (keys tip_mass, buoyancy, radius_profile, "
                       "point_masses, point_forces, stiffness, weight, gravity_scale); the "
                       "flags below override its keys")
    group.add_argument("--tip-mass", type=float, metavar="M",
                       help="a mass at the free end: kg, or a fraction of the rod's own mass")
    group.add_argument("--buoyancy", type=float, metavar="RHO_FLUID",
                       help="the density of the fluid the rod is in: kg/m^3, or a fraction "
                       "of the rod's density")
    group.add_argument("--far-end", metavar="X,Y[,ANGLE]",
                       help="hold the far end too, at X,Y in the shape's units: pinned, or "
                       "clamped with its last edge at ANGLE radians (the static model; "
                       "design picks by --criterion)")
    group.add_argument("--radius-profile", metavar="FILE.csv",
                       help="the radius at each node (header 'radius', one row per node): m, "
                       "or relative to the reference rod's; fixes the number of nodes")


def scene_keyword(args: argparse.Namespace) -> dict[str, Any]:
    """``{"scene": mapping or None}`` for :func:`rodbench.design` and :func:`rodbench.forward`."""
    from rodbench.api.scenes import scene_arguments

    return {"scene": scene_arguments(args.scene, args.tip_mass, args.buoyancy,
                                     args.radius_profile, args.far_end)}

