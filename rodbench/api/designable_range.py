"""``rodbench.designable``: the materials that can make a target (docs/physics.md, section 11).

The API's part: the target read, the bounds, the radius and the material questions checked in
the user's units, then one call into :func:`rodbench.pipeline.designability.designability`,
which scans and bisects ``dl/L_gb`` (each value three forward solves of the closed-form design)
and turns the range into each material's smallest radius or Young's modulus.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Sequence
from pathlib import Path

from rodbench.api.shapes import ShapeSource, load_shape
from rodbench.defaults import DESIGNABLE_BOUNDS, DESIGNABLE_TOLERANCE, MARGIN, RADIUS_OVER_DL
from rodbench.errors import InputError
from rodbench.model.parameters import STANDARD_GRAVITY
from rodbench.pipeline.designability import Designability, MaterialQuestion, designability
from rodbench.validation import check_real

MATERIAL_COLUMNS = {"youngs_modulus": ("youngs_modulus", "E"), "density": ("density", "rho")}
"""The columns of a materials CSV beside ``name``, each by its name or its symbol."""


def read_materials(path: str | os.PathLike[str]) -> list[tuple[str, float, float]]:
    """A CSV of materials with header ``name,youngs_modulus,density`` (or ``name,E,rho``; SI
    units), one material a row."""
    try:
        with Path(path).open(newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.__class__.__name__})") from None
    header = set(rows[0]) if rows else set()
    columns = {key: next((c for c in names if c in header), None)
               for key, names in MATERIAL_COLUMNS.items()}
    if "name" not in header or None in columns.values():
        raise InputError(f"{path}: the header must be 'name,youngs_modulus,density' "
                         "(or 'name,E,rho')")
    materials = []
    for line, row in enumerate(rows, start=2):
        try:
            materials.append((row["name"],
                              check_real("youngs_modulus", row[columns["youngs_modulus"]],
                                         "positive"),
                              check_real("density", row[columns["density"]], "positive")))
        except InputError as exc:
            raise InputError(f"{path}, line {line}: {exc}") from None
    return materials


def designable(
    target: ShapeSource,
    *,
    radius_over_dl: float | None = None,
    radius: float | None = None,
    youngs_modulus: float | None = None,
    density: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    materials: str | os.PathLike[str] | Sequence[tuple[str, float, float]] | None = None,
    margin: float = MARGIN,
    bounds: tuple[float, float] = DESIGNABLE_BOUNDS,
    tolerance: float = DESIGNABLE_TOLERANCE,
    resample: int | None = None,
) -> Designability:
    """The range of dl/L_gb in which the target is designable, and what materials make it.

    Designable means: the closed-form design is certified stable, the slowly loaded rod
    reaches the target, the design holds with the stiffness ``margin`` and neither it nor the
    target passes through itself (docs/physics.md, section 11).

    Parameters
    ----------
    target : path or array_like, shape (N, 2)
        Target shape, equally spaced nodes from the clamp (``resample`` otherwise); in metres
        for the material answers.
    radius_over_dl : float, optional
        Radius of the self-contact check over the edge length; default ``radius / dl`` where a
        radius is given, else :data:`~rodbench.defaults.RADIUS_OVER_DL`.
    radius : float, optional
        Rod radius, m. With ``density`` alone: the smallest Young's modulus.
    youngs_modulus : float, optional
        Pa. With ``density`` alone: the smallest radius; with both: designable or not.
    density : float, optional
        kg/m^3, for the material answers.
    gravity : float, default 9.8
    materials : path or sequence of (name, E, density), optional
        Materials (a CSV ``name,youngs_modulus,density``): each one's smallest radius.
    margin : float, default 0.01
        The stiffness margin (docs/physics.md, section 9).
    bounds : (float, float)
        The dl/L_gb scanned.
    tolerance : float
        Relative tolerance of each end of the range.
    resample : int, optional
        Resample the target to this many equally spaced nodes first.

    Returns
    -------
    Designability
        ``dl_over_lgb_range``, the material answers, ``to_dict()`` and ``plot()``.

    Examples
    --------
    A gentle hook: designable up to a critical dl/L_gb where the loaded rod stops reaching it.

    >>> import numpy as np
    >>> from rodbench import designable, turning_to_xy
    >>> hook = turning_to_xy(np.linspace(0.0, 0.2, 28), theta0=0.3)
    >>> answer = designable(hook)
    >>> low, high = answer.dl_over_lgb_range
    >>> bool(low == answer.bounds[0] and 0.05 < high < 1.0)
    True
    """
    shape = load_shape(target, resample)
    bounds = (check_real("bounds", bounds[0], "positive"), check_real("bounds", bounds[1],
                                                                       "positive"))
    if bounds[0] >= bounds[1]:
        raise InputError(f"bounds must rise, got {bounds}")
    tolerance = check_real("tolerance", tolerance, "positive")
    if radius is not None:
        radius = check_real("radius", radius, "positive")
    if radius_over_dl is not None:
        rod_radius_dl = check_real("radius_over_dl", radius_over_dl, "positive")
        source = "radius_over_dl"
    elif radius is not None:
        rod_radius_dl, source = radius / shape.dl, "radius"
    else:
        rod_radius_dl, source = RADIUS_OVER_DL, "assumed"
    asked = _asked(youngs_modulus, density, radius, materials)
    return designability(shape, rod_radius_dl, source, asked, gravity, margin, bounds,
                         tolerance)


def _asked(youngs_modulus: float | None, density: float | None, radius: float | None,
           materials: str | os.PathLike[str] | Sequence[tuple[str, float, float]] | None,
           ) -> list[MaterialQuestion]:
    """The material questions: the one given by its numbers, then the list's."""
    asked: list[MaterialQuestion] = []
    if youngs_modulus is not None or density is not None:
        if density is None:
            raise InputError("give the density with the Young's modulus or the radius")
        if youngs_modulus is None and radius is None:
            raise InputError("give the Young's modulus or the radius with the density")
        numbers = [f"E = {youngs_modulus:g} Pa"] if youngs_modulus is not None else []
        numbers.append(f"{density:g} kg/m^3")
        if radius is not None:
            numbers.append(f"r = {radius:g} m")
        asked.append(("the given material (" + ", ".join(numbers) + ")",
                      youngs_modulus, density, radius))
    if materials is not None:
        rows = read_materials(materials) if isinstance(materials, str | os.PathLike) \
            else materials
        asked.extend((str(n), check_real("youngs_modulus", e, "positive"),
                      check_real("density", rho, "positive"), None) for n, e, rho in rows)
    return asked
