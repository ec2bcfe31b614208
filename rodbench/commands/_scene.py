"""The scene flags of ``design`` and ``forward``: ``--scene``, ``--tip-mass``, ``--buoyancy``,
``--radius-profile``, ``--far-end`` (docs/physics.md, section 10; :mod:`rodbench.api.scenes`),
and how ``show`` draws a scene."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from rodbench.api.scenes import scene_arguments
from rodbench.model.scene import Scene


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
    return {"scene": scene_arguments(args.scene, args.tip_mass, args.buoyancy,
                                     args.radius_profile, args.far_end)}


def draw_scene(ax: Any, scene: Scene | None, xy: np.ndarray) -> None:
    """Draw a scene's point masses (discs, area by mass), point forces (arrows, a tenth of the
    rod's length per unit of its own weight) and a held far end on the deformed nodes ``xy``
    (docs/physics.md, section 10); nothing for the default scene."""
    if scene is None:
        return
    n = xy.shape[0]
    for i, (node, mass) in enumerate(scene.point_masses):
        ax.plot(*xy[node % n], "o", color="k", ms=4 + 8 * min(mass, 2.0) ** 0.5,
                label="point mass" if i == 0 else None)
    scale = 0.1 * (n - 1)
    for i, (node, fx, fy) in enumerate(scene.point_forces):
        x, y = xy[node % n]
        ax.annotate("", xy=(x + scale * fx, y + scale * fy), xytext=(x, y),
                    arrowprops={"arrowstyle": "->", "color": "tab:red"})
        if i == 0:
            ax.plot([], [], "-", color="tab:red", label="point force")
    if scene.support != "clamped-free":
        ax.plot(*xy[-1], "^" if scene.support == "clamped-pinned" else "s", color="k", ms=8,
                label=scene.support.replace("clamped-", "far end "))
