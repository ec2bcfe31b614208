"""The deformed shape of a natural shape, as :func:`rodbench.forward` answers it.

:class:`ForwardResult` holds the deformed shape in the natural shape's units and frame with
the flags of the solve; :func:`solve_discrete` solves the paper's discrete rod with the
chosen model (the continuous rod's solve is :func:`rodbench.model.physical.solve_physical`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.model.der import simulate_der
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inextensible import solve_static
from rodbench.model.physical import PhysicalSolve
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.pipeline.frame import Shape


@dataclass(frozen=True, repr=False)
class ForwardResult:
    """The deformed shape of a natural shape and how it was reached.

    Attributes
    ----------
    xy : ndarray, shape (N, 2)
        Deformed node coordinates, in the natural shape's units and frame (same node 0 and
        clamped first edge).
    natural_shape : Shape
        The natural shape as solved (after resampling).
    equilibrium : Equilibrium
        The model's result, in units of ``dl`` with node 0 at the origin.
    dl_over_lgb : float
        Edge length over the gravito-bending length used.
    model : str
        ``"static"`` or ``"der"``.
    physical : PhysicalSolve or None
        With a material and the static model: the continuous rod's solve (three discrete
        rods and their extrapolation); ``equilibrium`` is then the finest rod's. None for the
        paper's discrete rod.
    """

    xy: np.ndarray
    natural_shape: Shape
    equilibrium: Equilibrium
    dl_over_lgb: float
    model: str
    physical: PhysicalSolve | None = None

    def __repr__(self) -> str:
        eq = self.equilibrium
        return (f"ForwardResult({self.natural_shape.n_nodes} nodes, "
                f"dl/L_gb = {self.dl_over_lgb:.4g}, "
                f"model {self.model}, converged {eq.converged}, stable {eq.stable}, "
                f"{eq.iterations} iterations, tip moved {self.tip_displacement:.4g})")

    @property
    def converged(self) -> bool:
        """The model met its convergence criterion."""
        return self.equilibrium.converged

    @property
    def stable(self) -> bool:
        """Converged to a stable equilibrium (LDL^T pivots positive, docs/physics.md, section 3)."""
        return self.equilibrium.stable

    @property
    def ok(self) -> bool:
        """A converged, stable equilibrium (of every discrete rod, for a physical rod)."""
        return self.equilibrium.ok if self.physical is None else self.physical.ok

    @property
    def discretisation_error(self) -> float | None:
        """Estimated largest distance of ``xy`` from the continuous rod, over ``L``; None
        for the paper's discrete rod, which is exact for itself."""
        return None if self.physical is None else self.physical.discretisation_error

    @property
    def discretisation_error_units(self) -> float | None:
        """:attr:`discretisation_error` in the shape's units."""
        error = self.discretisation_error
        return None if error is None else error * self.natural_shape.length

    def to_dict(self) -> dict[str, Any]:
        """The summary ``rodbench forward --json`` prints, as plain values (None for NaN)."""
        return {
            "n_nodes": self.natural_shape.n_nodes,
            "dl_over_lgb": self.dl_over_lgb,
            "model": self.model,
            "ok": self.ok,
            "converged": self.converged,
            "stable": self.stable,
            "tip_displacement": self.tip_displacement,
            "length": self.natural_shape.length,
            "physical": self.physical is not None,
            "rod_nodes": None if self.physical is None else list(self.physical.n_nodes),
            "discretisation_error": self.discretisation_error,
            "discretisation_error_units": self.discretisation_error_units,
            "message": self.message,
        }

    @property
    def tip_displacement(self) -> float:
        """Distance the free end moved under gravity, in the shape's units."""
        return float(np.hypot(*(self.xy[-1] - self.natural_shape.xy[-1])))

    @property
    def message(self) -> str:
        """What went wrong, in one sentence; empty for a converged, stable equilibrium."""
        if self.physical is not None:
            return self.physical.message
        eq = self.equilibrium
        if eq.ok:
            return ""
        if self.model == "static":
            what = "did not converge" if not eq.converged else "ended at an unstable equilibrium"
            return (f"the static solve {what} (full-load Newton, then load continuation from "
                    f"zero gravity; relative residual {eq.residual:.2g})")
        what = "did not come to rest" if not eq.converged else "came to rest at an unstable state"
        return (f"the DER relaxation {what} after {eq.iterations} time steps (relative "
                f"residual {eq.residual:.2g})")



def solve_discrete(shape: Shape, dl_over_lgb: float, model: str, radius_over_dl: float,
                   scene: Scene | None) -> Equilibrium:
    """The paper's discrete rod of ``shape`` (node 0 and its first edge clamped): statics, in
    its scene, or the DER relaxation."""
    if model == "static" and scene is None:
        return solve_static(shape.turning, dl_over_lgb, shape.theta0)
    if model == "static":
        return solve_scene(shape.turning, dl_over_lgb, shape.theta0, scene)
    return simulate_der(shape.turning, dl_over_lgb, shape.theta0, radius_over_dl=radius_over_dl,
                        scene=scene)
