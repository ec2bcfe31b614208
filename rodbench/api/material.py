"""The governing number ``dl_over_lgb`` of a shape, given directly or by the rod's material,
and the rod's radius for the self-contact check.

Every user-facing function takes either ``dl_over_lgb`` or ``rod=Rod(...)``; with a rod, the
edge length ``dl`` is read from the shape, in metres (paper eq. 5, docs/physics.md, section 2),
after the checks of :mod:`rodbench.model.units` (a shape in millimetres, a radius not small
beside the rod).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields

from rodbench.defaults import RADIUS_OVER_DL
from rodbench.errors import InputError
from rodbench.model.parameters import STANDARD_GRAVITY, Rod
from rodbench.model.units import check_dl_over_lgb, check_slender, check_units
from rodbench.pipeline.contact import ContactRadius
from rodbench.validation import check_real

RodLike = Rod | Mapping[str, float | None]
"""A :class:`Rod`, or a mapping of its fields (``youngs_modulus``, ``radius``, ``density``,
``gravity``, ``yield_strain``), as the command line gathers them."""

NO_MATERIAL = (
    "give dl_over_lgb, or the rod's youngs_modulus, radius and density (on the command line "
    "--dl-over-lgb, or --youngs-modulus, --radius and --density)"
)
BOTH_MATERIALS = "give either dl_over_lgb or the rod's material, not both"
YIELD_WITHOUT_ROD = (
    "the yield strain is the rod's material's: give it with the rod's youngs_modulus, radius "
    "and density (--youngs-modulus, --radius and --density), not with dl_over_lgb"
)


def as_rod(rod: RodLike) -> Rod:
    """The :class:`Rod` itself, or one made of a mapping of its fields (gravity and the yield
    strain optional)."""
    if isinstance(rod, Rod):
        return rod
    if not isinstance(rod, Mapping):
        raise InputError(f"rod must be a rodbench.Rod, got {type(rod).__name__}")
    names = [f.name for f in fields(Rod)]
    unknown = sorted(set(rod) - set(names))
    if unknown:
        raise InputError(f"a rod has no {', '.join(unknown)}; its fields are {', '.join(names)}")
    gravity = rod.get("gravity")
    return Rod(rod.get("youngs_modulus"), rod.get("radius"), rod.get("density"),
               STANDARD_GRAVITY if gravity is None else gravity, rod.get("yield_strain"))


def resolve_dl_over_lgb(dl_over_lgb: float | None, rod: RodLike | None, dl: float,
                        length: float) -> float:
    """``dl / L_gb`` from exactly one of ``dl_over_lgb`` and ``rod`` (edge length ``dl`` and
    rod length ``length`` in m); a rod's are checked first for their units
    (:func:`~rodbench.model.units.check_units`) and its radius for slenderness
    (:func:`~rodbench.model.units.check_slender`).

    Raises
    ------
    InputError
        When neither or both are given, a rod's field is missing, or a value is not positive
        and finite; when the rod is more than
        :data:`~rodbench.defaults.UNITS_LENGTH_OVER_LGB` gravito-bending lengths long (a
        shape in millimetres with an SI rod, or a ``dl_over_lgb`` too large), or the radius
        is not small beside it.

    Examples
    --------
    >>> round(resolve_dl_over_lgb(None, Rod(1e9, 1e-3, 1000.0), 0.01, 0.4), 4)
    0.0428
    >>> resolve_dl_over_lgb(0.1, None, 0.01, 0.4)
    0.1
    >>> resolve_dl_over_lgb(0.1, {"youngs_modulus": 1e9}, 0.01, 0.4)
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: give either dl_over_lgb or the rod's material, not both
    """
    if dl_over_lgb is not None and rod is not None:
        only_yield = isinstance(rod, Mapping) and set(rod) == {"yield_strain"}
        raise InputError(YIELD_WITHOUT_ROD if only_yield else BOTH_MATERIALS)
    if rod is not None:
        made = as_rod(rod)
        check_units(length, made.youngs_modulus, made.radius, made.density, made.gravity)
        check_slender(made.radius, length)
        return made.dl_over_lgb(dl)
    if dl_over_lgb is None:
        raise InputError(NO_MATERIAL)
    ratio = check_real("dl_over_lgb", dl_over_lgb, "positive")
    check_dl_over_lgb(ratio, length / dl)
    return ratio


def contact_radius(rod: RodLike | None, radius_over_dl: float | None, dl: float) -> ContactRadius:
    """The radius of the check: the rod's, else ``radius_over_dl * dl``, else the assumed one.

    Raises
    ------
    InputError
        When both a rod and ``radius_over_dl`` are given, or it is not positive.
    """
    if rod is not None and radius_over_dl is not None:
        raise InputError("give the radius once: the rod's material has one, so leave out "
                         "radius_over_dl (--radius-over-dl)")
    if rod is not None:
        return ContactRadius(as_rod(rod).radius, "rod")
    if radius_over_dl is not None:
        return ContactRadius(check_real("radius_over_dl", radius_over_dl, "positive") * dl,
                             "radius_over_dl")
    return ContactRadius(RADIUS_OVER_DL * dl, "assumed")
