"""A fold or a symmetric bifurcation: what ends the stable loading branch, and the way on.

Where the continuation of docs/physics.md, sections 7 and 10, stops short of full load, the
smallest pivot of the LDL^T certificate has reached zero at a singular point ``lam_s``, with
a null vector ``phi`` of the Hessian. Differentiating the equilibrium ``g(theta, lam) = 0``
along the branch gives ``H dtheta/dlam = -f``, ``f = dg/dlam = V cos(theta) + H sin(theta)``
(the load's derivative of the energy gradient), so ``phi . f`` decides:

- ``phi . f != 0``: a *limit point* (a fold). The branch turns back and no equilibrium near it
  carries more load: the rod snaps.
- ``phi . f = 0``: a *symmetric (pitchfork) bifurcation*, as when a straight rod is pushed
  along its length or stands upright under its own weight. The straight branch goes on,
  unstable, and two mirror-image stable branches leave it along ``+phi`` and ``-phi``: the rod
  buckles, and nothing snaps.

:func:`classify_singular_point` tells the two apart at the last stable equilibrium before the
singular point; :func:`buckle_through` takes the stable branch of a pitchfork, the one along
``+phi`` with ``phi`` signed by :func:`signed_null_vector`, and follows it to full load
(:func:`follow_branch`). Everything runs on the one kernel family
(:mod:`rodbench.model._inextensible_kernels`), with the scene's stiffness and loads (unit
stiffness, no horizontal load and ``V_j = gamma W_j`` in the default scene).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh_tridiagonal

from rodbench.model import _inextensible_kernels as kernels
from rodbench.model._inextensible_kernels import edge_trig
from rodbench.model.equilibrium import Equilibrium

SYMMETRY_TOL = 1e-8
"""Largest ``|phi . f|`` over the largest load beyond an edge (``phi`` of unit length) at which
a singular point is a symmetric bifurcation: a straight rod's round-off (``cos(pi / 2)`` is
6e-17) lies far below it, a fold's value is of the order of the loads."""
BEFORE = 1e-4
"""Relative distance below the reported singular load at which its equilibrium is read."""
KICK = 1e-2
"""Largest edge-angle change, radians, of the first step off the unstable branch along
``phi``."""
PAST = 1e-3
"""Load fraction past the singular point at which the buckled branch is first solved."""
MAX_LOAD_STEP = kernels.CAREFUL_LOAD_STEP
"""Largest load step of :func:`follow_branch`, as the scene continuation's."""
MAX_PREDICTOR = kernels.CAREFUL_PREDICTOR
"""Largest edge-angle change of one tangent predictor, as the scene continuation's."""
MAX_CORRECTION = kernels.CAREFUL_CORRECTION
"""Largest corrector change to the prediction, as the scene continuation's."""
FOLD_STEP = kernels.FOLD_STEP
"""Load step below which :func:`follow_branch` calls the end of its branch a fold."""


@dataclass(frozen=True)
class Loads:
    """A clamped-free rod in the scene kernels' terms (docs/physics.md, section 10).

    Attributes
    ----------
    kappabar : ndarray, shape (N-2,)
        Natural curvatures ``2 tan(phi_i / 2)``.
    b : ndarray, shape (N-2,)
        Bending stiffness of each interior node.
    v, h : ndarray, shape (N-1,)
        Downward and horizontal loads beyond each edge, units ``EI / dl``.
    """

    kappabar: np.ndarray
    b: np.ndarray
    v: np.ndarray
    h: np.ndarray

    def scaled(self, lam: float) -> Loads:
        """The same rod with every load times ``lam``."""
        return Loads(self.kappabar, self.b, lam * self.v, lam * self.h)


@dataclass(frozen=True)
class SingularPoint:
    """The end of a stable branch, read at its last stable equilibrium.

    Attributes
    ----------
    load : float
        Load fraction of the equilibrium read (just below the singular point).
    theta : ndarray, shape (N-1,)
        Its edge angles.
    null_vector : ndarray, shape (N-2,)
        ``phi``, the Hessian's eigenvector of least eigenvalue over the free edge angles, of
        unit length, signed by :func:`signed_null_vector`.
    asymmetry : float
        ``|phi . f|`` over the largest load beyond an edge (module docstring).
    """

    load: float
    theta: np.ndarray
    null_vector: np.ndarray
    asymmetry: float

    @property
    def symmetric(self) -> bool:
        """A symmetric bifurcation (``phi . f = 0`` to :data:`SYMMETRY_TOL`), not a fold."""
        return self.asymmetry <= SYMMETRY_TOL


def work_for(theta: np.ndarray) -> np.ndarray:
    """The kernels' work array for edge angles ``theta``, their trig filled in."""
    work = np.zeros((kernels.N_WORK, theta.size))
    edge_trig(theta, work[6], work[7])
    return work


