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
            "fold": bool(self.equilibrium.fold),
            "fold_load": self.equilibrium.fold_load,
            "buckling_load": self.equilibrium.info.get("buckling_load"),
            "message": self.message,
        }

    @property
    def tip_displacement(self) -> float:
        """Distance the free end moved under gravity, in the shape's units."""
        return float(np.hypot(*(self.xy[-1] - self.natural_shape.xy[-1])))

    @property
    def message(self) -> str:
        """What went wrong and how the loading went, in one sentence: where the stable branch
        folded or buckled (:func:`loading_sentence`); empty for a converged, stable
        equilibrium that the loads reached on one stable branch."""
        if self.physical is not None:
            solves = zip(self.physical.n_nodes, self.physical.equilibria, strict=True)
            loading = next((f"the rod at {n} nodes: {loading_sentence(eq)}" for n, eq in solves
                            if loading_sentence(eq)), "")
            return "; ".join(part for part in (self.physical.message, loading) if part)
        eq = self.equilibrium
        loading = loading_sentence(eq)
        if eq.ok:
            return loading
        if self.model == "static" and "fold_stage" in eq.info:
            what = ("stopped short of its support and full load" if not eq.converged
                    else "ended at an unstable equilibrium")
            path = loading or ("the far end brought to its support, then the loads raised "
                               "from zero")
            return f"the static solve of the held rod {what}: {path}"
        if self.model == "static":
            what = "did not converge" if not eq.converged else "ended at an unstable equilibrium"
            failed = (f"the static solve {what} (full-load Newton, then load continuation from "
                      f"zero gravity; relative residual {eq.residual:.2g})")
            return "; ".join(part for part in (failed, loading) if part)
        what = "did not come to rest" if not eq.converged else "came to rest at an unstable state"
        return (f"the DER relaxation {what} after {eq.iterations} time steps (relative "
                f"residual {eq.residual:.2g})")


def loading_sentence(eq: Equilibrium) -> str:
    """How the slowly raised loads went, where not simply up one stable branch to full load
    (docs/physics.md, sections 7 and 10): where a symmetric bifurcation buckled the rod onto a
    stable branch, or where the stable branch folded and what the shape is then; empty
    otherwise."""
    parts = []
    buckling = eq.info.get("buckling_load")
    if buckling is not None:
        said = (f"buckled at lam = {buckling:.4g} of the load onto a stable branch (a symmetric "
                "bifurcation, not a fold: nothing snaps, and the mirror shape is as good)")
        continuum = eq.info.get("continuum_buckling_load")
        if continuum is not None:
            said += (f"; the continuum predicts lam = {continuum:.4g} (pi^2/4 EI/L^2 for a "
                     "compressive tip load)")
        parts.append(said)
    if eq.fold and eq.info.get("fold_stage") == "support":
        parts.append(f"the stable path folds {eq.info['support_fraction']:.3g} of the way as "
                     "the far end is brought to its support, before any load: the shape is the "
                     "last stable one on that way")
    elif eq.fold and "fold_stage" in eq.info:
        parts.append(f"the loading folds at lam = {eq.fold_load:.4g} of the load, the far end "
                     "at its support: the shape is the last stable one, at that part of the "
                     "load")
    elif eq.fold:
        parts.append(f"the loading folds at lam = {eq.fold_load:.4g} of the load: the stable "
                     "branch from the natural shape ends there and the rod snaps through; the "
                     "shape is one it may land on (a descent just past the fold, then the "
                     "loads raised on), not the statics' answer")
    return "; ".join(parts)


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
