"""The ``scene=`` of :func:`rodbench.design` and :func:`rodbench.forward`, and its flags.

A scene reaches the functions as a :class:`~rodbench.Scene` (nondimensional, used as it is)
or as a mapping, the form a ``--scene FILE.toml`` file and the flags ``--tip-mass``,
``--buoyancy`` and ``--radius-profile`` give. A mapping's values are physical where the rod's
material is (``rod=``) and nondimensional where ``dl_over_lgb`` is:

- ``tip_mass``: kg; a fraction of the uniform reference rod's mass (its radius ``r``, the
  shape's length): the mass's weight in the fluid over g, where there is one;
- ``buoyancy``: the fluid's density in kg/m^3; over the rod's: it lifts the rod, not its masses;
- ``radius_profile``: the radius at each node in m; over the reference radius;
- ``point_masses``: ``[[node, kg], ...]``; ``[[node, fraction], ...]``, as ``tip_mass``;
- ``point_forces``: ``[[node, F_x, F_y], ...]`` in N; in fractions of the rod's own weight;
- ``stiffness``, ``weight`` (relative profiles, as :class:`~rodbench.Scene` has them) and
  ``gravity_scale`` (a factor on every weight): the same either way;
- ``far_end``: ``[X, Y]`` (pinned there) or ``[X, Y, ANGLE]`` (clamped there, its last edge at
  the angle), in the shape's units and frame, either way;
- ``magnetic_field``, ``magnetisation`` (A/m) or ``magnetoelastic_number``,
  ``magnetisation_angle``: :func:`rodbench.model.magnetic.magnetic_keywords`.

The shape fixes what the units need: its number of nodes and, with a rod, its length in m
(the weight of the uniform reference rod is ``rho pi r^2 L g``).
"""

from __future__ import annotations

import csv
import math
import os
import tomllib
from collections.abc import Mapping
from typing import Any

import numpy as np

from rodbench.errors import InputError
from rodbench.model.magnetic import MAGNETIC_KEYS, magnetic_keywords
from rodbench.model.parameters import Rod
from rodbench.model.scene import Scene, buoyancy_on_the_rod
from rodbench.model.units import check_mass
from rodbench.pipeline.frame import Shape

SceneLike = Scene | Mapping[str, Any]
"""A :class:`~rodbench.Scene`, or a mapping of the keys of this module's table."""

KEYS = ("tip_mass", "buoyancy", "radius_profile", "point_masses", "point_forces", "stiffness",
        "weight", "gravity_scale", "far_end", *MAGNETIC_KEYS)
"""The keys a scene mapping may have."""


def read_scene_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The mapping of a ``--scene FILE.toml`` file (read with :mod:`tomllib`).

    Examples of its lines: ``tip_mass = 0.002``, ``buoyancy = 1000.0``,
    ``point_forces = [[-1, 0.01, 0.0]]``, ``radius_profile = "taper.csv"`` (a file beside it).
    """
    try:
        with open(path, "rb") as handle:
            data = tomllib.load(handle)
    except OSError as exc:
        raise InputError(f"--scene {path}: cannot read it ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"--scene {path}: not valid TOML ({exc})") from None
    profile = data.get("radius_profile")
    if isinstance(profile, str):
        data["radius_profile"] = read_radius_profile(
            os.path.join(os.path.dirname(os.fspath(path)), profile))
    return data


def read_radius_profile(path: str | os.PathLike[str]) -> list[float]:
    """The radii of a ``--radius-profile FILE.csv``: a header ``radius`` and one row per node."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as exc:
        raise InputError(f"{path}: cannot read the radius profile ({exc.strerror})") from None
    if not rows or [cell.strip() for cell in rows[0]] != ["radius"]:
        raise InputError(f"{path}: a radius profile has the header 'radius' and one radius "
                         "per node")
    try:
        return [float(row[0]) for row in rows[1:] if row]
    except ValueError:
        raise InputError(f"{path}: every row of a radius profile must be one number") from None


def scene_arguments(toml: str | None, tip_mass: float | None, buoyancy: float | None,
                    radius_profile: str | None,
                    far_end: str | None = None) -> dict[str, Any] | None:
    """The scene mapping of the command-line flags (None when none is given); flags override
    the TOML file's keys. ``far_end`` is the text ``X,Y[,ANGLE]``."""
    scene = {} if toml is None else read_scene_toml(toml)
    if far_end is not None:
        scene["far_end"] = far_end.split(",")
    for key, value in (("tip_mass", tip_mass), ("buoyancy", buoyancy)):
        if value is not None:
            scene[key] = value
    if radius_profile is not None:
        scene["radius_profile"] = read_radius_profile(radius_profile)
    return scene or None


def _mass_units(rod: Rod | None, length: float) -> float:
    """The uniform reference rod's own mass, kg with a rod, else 1 (masses are fractions)."""
    return 1.0 if rod is None else rod.density * math.pi * rod.radius**2 * length


