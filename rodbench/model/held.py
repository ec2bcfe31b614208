"""Static equilibrium of a rod held at both ends: clamped-clamped and clamped-pinned scenes.

"Held" means held at both ends throughout rodbench: a scene whose
:attr:`~rodbench.model.scene.Scene.support` is ``clamped-clamped`` or ``clamped-pinned``. This
module solves such a rod forward (natural shape in, equilibrium out);
:mod:`rodbench.inverse.held` designs one (target in, natural shape out).

Node 0 and the first edge are clamped as always. The far end's node ``N-1`` is held at a point
``P`` (pinned), and for a clamped far end its last edge too, at the angle ``alpha`` (the whole
edge clamped, as at node 0: docs/physics.md, section 1). The support's reaction ``R`` at the
far end is the Lagrange multiplier of the constraint ``X_{N-1}(theta) = P``, so equilibrium is

    grad E(theta) - A^T R = 0,    X_{N-1}(theta) = P,    A = dX_{N-1}/dtheta = (-sin, cos),

with ``E`` the scene's energy (docs/physics.md, section 10). The Hessian of the Lagrangian
``H_L = H_E + diag(R_x cos(theta_j) + R_y sin(theta_j))`` is tridiagonal and ``A`` has two
rows, so each Newton step of the bordered system ``[[H_L, A^T], [A, 0]]`` is a Schur-complement
solve: three tridiagonal solves and a 2x2 one, O(N). The equilibrium is stable (a strict
minimum of the energy on the rods that meet the support) exactly when the bordered matrix has
exactly two negative eigenvalues; by Haynsworth's inertia formula that count is
``neg(H_L) + pos(A H_L^-1 A^T)``, the first from the LDL^T pivots.

The path (docs/physics.md, section 10): unloaded, the far end is taken from where the natural
shape puts it to its support along a straight line (and, clamped, its angle turned linearly),
then every load rises from zero together; a step-controlled continuation with a secant
predictor follows that path, accepting only stable equilibria, and flags a fold where the
step falls below :data:`FOLD_STEP`. The loop runs in the Numba kernels of
:mod:`rodbench.model._held_kernels`; this module checks the input and builds their data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.model import _held_kernels as kernels
from rodbench.model._inextensible_kernels import load_scale
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.scene import Scene, scene_loads
from rodbench.validation import check_real, check_turning

TOL = 1e-10
"""Convergence tolerance of the bordered Newton: gradient relative to the largest moment, and
the far end's miss in units of dl."""
MAX_ITER = 30
"""Newton iterations per continuation step."""
MAX_NEWTON_STEP = 0.2
"""Largest edge-angle change, radians, of one Newton step (a longer step is scaled down)."""
MAX_PATH_STEP = 0.1
"""Largest continuation step in the path parameter (0 to 1: the far end brought to its
support; 1 to 2: the loads raised)."""
MAX_CORRECTION = 0.1
"""Largest edge-angle change, radians, the corrector may make to the prediction."""
FOLD_STEP = 1e-6
"""Path step below which the continuation calls the end of the stable path a fold."""


@dataclass(frozen=True)
class _System:
    """One held rod's data for the kernels of :mod:`rodbench.model._held_kernels`."""

    kappabar: np.ndarray
    b: np.ndarray
    v: np.ndarray
    h: np.ndarray
    path: np.ndarray
    clamped: bool
    free: int
    scale: float
    start: np.ndarray

    def far_angle(self, t: float) -> float:
        """The far clamp's angle at path parameter ``t``."""
        return float(self.path[4] + min(t, 1.0) * (self.path[5] - self.path[4]))


def far_end_path(natural: np.ndarray, theta0: float, scene: Scene) -> np.ndarray:
    """The far end's way to its support: ``(x_0, y_0, x_1, y_1, alpha_0, alpha_1)``.

    ``(x_0, y_0)`` is where the natural shape (clamped at node 0 at ``theta0``) puts the far
    node and ``alpha_0`` its last edge's angle; ``(x_1, y_1) = (N - 1) P`` the support's point
    in units of ``dl`` and ``alpha_1`` its angle (a pinned end keeps ``alpha_0``).
    """
    start = theta0 + np.concatenate(([0.0], np.cumsum(natural)))
    clamped = scene.support == "clamped-clamped"
    far = scene.far_end
    p1 = (natural.size + 1.0) * np.array(far[:2])
    return np.array([np.cos(start).sum(), np.sin(start).sum(), p1[0], p1[1], start[-1],
                     far[2] if clamped else start[-1]])


def check_reach(path: np.ndarray, natural: np.ndarray, clamped: bool) -> None:
    """Raise :class:`InputError` where a clamped far end's last edge puts its inner node
    further from the clamp than the rest of the rod reaches (``N - 2`` edges)."""
    if clamped:
        last = np.array([math.cos(path[5]), math.sin(path[5])])
        if np.hypot(*(path[2:4] - last)) > natural.size + 1e-12:
            raise InputError("a clamped far end at that point and angle lies further from "
                             "the clamp than the rod's length")


