"""Static equilibrium of a rod in a :class:`~rodbench.model.scene.Scene`.

The default scene goes to :func:`rodbench.model.inextensible.solve_static` unchanged (same
numbers, same speed). Other clamped-free scenes are solved by the same kernels
(:func:`rodbench.model._inextensible_kernels.solve_rod`, with the scene's stiffness and loads as
arrays): Newton on the edge angles with the tridiagonal Hessian of docs/physics.md, section 10
(O(N) a step), on the branch that every load reaches when all of them are raised together from
zero: a full-load Newton where the branch certificate proves that branch unique, else the
predictor-corrector continuation; folds are flagged and stability is the sign of every LDL^T
pivot, as for the default scene (section 7). Rods held at both ends go to
:mod:`rodbench.model.held`.
"""

from __future__ import annotations

import math

import numpy as np

from rodbench.errors import InputError
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.bifurcation import Loads, resolve_fold
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.held import solve_held
from rodbench.model.inextensible import MAX_ITER, STABLE_TOL, TOL, solve_static
from rodbench.model.scene import Scene, SceneLoads, scene_loads
from rodbench.validation import check_real, check_scalar, check_turning


def check_scene(scene: Scene | None, held: bool = False) -> Scene:
    """The scene itself, or the default one for None; a clamped-free scene only, unless
    ``held`` allows a rod held at both ends too."""
    if scene is None:
        return Scene()
    if not isinstance(scene, Scene):
        raise InputError(f"scene must be a rodbench.Scene, got {type(scene).__name__}")
    if scene.support != "clamped-free" and not held:
        raise InputError(f"this handles clamped-free scenes; a {scene.support} scene is not "
                         "supported yet")
    return scene


def solve_scene_loads(
    natural: np.ndarray, theta0: float, loads: SceneLoads, *, tol: float = TOL,
    max_iter: int = MAX_ITER, certify: bool = True, scene: Scene | None = None,
) -> Equilibrium:
    """:func:`solve_scene` on loads already resolved (:meth:`Scene.loads`), unchecked;
    ``certify=False`` skips the branch certificate and always follows the loads by
    continuation (the reference the certificate is tested against). With the ``scene`` the
    loads come from, a scene whose stiffness is uniform, or whose loads have no horizontal part
    (no sideways point force, no magnetic force across), runs the kernels' variant without the
    stiffness factors or the horizontal terms (the arrays are all ones, all zeros; the default
    scene's variant where both are absent)."""
    turning = np.empty(natural.size)
    xy = np.empty((natural.size + 2, 2))
    stats = np.empty(kernels.N_STATS)
    b, h = loads.stiffness, loads.horizontal
    if scene is not None:
        b, h = loads.kernel_stiffness, loads.kernel_horizontal
    kernels.solve_rod(natural, theta0, b, loads.vertical, h, 1.0, tol, max_iter, STABLE_TOL,
                      certify, turning, xy, stats)
    values = stats.tolist()
    converged = values[kernels.CONVERGED] != 0.0
    fold_load = values[kernels.FOLD_LOAD]
    fold = not math.isnan(fold_load)
    info = {"continuation_steps": int(values[kernels.CONTINUATION_STEPS]),
            "smallest_pivot": values[kernels.SMALLEST_PIVOT],
            "branch_certificate": values[kernels.CERTIFICATE]}
    eq = Equilibrium(turning, xy, converged, converged and values[kernels.STABLE] != 0.0,
                     int(values[kernels.ITERATIONS]), values[kernels.RESIDUAL], theta0, fold,
                     fold_load if fold else None, info)
    if not fold:
        return eq
    rod = Loads(2.0 * np.tan(0.5 * natural), loads.stiffness, loads.vertical, loads.horizontal)
    return resolve_fold(eq, natural, rod, tol, max_iter, STABLE_TOL)


def solve_scene(
    natural_turning: np.ndarray,
    dl_over_lgb: float,
    theta0: float = 0.0,
    scene: Scene | None = None,
    *,
    tol: float = TOL,
    max_iter: int = MAX_ITER,
) -> Equilibrium:
    """Static equilibrium of an inextensible clamped-free rod in a scene.

    Minimises ``sum 1/2 b_i (kappa_i - kappabar_i)^2 + sum_j (V_j sin(theta_j) -
    H_j cos(theta_j))`` over the edge angles (docs/physics.md, section 10): stiffness ``b_i``
    per interior node, ``V_j`` and ``H_j`` the downward and horizontal loads beyond edge j.

    Parameters
    ----------
    natural_turning : array_like, shape (N-2,)
        Natural turning angles, each in ``(-pi, pi)``.
    dl_over_lgb : float
        Edge length over the gravito-bending length of the reference rod (the one the
        scene's stiffness and weight are relative to).
    theta0 : float
        Clamp angle.
    scene : Scene, optional
        The scene; the default (None or ``Scene()``) is :func:`~rodbench.solve_static`'s. A
        rod held at both ends (``clamped-clamped``, ``clamped-pinned``) goes to
        :func:`rodbench.model.held.solve_held` (``tol`` and ``max_iter`` are its
        own there).
    tol, max_iter
        As for :func:`~rodbench.solve_static`.

    Returns
    -------
    Equilibrium
        The stable equilibrium the loads reach when raised together from zero, with
        ``fold``/``fold_load`` where that branch ends first; ``converged`` and ``stable``
        only when the gradient test and every LDL^T pivot pass. ``info`` holds
        ``continuation_steps`` (0 where the certified full-load Newton sufficed),
        ``smallest_pivot`` and ``branch_certificate`` (positive where it holds); where
        the branch's end is a symmetric bifurcation, not a fold, the rod buckles onto the
        stable branch and ``buckling_load`` says where (docs/physics.md, section 7.1).

    Examples
    --------
    A tip mass of half the rod's own mass pulls the tip of a straight cantilever lower:

    >>> import numpy as np
    >>> from rodbench import Scene, solve_static
    >>> straight = np.zeros(29)
    >>> alone = solve_static(straight, 0.05)
    >>> loaded = solve_scene(straight, 0.05, scene=Scene(point_masses=[(-1, 0.5)]))
    >>> loaded.ok, bool(loaded.xy[-1, 1] < alone.xy[-1, 1])
    (True, True)
    """
    if scene is None or check_scene(scene, held=True).is_default:
        return solve_static(natural_turning, dl_over_lgb, theta0, tol=tol, max_iter=max_iter)
    if scene.support != "clamped-free":
        return solve_held(natural_turning, dl_over_lgb, theta0, scene)
    natural = check_turning(natural_turning, 1)
    theta0 = check_scalar("theta0", theta0, False)
    check_real("dl_over_lgb", dl_over_lgb, "positive")
    loads = scene_loads(scene, natural.size + 2, float(dl_over_lgb))
    return solve_scene_loads(natural, theta0, loads, tol=tol, max_iter=max_iter, scene=scene)
