"""The scene flags of ``design`` and ``forward``: ``--scene``, ``--tip-mass``, ``--buoyancy``,
``--radius-profile``, ``--far-end`` (docs/physics.md, section 10; :mod:`rodbench.api.scenes`)
and a magnetic rod's ``--magnetic-field``, ``--magnetisation``, ``--magnetoelastic-number``
(section 14)."""

from __future__ import annotations

import argparse
import csv
from typing import Any

from rodbench.errors import InputError


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    """The scene's flags, in SI units with the physical inputs and as fractions of the
    uniform reference rod's own with --dl-over-lgb."""
    group = parser.add_argument_group(
        "scene", "loads and a profile beyond the rod's own weight (clamped-free): SI units "
        "with the physical inputs, with --dl-over-lgb fractions of the uniform reference "
        "rod's own (its radius r, the shape's length)")
    group.add_argument("--scene", metavar="FILE.toml",
                       help="a scene file (keys tip_mass, buoyancy, radius_profile, "
                       "point_masses, point_forces, stiffness, weight, gravity_scale, "
                       "magnetic_field, magnetisation, magnetoelastic_number, "
                       "magnetisation_angle); the flags below override its keys")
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
    group.add_argument("--magnetic-field", metavar="BX,BY",
                       help="a uniform magnetic field: T, or its direction with "
                       "--magnetoelastic-number (a hard-magnetic rod, docs/physics.md, "
                       "section 14)")
    group.add_argument("--magnetisation", metavar="M|FILE.csv",
                       help="the rod's magnetisation along its tangent in A/m (needs the "
                       "material), one number or a file with the header 'magnetisation' and "
                       "one signed row per edge")
    group.add_argument("--magnetoelastic-number", metavar="LAM|FILE.csv",
                       help="the magnetisation as A M B L^2 / EI: one number or a file with "
                       "the header 'magnetoelastic_number' and one signed row per edge")


def scene_keyword(args: argparse.Namespace) -> dict[str, Any]:
    """``{"scene": mapping or None}`` for :func:`rodbench.design` and :func:`rodbench.forward`."""
    from rodbench.api.scenes import scene_arguments

    scene = scene_arguments(args.scene, args.tip_mass, args.buoyancy, args.radius_profile,
                            args.far_end) or {}
    if args.magnetic_field is not None:
        scene["magnetic_field"] = args.magnetic_field.split(",")
    for key in ("magnetisation", "magnetoelastic_number"):
        value = getattr(args, key)
        if value is not None:
            scene[key] = edge_profile(value, key)
    return {"scene": scene or None}


def edge_profile(text: str, header: str) -> float | list[float]:
    """A number, or the rows of a CSV file with the one column ``header`` (one row per edge)."""
    try:
        return float(text)
    except ValueError:
        pass
    try:
        with open(text, newline="") as handle:
            rows = [row for row in csv.reader(handle) if row]
    except OSError as exc:
        raise InputError(f"--{header.replace('_', '-')} {text}: neither a number nor a "
                         f"readable file ({exc.strerror})") from None
    if not rows or [cell.strip() for cell in rows[0]] != [header]:
        raise InputError(f"{text}: a profile has the header '{header}' and one row per edge")
    try:
        return [float(row[0]) for row in rows[1:]]
    except ValueError:
        raise InputError(f"{text}: every row of the profile must be one number") from None

