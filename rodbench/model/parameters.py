"""Physical parameters and the one nondimensional number that decides the statics.

With lengths in units of the edge length ``dl`` and energies in units of ``EI / dl``, the
static shape of an inextensible rod depends only on its natural shape and on
``dl_over_lgb = dl / L_gb`` (paper section 2.2, docs/physics.md, section 2).
"""

from __future__ import annotations

from dataclasses import dataclass

from rodbench.errors import InputError
from rodbench.validation import check_real

STANDARD_GRAVITY = 9.8
"""Gravitational acceleration used by the paper, in m/s^2."""


def gravito_bending_length(
    youngs_modulus: float, radius: float, density: float, gravity: float = STANDARD_GRAVITY
) -> float:
    """Gravito-bending length of a rod with a circular cross-section.

    Paper eq. (5): ``L_gb = (r^2 E / (8 rho g))^(1/3)``.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus ``E`` in Pa.
    radius : float
        Cross-section radius ``r`` in m.
    density : float
        Mass density ``rho`` in kg/m^3.
    gravity : float, default 9.8
        Gravitational acceleration ``g`` in m/s^2.

    Returns
    -------
    float
        ``L_gb`` in m.

    Examples
    --------
    >>> round(gravito_bending_length(1e9, 1e-3, 1000.0), 4)
    0.2336
    """
    e = check_real("youngs_modulus", youngs_modulus, "positive")
    r = check_real("radius", radius, "positive")
    rho = check_real("density", density, "positive")
    g = check_real("gravity", gravity, "positive")
    return (r * r * e / (8.0 * rho * g)) ** (1.0 / 3.0)


def dl_over_lgb_from_physical(
    youngs_modulus: float,
    radius: float,
    density: float,
    dl: float,
    gravity: float = STANDARD_GRAVITY,
) -> float:
    """The governing number ``dl / L_gb`` from physical inputs.

    Parameters
    ----------
    youngs_modulus, radius, density, gravity : float
        As in :func:`gravito_bending_length` (SI units).
    dl : float
        Edge length in m.

    Returns
    -------
    float
        ``dl / L_gb`` (dimensionless).

    Examples
    --------
    >>> round(dl_over_lgb_from_physical(1.78e7, 1e-3, 1000.0, 0.01), 4)
    0.1639
    """
    return check_real("dl", dl, "positive") / gravito_bending_length(
        youngs_modulus, radius, density, gravity
    )


def gravity_weight(dl_over_lgb: float) -> float:
    """Weight per interior node in units of ``EI / dl^2``.

    ``gamma = (dl / L_gb)^3 / 2`` (docs/physics.md, section 2): the energy is
    ``sum 1/2 (kappa - kappabar)^2 + gamma * sum w_k y_k`` with ``y`` in units of ``dl``.
    It equals ``K1 * 4`` with the corrected ``K1 = (dl/L_gb)^3 / 8`` of paper eq. (16).
    """
    return 0.5 * check_real("dl_over_lgb", dl_over_lgb, "positive") ** 3


@dataclass(frozen=True)
class Rod:
    """A rod's material and cross-section, in SI units: what ``dl_over_lgb`` is made of.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus ``E`` in Pa.
    radius : float
        Radius ``r`` of the circular cross-section in m.
    density : float
        Mass density ``rho`` in kg/m^3.
    gravity : float, default 9.8
        Gravitational acceleration ``g`` in m/s^2.
    yield_strain : float, optional
        The material's elastic-limit strain: the largest bending strain ``r |kappa -
        kappabar|`` it takes and springs back (:func:`rodbench.model.metrics.bending_strain`);
        None (the default) checks none.

    Raises
    ------
    InputError
        When a value is missing (``None``), not positive or not finite, or the yield strain is
        not below 1.

    Examples
    --------
    The paper's rods (r = 1 mm, rho = 1000 kg/m^3); at E = 1.78e7 Pa and dl = 1 cm,
    dl/L_gb = 0.1639 (paper Figs. 3 and 5):

    >>> rod = Rod(youngs_modulus=1.78e7, radius=1e-3, density=1000.0)
    >>> round(rod.dl_over_lgb(0.01), 4)
    0.1639
    >>> round(Rod(1e9, 1e-3, 1000.0).gravito_bending_length, 4)
    0.2336
    >>> Rod(1e6, 2e-3, 1100.0, yield_strain=0.5).yield_strain
    0.5
    """

    youngs_modulus: float
    radius: float
    density: float
    gravity: float = STANDARD_GRAVITY
    yield_strain: float | None = None

    def __post_init__(self) -> None:
        values = {"youngs_modulus": self.youngs_modulus, "radius": self.radius,
                  "density": self.density, "gravity": self.gravity}
        missing = [name for name, value in values.items() if value is None]
        if missing:
            names = ", ".join(missing[:-1]) + " and " * (len(missing) > 1) + missing[-1]
            raise InputError(f"the rod's material needs {names} as well")
        for name, value in values.items():
            object.__setattr__(self, name, check_real(name, value, "positive"))
        if self.yield_strain is not None:
            strain = check_real("yield_strain", self.yield_strain, "positive")
            if strain >= 1.0:
                raise InputError(f"yield_strain is a strain, below 1 (0.02 is 2%), got "
                                 f"{self.yield_strain!r}")
            object.__setattr__(self, "yield_strain", strain)

    @property
    def gravito_bending_length(self) -> float:
        """``L_gb = (r^2 E / (8 rho g))^(1/3)`` in m (paper eq. 5)."""
        return gravito_bending_length(self.youngs_modulus, self.radius, self.density,
                                      self.gravity)

    def dl_over_lgb(self, dl: float) -> float:
        """The governing number ``dl / L_gb`` for edges of length ``dl`` m (paper eq. 5)."""
        return check_real("the edge length", dl, "positive") / self.gravito_bending_length

    def radius_over_dl(self, dl: float) -> float:
        """``r / dl``, the extra number of the extensible DER model (docs/physics.md, section 2)."""
        return self.radius / check_real("the edge length", dl, "positive")
