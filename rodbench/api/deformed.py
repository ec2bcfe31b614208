"""``rodbench.forward``: the deformed shape of a natural shape under gravity.

The function behind ``rodbench forward``: it reads the natural shape (a CSV path or an array),
solves the static equilibrium (:func:`~rodbench.model.inextensible.solve_static`, the default)
or relaxes the paper's dynamic DER model (:func:`~rodbench.model.der.simulate_der`), and
returns the deformed shape in the input's units and frame with the equilibrium's flags.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rodbench.api.material import RodLike, as_rod, resolve_dl_over_lgb
from rodbench.api.scenes import SceneLike, resolve_scene
from rodbench.api.shapes import ShapeSource, load_shape
from rodbench.defaults import DER_RADIUS_OVER_DL
from rodbench.errors import InputError, SolveError
from rodbench.model.der import simulate_der
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inextensible import solve_static
from rodbench.model.parameters import Rod
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.pipeline.frame import Shape
from rodbench.validation import check_real

MODELS = ("static", "der")
"""The forward models: inextensible statics (exact, the default) and the paper's DER model."""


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
    """

    xy: np.ndarray
    natural_shape: Shape
    equilibrium: Equilibrium
    dl_over_lgb: float
    model: str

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
        """A converged, stable equilibrium."""
        return self.equilibrium.ok

    @property
    def tip_displacement(self) -> float:
        """Distance the free end moved under gravity, in the shape's units."""
        return float(np.hypot(*(self.xy[-1] - self.natural_shape.xy[-1])))

    @property
    def message(self) -> str:
        """What went wrong, in one sentence; empty for a converged, stable equilibrium."""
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


def _radius_over_dl(rod: Rod | None, radius_over_dl: float | None, dl: float) -> float:
    if rod is not None:
        if radius_over_dl is not None:
            raise InputError("radius_over_dl is the rod's radius over dl when the rod's "
                             "material is given; leave it out")
        return rod.radius_over_dl(dl)
    if radius_over_dl is None:
        return DER_RADIUS_OVER_DL
    return check_real("radius_over_dl", radius_over_dl, "positive")


def _solve(shape: Shape, dl_over_lgb: float, model: str, radius_over_dl: float,
           scene: Scene | None) -> Equilibrium:
    if model == "static" and scene is None:
        return solve_static(shape.turning, dl_over_lgb, shape.theta0)
    if model == "static":
        return solve_scene(shape.turning, dl_over_lgb, shape.theta0, scene)
    return simulate_der(shape.turning, dl_over_lgb, shape.theta0, radius_over_dl=radius_over_dl,
                        scene=scene)


def forward(
    natural: ShapeSource,
    *,
    dl_over_lgb: float | None = None,
    rod: RodLike | None = None,
    model: str = "static",
    radius_over_dl: float | None = None,
    resample: int | None = None,
    check: bool = True,
    scene: SceneLike | None = None,
) -> ForwardResult:
    """The deformed shape under gravity of a rod with the given natural shape.

    Parameters
    ----------
    natural : path or array_like, shape (N, 2)
        Natural (undeformed) shape: a CSV file with header ``x,y`` or node coordinates, node 0
        clamped and the first edge clamped, equally spaced unless ``resample`` is given.
    dl_over_lgb : float, optional
        Edge length over the gravito-bending length (paper eq. 5).
    rod : Rod or mapping, optional
        The rod's material instead of ``dl_over_lgb`` (a :class:`~rodbench.Rod` or a mapping
        of its fields); the edge length is read from the shape, in metres.
    model : {"static", "der"}
        Inextensible statics (energy of paper eqs. 2, 12, minimised by Newton) or the paper's
        dynamic DER model (eqs. 1-3).
    radius_over_dl : float, optional
        DER only: the rod's radius over the edge length (default 0.1); with ``rod`` it is
        ``rod.radius / dl`` and must be left out.
    resample : int, optional
        First resample the polyline to this many equally spaced nodes.
    check : bool, default True
        Raise :class:`~rodbench.errors.SolveError` unless the result is a converged, stable
        equilibrium; with False, return it with its flags (``converged``, ``stable``).
    scene : Scene or mapping, optional
        Loads and a profile beyond the rod's own weight (docs/physics.md, section 10): a
        :class:`~rodbench.Scene`, or a mapping (``tip_mass``, ``buoyancy``,
        ``radius_profile``...) in SI units with ``rod`` and nondimensional with
        ``dl_over_lgb`` (:mod:`rodbench.api.scenes`); ``far_end`` holds the far end too
        (static model only).

    Returns
    -------
    ForwardResult
        The deformed shape in the input's units and frame, with the equilibrium's flags.

    Raises
    ------
    InputError
        Bad shape or parameters, in the sentence ``rodbench forward`` prints.
    SolveError
        With ``check``, when the model did not reach a converged, stable equilibrium.

    Examples
    --------
    A straight 61-node cantilever, 0.6 m long, of the paper's Fig. 2 rod at E = 1e9 Pa:

    >>> import numpy as np
    >>> from rodbench import Rod, forward
    >>> straight = np.column_stack([np.linspace(0.0, 0.6, 61), np.zeros(61)])
    >>> sag = forward(straight, rod=Rod(1e9, 1e-3, 1000.0))
    >>> sag.ok, round(sag.dl_over_lgb, 4), sag.xy[-1].round(3).tolist()
    (True, 0.0428, [0.431, -0.386])
    """
    if model not in MODELS:
        raise InputError(f"model must be 'static' or 'der', got {model!r}")
    shape = load_shape(natural, resample)
    ratio = resolve_dl_over_lgb(dl_over_lgb, rod, shape.dl, shape.length)
    if model == "static" and radius_over_dl is not None:
        raise InputError("radius_over_dl applies to the DER model only (model='der')")
    radius = (_radius_over_dl(None if rod is None else as_rod(rod), radius_over_dl, shape.dl)
              if model == "der" else 0.0)
    eq = _solve(shape, ratio, model, radius,
                resolve_scene(scene, None if rod is None else as_rod(rod), shape))
    result = ForwardResult(shape.to_frame(eq.xy), shape, eq, ratio, model)
    if check and not result.ok:
        raise SolveError(result.message)
    return result
