"""``rodbench.designable``: the materials that can make a target (docs/physics.md, section 11).

The API's part: the target read, the bounds, the radius and the material questions checked in
the user's units (:mod:`rodbench.model.units`), then one call into
:func:`rodbench.pipeline.designability.designability`, which scans and bisects ``dl/L_gb``
(each value three forward solves of the closed-form design) and turns the range into each
material's smallest radius or Young's modulus. Asked about no material, it answers for the
packaged table of typical ones (:func:`rodbench.model.materials.typical_materials`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from rodbench.api.shapes import ShapeSource, load_shape
from rodbench.defaults import DESIGNABLE_BOUNDS, DESIGNABLE_TOLERANCE, MARGIN, RADIUS_OVER_DL
from rodbench.errors import InputError
from rodbench.model.materials import Material, read_materials, typical_materials
from rodbench.model.parameters import STANDARD_GRAVITY
from rodbench.model.units import check_slender, check_units
from rodbench.pipeline.designability import Designability, MaterialQuestion, designability
from rodbench.validation import check_real

MaterialRows = (str | os.PathLike[str]
                | Sequence[Material | tuple[str, float, float]
                           | tuple[str, float, float, float | None]])
"""Materials as a CSV path, or as :class:`~rodbench.model.materials.Material` rows or tuples
``(name, E, density[, yield_strain])``."""


def designable(
    target: ShapeSource,
    *,
    radius_over_dl: float | None = None,
    radius: float | None = None,
    youngs_modulus: float | None = None,
    density: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    materials: MaterialRows | None = None,
    yield_strain: float | None = None,
    margin: float = MARGIN,
    bounds: tuple[float, float] = DESIGNABLE_BOUNDS,
    tolerance: float = DESIGNABLE_TOLERANCE,
    resample: int | None = None,
) -> Designability:
    """The range of dl/L_gb in which the target is designable, and what materials make it.

    Designable means: the closed-form design is certified stable, the slowly loaded rod
    reaches the target, the design holds with the stiffness ``margin``, neither it nor the
    target passes through itself (docs/physics.md, section 11) and, where the elastic-limit
    strain is known, the loaded rod's largest bending strain ``r |kappa - kappabar|`` is
    within it.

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
    materials : path or sequence of Material or (name, E, density[, yield_strain]), optional
        Materials (a CSV ``name,youngs_modulus,density``, optionally ``yield_strain`` and
        ``source``): each one's smallest radius within its yield strain (``yield_strain``
        where a row has none). Not given, and no ``youngs_modulus``, ``density`` or
        ``radius`` either: the packaged table of typical materials
        (:func:`rodbench.model.materials.typical_materials`); an empty sequence asks about
        none.
    yield_strain : float, optional
        The elastic-limit strain of the given material, and of the scan at the radius: a
        ``dl/L_gb`` whose closed-form design's loaded rod strains further is not
        designable.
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
    if yield_strain is not None:
        yield_strain = _limit(yield_strain)
    if radius is not None:
        radius = check_real("radius", radius, "positive")
        check_slender(radius, shape.length)
        if youngs_modulus is not None and density is not None:
            check_units(shape.length, check_real("youngs_modulus", youngs_modulus, "positive"),
                        radius, check_real("density", density, "positive"),
                        check_real("gravity", gravity, "positive"))
    if radius_over_dl is not None:
        rod_radius_dl = check_real("radius_over_dl", radius_over_dl, "positive")
        check_slender(rod_radius_dl * shape.dl, shape.length, "the radius radius_over_dl * dl")
        source = "radius_over_dl"
    elif radius is not None:
        rod_radius_dl, source = radius / shape.dl, "radius"
    else:
        rod_radius_dl, source = RADIUS_OVER_DL, "assumed"
    asked = _asked(youngs_modulus, density, radius, materials, yield_strain)
    return designability(shape, rod_radius_dl, source, asked, gravity, margin, bounds,
                         tolerance, yield_strain)


def _limit(strain: object) -> float:
    """A yield strain: positive and below 1."""
    value = check_real("yield_strain", strain, "positive")
    if value >= 1.0:
        raise InputError(f"yield_strain is a strain, below 1 (0.02 is 2%), got {strain!r}")
    return value


def _rows(materials: MaterialRows) -> list[Material]:
    """The materials of a CSV path or of a sequence of rows, checked."""
    if isinstance(materials, str | os.PathLike):
        return read_materials(materials)
    rows = []
    for row in materials:
        if not isinstance(row, Material):
            name, e, rho, *rest = row
            row = Material(str(name), e, rho, rest[0] if rest else None)
        rows.append(Material(row.name, check_real("youngs_modulus", row.youngs_modulus,
                                                  "positive"),
                             check_real("density", row.density, "positive"),
                             None if row.yield_strain is None else _limit(row.yield_strain),
                             row.source))
    return rows


def _asked(youngs_modulus: float | None, density: float | None, radius: float | None,
           materials: MaterialRows | None, yield_strain: float | None,
           ) -> list[MaterialQuestion]:
    """The material questions: the one given by its numbers, then the list's, or the
    packaged table's where no material number (nor a radius) is given."""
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
        if yield_strain is not None:
            numbers.append(f"yield strain {yield_strain:g}")
        asked.append(MaterialQuestion("the given material (" + ", ".join(numbers) + ")",
                                      youngs_modulus, density, radius, yield_strain))
    if materials is None and not asked and radius is None:
        materials = typical_materials()
    if materials is not None:
        asked.extend(MaterialQuestion(m.name, m.youngs_modulus, m.density, None,
                                      yield_strain if m.yield_strain is None else m.yield_strain,
                                      m.source) for m in _rows(materials))
    return asked