def _system(natural: np.ndarray, theta0: float, scene: Scene, dl_over_lgb: float) -> _System:
    """The kernels' data: the natural curvatures, the scene's stiffness and loads, and the
    path from where the natural shape puts the far end to its support."""
    n_nodes = natural.size + 2
    loads = scene_loads(scene, n_nodes, float(dl_over_lgb))
    start = theta0 + np.concatenate(([0.0], np.cumsum(natural)))
    clamped = scene.support == "clamped-clamped"
    path = far_end_path(natural, theta0, scene)
    return _System(2.0 * np.tan(0.5 * natural), np.ascontiguousarray(loads.stiffness, float),
                   np.ascontiguousarray(loads.vertical, float),
                   np.ascontiguousarray(loads.horizontal, float), path, clamped,
                   natural.size - (1 if clamped else 0),
                   1.0 + load_scale(loads.vertical, loads.horizontal), start)


def solve_held(
    natural_turning: np.ndarray, dl_over_lgb: float, theta0: float, scene: Scene
) -> Equilibrium:
    """Static equilibrium of a rod clamped at node 0 and clamped or pinned at its far end.

    Parameters
    ----------
    natural_turning : array_like, shape (N-2,)
        Natural turning angles.
    dl_over_lgb : float
        Edge length over the gravito-bending length of the reference rod.
    theta0 : float
        Clamp angle at node 0.
    scene : Scene
        A ``clamped-clamped`` or ``clamped-pinned`` scene; its ``far_end`` is in units of the
        rod length, relative to node 0 (its angle absolute).

    Returns
    -------
    Equilibrium
        The stable equilibrium the path of the module docstring reaches; ``fold`` where it
        ends before (``info["fold_stage"]`` says whether the far end was still being brought
        to its support or the loads rising, ``fold_load`` the load fraction,
        ``info["support_fraction"]`` how much of the far end's way to its support was
        followed). ``info`` holds
        the far end's ``reaction`` (units ``EI / dl^2``), ``continuation_steps`` and
        ``smallest_pivot``. ``converged`` and ``stable`` only where the full path was
        followed to a stable equilibrium.

    Raises
    ------
    InputError
        For a clamped-free scene, or a far end the rod cannot reach.
    """
    natural = check_turning(natural_turning, 1)
    check_real("dl_over_lgb", dl_over_lgb, "positive")
    theta0 = check_real("theta0", theta0)
    if not isinstance(scene, Scene) or scene.support == "clamped-free":
        raise InputError("solve_held needs a clamped-clamped or clamped-pinned scene")
    system = _system(natural, theta0, scene, dl_over_lgb)
    check_reach(system.path, natural, system.clamped)
    theta, reaction = system.start.copy(), np.zeros(2)
    stats = np.empty(kernels.N_STATS)
    t = kernels.follow(theta, reaction, system.kappabar, system.b, system.v, system.h,
                       system.path, system.clamped, system.free, system.scale, TOL, MAX_ITER,
                       MAX_NEWTON_STEP, MAX_PATH_STEP, MAX_CORRECTION, FOLD_STEP, stats)
    if system.clamped:
        theta[-1] = system.far_angle(t)
    reached = bool(stats[kernels.OK])
    stable = bool(stats[kernels.NEGATIVE] == 2)
    fold = float(stats[kernels.FOLD])
    turning = np.diff(theta)
    xy = np.vstack([[0.0, 0.0], np.cumsum(np.column_stack([np.cos(theta), np.sin(theta)]), 0)])
    info = {"reaction": reaction.tolist(), "continuation_steps": int(stats[kernels.STEPS]),
            "smallest_pivot": float(stats[kernels.SMALLEST_PIVOT]),
            "fold_stage": None if reached else ("support" if fold < 1.0 else "loads"),
            "support_fraction": 1.0 if reached else min(fold, 1.0)}
    iterations = int(stats[kernels.ITERATIONS])
    return Equilibrium(turning, xy, reached, reached and stable, iterations, math.nan, theta0,
                       not reached, None if reached else max(fold - 1.0, 0.0), info)


def held_stability(
    theta: np.ndarray, natural_turning: np.ndarray, reaction: np.ndarray, dl_over_lgb: float,
    scene: Scene,
) -> tuple[bool, float]:
    """Whether edge angles ``theta`` with the far end's ``reaction`` are a stable equilibrium
    of ``natural_turning`` at full load: the bordered matrix has exactly two negative
    eigenvalues (module docstring), and the smallest relative LDL^T pivot of ``H_L``.

    The caller states that ``theta`` meets the support (``theta[-1]`` is the far clamp's angle
    where it is clamped); the equilibrium itself is not checked here.
    """
    natural = np.asarray(natural_turning, dtype=float)
    system = _system(natural, float(theta[0]), scene, dl_over_lgb)
    work = np.zeros((kernels.N_WORK, natural.size + 2))
    negative, pivot = kernels.stable(np.array(theta, dtype=float), np.asarray(reaction, float),
                                     2.0, system.kappabar, system.b, system.v, system.h,
                                     system.path, system.clamped, system.free, system.scale,
                                     work)
    return negative == 2, float(pivot)