def tangent(rod: Loads, work: np.ndarray, out: np.ndarray) -> float:
    """The branch tangent ``dtheta / dlam`` into ``out`` from the factorisation a Newton solve
    left in ``work`` (:func:`rodbench.model._inextensible_kernels.tangent`); its largest
    entry."""
    m = out.size
    _, _, off, piv, _ = kernels.work_views(work, m)
    return kernels.tangent(work[6], work[7], rod.v, rod.h, 1.0, off, piv, np.empty((2, m)), out)


def load_derivative(theta: np.ndarray, rod: Loads) -> np.ndarray:
    """``f = V_j cos(theta_j) + H_j sin(theta_j)`` over the free edges: the derivative of the
    energy gradient by the load fraction (docs/physics.md, section 10)."""
    return rod.v[1:] * np.cos(theta[1:]) + rod.h[1:] * np.sin(theta[1:])


def signed_null_vector(phi: np.ndarray, f: np.ndarray, scale: float) -> np.ndarray:
    """``phi`` signed deterministically: along the branch's own turn where ``phi . f`` is
    above round-off of the loads (``1e-12 scale``, ``scale`` the largest load beyond an edge;
    the tangent ``-H^-1 f`` points along ``-sign(phi . f) phi``), else so that the free end
    turns anticlockwise (``sum phi > 0``; the mirror branch is as good)."""
    along = float(phi @ f)
    if abs(along) > 1e-12 * scale:
        return -math.copysign(1.0, along) * phi
    return math.copysign(1.0, float(phi.sum())) * phi


def classify_singular_point(theta: np.ndarray, lam: float, rod: Loads) -> SingularPoint:
    """The singular point just beyond the stable equilibrium ``theta`` at load ``lam``: its
    null vector and whether it is a fold or a symmetric bifurcation (module docstring)."""
    m = theta.size - 1
    work = work_for(theta)
    grad, diag, off = np.empty(m), np.empty(m), np.empty(max(m - 1, 0))
    kernels.gradient_hessian(work[6], work[7], rod.kappabar, rod.b, rod.v, rod.h, lam, grad,
                             diag, off)
    if m == 1:
        phi = np.ones(1)
    else:
        phi = eigh_tridiagonal(diag, off, select="i", select_range=(0, 0))[1][:, 0]
    f = load_derivative(theta, rod)
    scale = max(float(kernels.load_scale(rod.v, rod.h)), 1e-300)
    return SingularPoint(lam, theta.copy(), signed_null_vector(phi, f, scale),
                         abs(float(phi @ f)) / scale)


def follow_branch(theta: np.ndarray, lam: float, rod: Loads, tol: float, max_iter: int,
                  stable_tol: float) -> tuple[float, float | None, int, int]:
    """Follow the stable equilibrium ``theta`` (in place) from load fraction ``lam`` to full
    load, as the scene continuation does from zero (tangent predictor, strict Newton
    corrector within :data:`MAX_CORRECTION` of the prediction, the step halved on failure).

    Returns ``(load reached, fold load or None, iterations, steps)``: where the step falls
    below :data:`FOLD_STEP` (or 10000 steps do not reach full load) the branch ends in a fold
    there and ``theta`` is its last stable equilibrium.
    """
    m = theta.size - 1
    work = work_for(theta)
    slope = np.empty(m)
    ok, iterations, _, pivot = kernels.newton(theta, rod.kappabar, rod.b, rod.v, rod.h,
                                                    lam, tol, max_iter, True, work)
    if not (ok and pivot > stable_tol):
        return lam, lam, iterations, 0
    smax = tangent(rod, work, slope)
    dlam, steps = MAX_LOAD_STEP, 0
    while lam < 1.0 and steps < 10000:
        steps += 1
        saved = theta.copy()
        step = min(dlam, 1.0 - lam, MAX_PREDICTOR / max(smax, 1e-300))
        theta[1:] = saved[1:] + step * slope
        predicted = theta.copy()
        target = 1.0 if lam + step >= 1.0 - 1e-12 else lam + step
        edge_trig(theta, work[6], work[7])
        ok, its, _, pivot = kernels.newton(theta, rod.kappabar, rod.b, rod.v, rod.h,
                                                 target, tol, max_iter, True, work)
        iterations += its
        if ok and pivot > stable_tol and np.abs(theta - predicted).max() <= MAX_CORRECTION:
            lam, dlam = target, min(1.5 * step, MAX_LOAD_STEP)
            smax = tangent(rod, work, slope)
            continue
        theta[:] = saved
        edge_trig(theta, work[6], work[7])
        dlam = 0.5 * step
        if dlam < FOLD_STEP:
            return lam, lam, iterations, steps
    return lam, None if lam >= 1.0 else lam, iterations, steps


@dataclass(frozen=True)
class Buckled:
    """The stable branch of a symmetric bifurcation followed on from it.

    Attributes
    ----------
    theta : ndarray, shape (N-1,)
        Edge angles where the branch ends: at full load, or at a fold of the buckled branch.
    buckling_load : float
        Load fraction of the bifurcation.
    fold_load : float or None
        Load fraction of a fold of the buckled branch; None where it reaches full load.
    iterations, steps : int
        Newton iterations and continuation steps on the way.
    """

    theta: np.ndarray
    buckling_load: float
    fold_load: float | None
    iterations: int
    steps: int


