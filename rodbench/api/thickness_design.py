"""A design in the ``thickness`` space (``design --space thickness``): a rod of one material
with a given natural shape (straight by default) whose radius per edge holds the target, by
the bottom-up moment balance (docs/physics.md, section 12; docs/guide/making.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.api.shapes import ShapeSource, load_shape
from rodbench.errors import InputError
from rodbench.inverse.thickness import ThicknessResult, radius_profile
from rodbench.model.contact import self_contact
from rodbench.model.geometry import turning_to_xy

THICKNESS_SPACE = "thickness"
"""The name ``--space`` gives the space of a radius per edge."""
THICKNESS_SOLVER = "moment-balance"
"""What answers in the thickness space: the bottom-up moment balance, a closed form."""


@dataclass(frozen=True)
class ThicknessDesign:
    """A radius profile that holds a target, with the natural shape it is made on.

    Attributes
    ----------
    radius : ndarray, shape (N-1,)
        Radius of each edge in m (the target read as metres).
    natural_xy : ndarray, shape (N, 2)
        The natural shape at the target's clamp, in its frame.
    result : ThicknessResult
        The sweep and its checks (the eq. 7 error of the forward solve, the certificate).
    natural_self_contact, deformed_self_contact : bool
        Whether the natural shape or the target pass through themselves at the largest radius.
    """

    radius: np.ndarray
    natural_xy: np.ndarray
    result: ThicknessResult
    natural_self_contact: bool
    deformed_self_contact: bool

    def to_dict(self) -> dict[str, Any]:
        """The summary ``design --space thickness --json`` prints."""
        return {"space": THICKNESS_SPACE, "solver": THICKNESS_SOLVER,
                "n_nodes": int(self.natural_xy.shape[0]),
                "radius_profile": [float(r) for r in self.radius],
                "error": float(self.result.error), "stable": self.result.stable,
                "reached": self.result.ok,
                "natural_self_contact": self.natural_self_contact,
                "deformed_self_contact": self.deformed_self_contact}

    def __str__(self) -> str:
        return (f"{THICKNESS_SOLVER}: radii {self.radius.min():.4g} to {self.radius.max():.4g} m "
                f"over {self.radius.size} edges, eq. 7 error {self.result.error:.3g}")


def design_thickness_profile(
    target: ShapeSource, *, youngs_modulus: float, density: float,
    gravity: float | None = None, natural: ShapeSource | None = None,
    radius_range: tuple[float, float] | None = None, resample: int | None = None,
) -> ThicknessDesign:
    """The radius per edge of a rod of one material that sags into ``target``.

    Parameters
    ----------
    target : path or array_like, shape (N, 2)
        The target in m, equally spaced (or ``resample`` it).
    youngs_modulus, density : float
        ``E`` in Pa and ``rho`` in kg/m^3.
    gravity : float, optional
        ``g`` in m/s^2.
    natural : path or array_like, shape (N, 2), optional
        The natural shape (only its turning angles count); straight when not given.
    radius_range : (r_min, r_max), optional
        Bounds on every radius in m.
    resample : int, optional
        Resample both shapes to this many equally spaced nodes first.

    Raises
    ------
    InputError
        A natural shape of another number of nodes, and every refusal of
        :func:`~rodbench.inverse.thickness.radius_profile`; one sentence.
    """
    shape = load_shape(target, resample)
    turning = None
    if natural is not None:
        turning = load_shape(natural, resample).turning
        if turning.size != shape.turning.size:
            raise InputError(f"the natural shape has {turning.size + 2} nodes and the target "
                             f"{shape.n_nodes}; give both with one number of nodes")
    radius, result = radius_profile(shape.xy, youngs_modulus, density, natural=turning,
                                    radius_range=radius_range, gravity=gravity)
    natural_turning = np.zeros_like(shape.turning) if turning is None else turning
    natural_xy = turning_to_xy(natural_turning, shape.theta0, shape.dl,
                               (float(shape.origin[0]), float(shape.origin[1])))
    widest = float(radius.max())
    return ThicknessDesign(radius, natural_xy, result,
                           self_contact(natural_xy, widest).found,
                           self_contact(shape.xy, widest).found)
