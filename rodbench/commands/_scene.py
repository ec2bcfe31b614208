"""The scene flags of ``design`` and ``forward``: ``--scene``, ``--tip-mass``, ``--buoyancy``,
``--radius-profile``, ``--far-end`` (docs/physics.md, section 10; :mod:`rodbench.api.scenes`)."""

from __future__ import annotations

import argparse
from typing import Any

from rodbench.api.scenes import scene_arguments


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    """The scene's flags, in SI units with the physical inputs and as fractions of the
    uniform reference rod's own with --dl-over-lgb."""
    group = parser.add_argument_group(
        "scene", "loads and a profile beyond the rod's own weight (clamped-free): SI units "
        "with the physical inputs, with --dl-over-lgb fractions of the uniform reference "
        "rod's own (its radius r, the shape's length)")
    group.add_argument("--scene", metavar="FILE.toml",
                       help="a scene file (keys tip_mass, buoyancy, radius_profile, "
                       "point_masses, point_forces, stiffness, weight, gravity_scale); the "
                       "flags below override its keys")
    group.add_argument("--tip-mass", type=float, metavar="M",
                       help="a mass at the free end: kg, or with --dl-over-lgb a fraction of "
                       "the mass of the uniform reference rod (radius r, the shape's length); "
                       "in a fluid, its weight there over g")
    group.add_argument("--buoyancy", type=float, metavar="RHO_FLUID",
                       help="the density of the fluid the rod is in: kg/m^3, or a fraction "
                       "of the rod's density; it lifts the rod, not the masses it carries")
    group.add_argument("--far-end", metavar="X,Y[,ANGLE]",
                       help="hold the far end too, at X,Y in the shape's units: pinned, or "
                       "clamped with its last edge at ANGLE radians, modulo 2 pi (the static "
                       "model; design picks by --criterion)")
    group.add_argument("--radius-profile", metavar="FILE.csv",
                       help="the radius at each node (header 'radius', one row per node): m, "
                       "or relative to the reference rod's; as many rows as the rod has nodes")


def scene_keyword(args: argparse.Namespace) -> dict[str, Any]:
    """``{"scene": mapping or None}`` for :func:`rodbench.design` and :func:`rodbench.forward`."""
    return {"scene": scene_arguments(args.scene, args.tip_mass, args.buoyancy,
                                     args.radius_profile, args.far_end)}