def buckle_through(natural_theta: np.ndarray, rod: Loads, fold_load: float, tol: float,
                   max_iter: int, stable_tol: float) -> Buckled | None:
    """Where the continuation from ``natural_theta`` (edge angles of the natural shape) stopped
    at ``fold_load``: None for a fold; for a symmetric bifurcation the buckled branch, taken
    along ``+phi`` and followed to full load.

    The branch's equilibrium is read :data:`BEFORE` below ``fold_load`` (the careful, short-step
    continuation of the loads scaled to that fraction: the adaptive one's contraction checks
    find nothing to measure on a straight rod that stays straight), classified by
    :func:`classify_singular_point`, kicked by :data:`KICK` along ``phi``, settled by a descent
    :data:`PAST` beyond the bifurcation and followed from there (:func:`follow_branch`).
    """
    lam_s = fold_load * (1.0 - BEFORE)
    if lam_s <= 0.0:
        return None
    theta = natural_theta.copy()
    below = rod.scaled(lam_s)
    ok = kernels.careful_continuation(theta, below.kappabar, below.b, below.v, below.h, 1.0, tol,
                                      max_iter, stable_tol, work_for(theta))[0]
    if not ok:
        return None
    point = classify_singular_point(theta, lam_s, rod)
    if not point.symmetric:
        return None
    phi = point.null_vector
    lam = min(1.0, fold_load + PAST)
    theta[1:] += KICK * phi / np.abs(phi).max()
    work = work_for(theta)
    ok, iterations, _, pivot = kernels.newton(theta, rod.kappabar, rod.b, rod.v, rod.h,
                                              lam, tol, 20 * max_iter, False, work)
    if not (ok and pivot > stable_tol and float((theta - point.theta)[1:] @ phi) > 0.0):
        return None
    _, folds, its, steps = follow_branch(theta, lam, rod, tol, max_iter, stable_tol)
    return Buckled(theta, fold_load, folds, iterations + its, steps)


def euler_tip_buckling_load(rod: Loads, natural_theta: np.ndarray) -> float | None:
    """The continuum's buckling load fraction where ``rod`` is Euler's clamped-free column: a
    uniform, straight, weightless rod pushed along its length by a tip force ``P`` buckles at
    ``P L^2 / EI = pi^2 / 4``, so at ``lam = pi^2 / (4 P L^2 / EI)``; None for any other rod.

    ``natural_theta`` are the natural shape's edge angles (``N - 1`` edges, ``L = N - 1`` in
    units of ``dl``, ``P`` in ``EI / dl^2``).
    """
    force = np.array([rod.h[0], -rod.v[0]])
    push = float(np.hypot(*force))
    along = np.array([math.cos(natural_theta[0]), math.sin(natural_theta[0])])
    uniform = (np.all(rod.b == 1.0) and np.all(rod.kappabar == 0.0)
               and np.all(rod.v == rod.v[0]) and np.all(rod.h == rod.h[0]))
    if not uniform or push == 0.0 or force @ along > -push * (1.0 - 1e-12):
        return None
    return math.pi**2 / (4.0 * push * natural_theta.size**2)


def resolve_fold(eq: Equilibrium, natural_turning: np.ndarray, rod: Loads, tol: float,
                 max_iter: int, stable_tol: float) -> Equilibrium:
    """``eq`` as it is unless it flags a fold that is a symmetric bifurcation; then the rod
    buckled onto the stable branch (:func:`buckle_through`) and settled at full load by a
    Newton solve: ``fold`` false (or the buckled branch's own fold), ``info["buckling_load"]``
    the bifurcation's load fraction (None elsewhere) and ``info["continuum_buckling_load"]``
    the continuum's where the rod is Euler's column (:func:`euler_tip_buckling_load`)."""
    eq.info.setdefault("buckling_load", None)
    if not eq.fold or eq.fold_load is None:
        return eq
    natural = eq.theta0 + np.concatenate(([0.0], np.cumsum(natural_turning)))
    buckled = buckle_through(natural, rod, eq.fold_load, tol, max_iter, stable_tol)
    if buckled is None:
        return eq
    theta = buckled.theta
    work = work_for(theta)
    converged, its, residual, pivot = kernels.newton(
        theta, rod.kappabar, rod.b, rod.v, rod.h, 1.0, tol, max_iter, False, work)
    xy = np.vstack([[0.0, 0.0], np.cumsum(np.column_stack([np.cos(theta), np.sin(theta)]), 0)])
    info = {**eq.info, "buckling_load": buckled.buckling_load,
            "continuum_buckling_load": euler_tip_buckling_load(rod, natural),
            "continuation_steps": eq.info.get("continuation_steps", 0) + buckled.steps,
            "smallest_pivot": float(pivot)}
    return Equilibrium(np.diff(theta), xy, bool(converged),
                       bool(converged and pivot > stable_tol),
                       eq.iterations + buckled.iterations + int(its), float(residual),
                       eq.theta0, buckled.fold_load is not None, buckled.fold_load, info)
