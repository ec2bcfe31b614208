"""A design in the ``thickness`` space (``design(..., space="thickness")``): a rod of one material
with a given natural shape (straight by default) whose radius per edge holds the target, by
the bottom-up moment balance (docs/physics.md, section 12; docs/guide/making.md)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.defaults import THICKNESS_SOLVER, THICKNESS_SPACE
from rodbench.errors import InputError
from rodbench.inverse.thickness import ThicknessResult, radius_profile
from rodbench.model.contact import self_contact
from rodbench.model.geometry import turning_to_xy
from rodbench.pipeline.frame import Shape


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


def thickness_design(shape: Shape, natural_turning: np.ndarray | None, youngs_modulus: float,
                     density: float, gravity: float | None,
                     radius_range: tuple[float, float] | None) -> ThicknessDesign:
    """The radius per edge of a rod of one material that sags into the target ``shape`` (its
    units read as metres), on the natural turning angles given (straight when None).

    Raises
    ------
    InputError
        Every refusal of :func:`~rodbench.inverse.thickness.radius_profile`; one sentence.
    """
    radius, result = radius_profile(shape.xy, youngs_modulus, density, natural=natural_turning,
                                    radius_range=radius_range, gravity=gravity)
    turning = np.zeros_like(shape.turning) if natural_turning is None else natural_turning
    natural_xy = turning_to_xy(turning, shape.theta0, shape.dl,
                               (float(shape.origin[0]), float(shape.origin[1])))
    widest = float(radius.max())
    return ThicknessDesign(radius, natural_xy, result,
                           self_contact(natural_xy, widest).found,
                           self_contact(shape.xy, widest).found)


def thickness_material(rod: object, given: Mapping[str, object]) -> tuple[float, float,
                                                                          float | None]:
    """The ``(youngs_modulus, density, gravity)`` of a thickness design's ``rod``, a mapping
    without a radius (the radius is the answer), checked with the options ``given`` that do
    not apply to it (each must be None).

    Raises
    ------
    InputError
        An option that does not apply, a rod with a radius or without its modulus or density.
    """
    extra = next((name for name, value in given.items() if value is not None), None)
    if extra is not None:
        raise InputError(f"space='thickness' designs a radius per edge of an equally spaced "
                         f"target for the rod's youngs_modulus and density alone; drop {extra}")
    material = dict(rod) if isinstance(rod, Mapping) else None
    if material is None or material.get("radius") is not None:
        raise InputError("space='thickness' needs the material without a radius: "
                         "rod={'youngs_modulus': E, 'density': rho} (--youngs-modulus and "
                         "--density)")
    if material.get("youngs_modulus") is None or material.get("density") is None:
        raise InputError("space='thickness' needs the material: youngs_modulus and density "
                         "(--youngs-modulus and --density)")
    return material["youngs_modulus"], material["density"], material.get("gravity")
