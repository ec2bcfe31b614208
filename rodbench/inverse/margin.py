"""The stiffness margin of a design: does it still hold when E is a little off?

A design on the very edge of the stable set snaps at the first imperfection, and two careful
solvers disagree whether it holds. A design *holds with margin* ``m`` when its forward solve is
a converged, stable equilibrium at the nominal ``dl/L_gb`` and also with Young's modulus
``m`` lower and ``m`` higher, and those two shapes stay close to the nominal one (no snap to
another branch). Since ``L_gb = (r^2 E / (8 rho g))^(1/3)`` (paper eq. 5),
``dl/L_gb`` scales as ``E^(-1/3)``: ``m = 1%`` means ``dl/L_gb`` 0.34% higher and 0.33% lower.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rodbench.model.equilibrium import Equilibrium
from rodbench.model.metrics import max_deviation

SHAPE_TOL = 0.02
"""Largest node distance, over ``L``, between the nominal and a perturbed shape that counts as
"close to the same shape". A 1% change of E moves a design away from a fold by well under
1e-2 L (linear response); a snap to another branch moves it by a sizeable fraction of L."""

Forward = Callable[[np.ndarray, float], Equilibrium]
"""Forward solve ``(natural, dl_over_lgb) -> Equilibrium`` at a fixed clamp."""


def perturbed_dl_over_lgb(dl_over_lgb: float, margin: float) -> tuple[float, float]:
    """``dl/L_gb`` at Young's modulus ``(1 - margin) E`` and ``(1 + margin) E`` (eq. 5)."""
    if not 0.0 <= margin < 1.0:
        raise ValueError(f"margin must be in [0, 1), got {margin:g}")
    return (dl_over_lgb * (1.0 - margin) ** (-1.0 / 3.0),
            dl_over_lgb * (1.0 + margin) ** (-1.0 / 3.0))


@dataclass(frozen=True)
class MarginCheck:
    """Whether a design holds with a stiffness margin.

    Attributes
    ----------
    holds : bool
        Converged and stable at the nominal and both perturbed stiffnesses, each perturbed
        shape within :data:`SHAPE_TOL` L of the nominal one.
    margin : float
        Relative change of Young's modulus tested.
    deviation : float
        Largest node distance over ``L`` between a perturbed and the nominal shape (inf when a
        solve failed).
    nominal : Equilibrium
        The design's equilibrium at the nominal stiffness.
    perturbed : tuple of Equilibrium
        Its equilibria at ``(1 - margin) E`` and ``(1 + margin) E`` (empty when the margin is 0
        or the nominal solve failed).
    """

    holds: bool
    margin: float
    deviation: float
    nominal: Equilibrium
    perturbed: tuple[Equilibrium, ...] = ()


def assess_margin(
    natural: np.ndarray, dl_over_lgb: float, margin: float, solve: Forward
) -> MarginCheck:
    """Assess whether the design ``natural`` holds with stiffness margin ``margin``.

    Parameters
    ----------
    natural : array_like, shape (N-2,)
        Natural turning angles of the design.
    dl_over_lgb : float
        Nominal edge length over the gravito-bending length.
    margin : float
        Relative error of Young's modulus to tolerate, in [0, 1); 0 tests the nominal only.
    solve : callable
        Forward solve ``(natural, dl_over_lgb) -> Equilibrium`` at the design's clamp (three
        calls, or one when the nominal solve fails).

    Returns
    -------
    MarginCheck
        The verdict and the equilibria behind it; a design that does not hold is reported
        there, not raised.
    """
    natural = np.asarray(natural, dtype=float)
    nominal = solve(natural, dl_over_lgb)
    if not nominal.ok:
        return MarginCheck(False, margin, np.inf, nominal)
    if margin == 0.0:
        return MarginCheck(True, margin, 0.0, nominal)
    perturbed = tuple(solve(natural, r) for r in perturbed_dl_over_lgb(dl_over_lgb, margin))
    deviation = max(max_deviation(eq.xy, nominal.xy) if eq.ok else np.inf for eq in perturbed)
    return MarginCheck(bool(deviation <= SHAPE_TOL), margin, float(deviation), nominal,
                       perturbed)
