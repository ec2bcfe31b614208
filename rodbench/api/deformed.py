"""``rodbench.forward``: the deformed shape of a natural shape under gravity.

The function behind ``rodbench forward``: it reads the natural shape (a CSV path or an array),
solves the static equilibrium (:func:`~rodbench.model.inextensible.solve_static`, the default)
or relaxes the paper's dynamic DER model (:func:`~rodbench.model.der.simulate_der`), and
returns the deformed shape in the input's units and frame with the equilibrium's flags.

With the rod's material (``rod=``) the shape is the rod a person makes: its points are samples
of a smooth curve leaving the clamp at the first point, and the static answer is the continuous
rod's, solved at second order and extrapolated (:func:`rodbench.model.physical.solve_physical`),
with its estimated ``discretisation_error``. With ``dl_over_lgb`` it is the paper's discrete
rod, node 0 and the first edge clamped, as the benchmark defines it.
"""

from __future__ import annotations

from rodbench.api.material import RodLike, as_rod, resolve_dl_over_lgb
from rodbench.api.scenes import SceneLike, resolve_scene
from rodbench.api.shapes import ShapeSource, load_shape, physical_shape
from rodbench.defaults import DER_RADIUS_OVER_DL, MODELS
from rodbench.errors import InputError, SolveError
from rodbench.model.parameters import Rod
from rodbench.model.physical import PhysicalRod, solve_physical
from rodbench.pipeline.deformed import ForwardResult, solve_discrete
from rodbench.validation import check_real


def _radius_over_dl(rod: Rod | None, radius_over_dl: float | None, dl: float) -> float:
    if rod is not None:
        if radius_over_dl is not None:
            raise InputError("radius_over_dl is the rod's radius over dl when the rod's "
                             "material is given; leave it out")
        return rod.radius_over_dl(dl)
    if radius_over_dl is None:
        return DER_RADIUS_OVER_DL
    return check_real("radius_over_dl", radius_over_dl, "positive")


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
        Natural (undeformed) shape: a CSV file with header ``x,y`` or node coordinates. With
        ``dl_over_lgb``: node 0 and the first edge clamped, equally spaced unless ``resample``
        is given. With ``rod`` (static model): samples of the smooth curve to make, from where
        it leaves the clamp (the first point, in the curve's direction there), any spacing.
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
        The deformed shape in the input's units and frame, with the equilibrium's flags; with
        ``rod`` and the static model the continuous rod's, with its estimated
        ``discretisation_error``.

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
    (True, 0.0428, [0.424, -0.394])
    """
    if model not in MODELS:
        raise InputError(f"model must be 'static' or 'der', got {model!r}")
    if rod is not None and dl_over_lgb is None and model == "static":
        result = _physical(natural, as_rod(rod), resample, scene, radius_over_dl)
    else:
        result = _discrete(natural, dl_over_lgb, rod, model, radius_over_dl, resample, scene)
    if check and not result.ok:
        raise SolveError(result.message)
    return result


def _discrete(natural: ShapeSource, dl_over_lgb: float | None, rod: RodLike | None, model: str,
              radius_over_dl: float | None, resample: int | None,
              scene: SceneLike | None) -> ForwardResult:
    """The paper's discrete rod (and the DER model): node 0 and the first edge clamped."""
    shape = load_shape(natural, resample)
    ratio = resolve_dl_over_lgb(dl_over_lgb, rod, shape.dl, shape.length)
    if model == "static" and radius_over_dl is not None:
        raise InputError("radius_over_dl applies to the DER model only (model='der')")
    radius = (_radius_over_dl(None if rod is None else as_rod(rod), radius_over_dl, shape.dl)
              if model == "der" else 0.0)
    eq = solve_discrete(shape, ratio, model, radius,
                resolve_scene(scene, None if rod is None else as_rod(rod), shape))
    return ForwardResult(shape.to_frame(eq.xy), shape, eq, ratio, model)


def _physical(natural: ShapeSource, rod: Rod, resample: int | None, scene: SceneLike | None,
              radius_over_dl: float | None) -> ForwardResult:
    """The continuous rod through the shape's points (:mod:`rodbench.model.physical`)."""
    if radius_over_dl is not None:
        raise InputError("radius_over_dl applies to the DER model only (model='der')")
    shape, curve = physical_shape(natural, resample)
    ratio = resolve_dl_over_lgb(None, rod, shape.dl, shape.length)
    made = PhysicalRod(curve, shape.origin, rod.gravito_bending_length,
                       resolve_scene(scene, rod, shape), shape.dl, curve.s)
    solved = solve_physical(made)
    return ForwardResult(solved.xy, shape, solved.equilibria[-1], ratio, "static", solved)