def resolve_scene(scene: SceneLike | None, rod: Rod | None, shape: Shape) -> Scene | None:
    """The :class:`Scene` for ``shape`` (its nodes; with a rod its length, in m; ``far_end``
    in its units and frame, an angle mod 2 pi near its last edge's), or None for the default.

    Raises
    ------
    InputError
        An unknown key, a value of the wrong kind, a profile that does not fit the shape, a
        fluid at least as dense as the rod, a negative mass, or a tip or point mass over
        :data:`~rodbench.defaults.TIP_MASS_OVER_ROD` times the rod's own (are its units
        right?).
    """
    if scene is None:
        return None
    n_nodes = shape.n_nodes
    if isinstance(scene, Scene):
        resolved = scene
    elif isinstance(scene, Mapping):
        profile = scene.get("radius_profile")
        if profile is not None and len(profile) != n_nodes:
            raise InputError(f"the radius profile has {len(profile)} radii; the rod has "
                             f"{n_nodes} nodes and needs one per node: give {n_nodes} radii, "
                             f"or the rod {len(profile)} nodes (--resample; design: --n-nodes)")
        resolved = _scene_of_mapping(scene, rod, shape)
    else:
        raise InputError(f"scene must be a rodbench.Scene or a mapping, got "
                         f"{type(scene).__name__}")
    resolved.check_nodes(n_nodes)
    return None if resolved.is_default else resolved.far_angle_near(shape.last_angle)


def _number(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"the scene's {key} must be a number, got {value!r}")
    return float(value)


def _scene_of_mapping(scene: Mapping[str, Any], rod: Rod | None, shape: Shape) -> Scene:
    unknown = sorted(set(scene) - set(KEYS))
    if unknown:
        raise InputError(f"a scene has no {', '.join(unknown)}; its keys are {', '.join(KEYS)}")
    mass_units = _mass_units(rod, shape.length)
    masses = []
    for node, given in _pairs(scene.get("point_masses", ()), 2, "point_masses"):
        mass = _number("point mass", given)
        check_mass("a point mass", mass, mass / mass_units, rod is not None)
        masses.append((node, mass / mass_units))
    tip = _number("tip_mass", scene.get("tip_mass", 0.0))
    if tip < 0.0:
        raise InputError(f"the tip mass cannot be negative, got {tip!r}")
    check_mass("the tip mass", tip, tip / mass_units, rod is not None)
    if tip > 0.0:
        masses.append((-1, tip / mass_units))
    weight_units = mass_units * (1.0 if rod is None else rod.gravity)
    forces = [(node, _number("F_x", fx) / weight_units, _number("F_y", fy) / weight_units)
              for node, fx, fy in _pairs(scene.get("point_forces", ()), 3, "point_forces")]
    stiffness, weight = scene.get("stiffness"), scene.get("weight")
    profile = scene.get("radius_profile")
    if profile is not None:
        if stiffness is not None or weight is not None:
            raise InputError("give a radius profile or stiffness and weight profiles, not both")
        ratio = np.asarray(_radii(profile)) / (1.0 if rod is None else rod.radius)
        stiffness, weight = ratio[1:-1] ** 4, ratio**2
    scale = _number("gravity_scale", scene.get("gravity_scale", 1.0))
    fluid = _number("buoyancy", scene.get("buoyancy", 0.0)) / (1.0 if rod is None
                                                                 else rod.density)
    if not 0.0 <= fluid < 1.0:
        raise InputError("the fluid's density must be zero or more and less than the "
                         "rod's (a denser fluid floats the rod)")
    forces += buoyancy_on_the_rod(masses, fluid, scale)  # the fluid lifts the rod alone
    support, far_end = _support(scene.get("far_end"), shape)
    return Scene(stiffness=stiffness, weight=weight, point_masses=masses, point_forces=forces,
                 gravity_scale=scale * (1.0 - fluid), support=support, far_end=far_end,
                 **magnetic_keywords(scene, rod, shape.length, profile))


def _support(far_end: Any, shape: Shape) -> tuple[str, tuple[float, ...] | None]:
    """The support of a ``far_end`` given as ``X,Y[,ANGLE]`` in the shape's units and frame:
    pinned without the angle, clamped with it (docs/physics.md, section 10)."""
    if far_end is None:
        return "clamped-free", None
    try:
        values = [float(v) for v in far_end]
    except (TypeError, ValueError):
        raise InputError(f"the far end is X,Y or X,Y,ANGLE, got {far_end!r}") from None
    if len(values) not in (2, 3):
        raise InputError(f"the far end is X,Y or X,Y,ANGLE, got {far_end!r}")
    point = (np.array(values[:2]) - shape.origin) / shape.length
    return (("clamped-pinned", tuple(point)) if len(values) == 2
            else ("clamped-clamped", (*point, values[2])))


def _radii(profile: Any) -> list[float]:
    try:
        radii = [float(r) for r in profile]
    except (TypeError, ValueError):
        raise InputError("a radius profile must be a list of numbers, one per node") from None
    if len(radii) < 3 or not all(math.isfinite(r) and r > 0.0 for r in radii):
        raise InputError("a radius profile needs a positive radius at each node, at least 3")
    return radii


def _pairs(entries: Any, size: int, key: str) -> list[tuple]:
    out = []
    for entry in entries:
        if not isinstance(entry, list | tuple) or len(entry) != size:
            raise InputError(f"each of the scene's {key} has {size} values, got {entry!r}")
        out.append(tuple(entry))
    return out
