"""Units and slenderness: whether a rod's numbers are in the units the functions take.

Where :func:`rodbench.design`, :func:`rodbench.forward` and :func:`rodbench.designable` read
the material and the shape, these checks turn a unit slip into one sentence before anything
is solved: a shape in millimetres with an SI material (the rod is more than
:data:`~rodbench.defaults.UNITS_LENGTH_OVER_LGB` gravito-bending lengths long; so too a
``dl_over_lgb`` given that makes it so), a
radius not small beside the rod (above
:data:`~rodbench.defaults.SLENDER_RADIUS_OVER_LENGTH` of its length), and a tip mass over
:data:`~rodbench.defaults.TIP_MASS_OVER_ROD` times the rod's own.
"""

from __future__ import annotations

from rodbench.defaults import SLENDER_RADIUS_OVER_LENGTH, TIP_MASS_OVER_ROD, UNITS_LENGTH_OVER_LGB
from rodbench.errors import InputError
from rodbench.model.parameters import gravito_bending_length


def check_units(length: float, youngs_modulus: float, radius: float, density: float,
                gravity: float) -> None:
    """Refuse a rod ``length`` m long that is more than
    :data:`~rodbench.defaults.UNITS_LENGTH_OVER_LGB` gravito-bending lengths (paper eq. 5)
    of its material: the question whether the shape's units are metres comes first.

    Examples
    --------
    >>> check_units(0.2, 1e6, 2e-3, 1100.0, 9.8)
    >>> check_units(200.0, 1e6, 2e-3, 1100.0, 9.8)
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: the shape is 200 long: are its units metres? ...
    """
    lgb = gravito_bending_length(youngs_modulus, radius, density, gravity)
    if length / lgb > UNITS_LENGTH_OVER_LGB:
        raise InputError(
            f"the shape is {length:.3g} long: are its units metres? A rod of this material "
            f"(E = {youngs_modulus:.3g} Pa, r = {radius:.3g} m, rho = {density:.4g} kg/m^3) "
            f"{length:.4g} m long is {length / lgb:.3g} gravito-bending lengths (L_gb = "
            f"{lgb:.3g} m; more than {UNITS_LENGTH_OVER_LGB:g}) and hangs like a chain; a "
            "shape drawn in millimetres needs its coordinates divided by 1000")


def check_dl_over_lgb(dl_over_lgb: float, n_edges: float) -> None:
    """Refuse a ``dl_over_lgb`` that makes a rod of ``n_edges`` edges (its length over
    ``dl``) more than
    :data:`~rodbench.defaults.UNITS_LENGTH_OVER_LGB` gravito-bending lengths long.

    Examples
    --------
    >>> check_dl_over_lgb(0.15, 40)
    >>> check_dl_over_lgb(139.0, 40)
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: dl_over_lgb = 139 makes the rod 5.56e+03 gravito-bending ...
    """
    if dl_over_lgb * n_edges > UNITS_LENGTH_OVER_LGB:
        raise InputError(
            f"dl_over_lgb = {dl_over_lgb:.4g} makes the rod {dl_over_lgb * n_edges:.3g} "
            f"gravito-bending lengths long (more than {UNITS_LENGTH_OVER_LGB:g}), which hangs "
            "like a chain: is it the edge length over L_gb (paper eq. 5), and not its "
            "inverse?")


def check_slender(radius: float, length: float, what: str = "the rod's radius") -> None:
    """Refuse a ``radius`` above :data:`~rodbench.defaults.SLENDER_RADIUS_OVER_LENGTH` of the
    rod's ``length`` (both in m, or both in the shape's units).

    Examples
    --------
    >>> check_slender(2e-3, 0.2)
    >>> check_slender(2.0, 0.2)
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: the rod's radius 2 is not small beside the rod's length 0.2 ...
    """
    if radius > SLENDER_RADIUS_OVER_LENGTH * length:
        raise InputError(
            f"{what} {radius:.3g} is not small beside the rod's length {length:.3g} (at most "
            f"L/{1.0 / SLENDER_RADIUS_OVER_LENGTH:g} = {SLENDER_RADIUS_OVER_LENGTH * length:.3g}"
            " for the slender rod of the model): is it in metres, and a radius, not a length?")


def check_mass(what: str, mass: float, ratio: float, physical: bool) -> None:
    """Refuse a ``mass`` that is ``ratio`` times the rod's own, above
    :data:`~rodbench.defaults.TIP_MASS_OVER_ROD`, asking whether its units are right:
    kg where the material is ``physical``, else a fraction of the uniform reference rod's own
    mass.

    Examples
    --------
    >>> check_mass("the tip mass", 5.0, 1200.0, True)
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: the tip mass 5 kg is 1.2e+03 times the rod's own mass, ...
    """
    if ratio <= TIP_MASS_OVER_ROD:
        return
    units = ("kg; a mass in grams is 1000 times too large" if physical else
             "with dl_over_lgb a mass is a fraction of the uniform reference rod's own, kg go "
             "with its material")
    raise InputError(
        f"{what} {mass:.3g}{' kg' if physical else ''} is {ratio:.3g} times the rod's own "
        f"mass, more than the {TIP_MASS_OVER_ROD:g} beyond which the rod is a string holding "
        f"a weight: are its units right ({units})?")
