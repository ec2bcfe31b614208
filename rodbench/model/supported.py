"""Static equilibrium of a rod held at both ends: clamped-clamped and clamped-pinned scenes.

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
step falls below :data:`FOLD_STEP`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.model import _scene_kernels as kernels
from rodbench.model._inextensible_kernels import ldlt_factor, ldlt_solve
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.scene import Scene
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


@dataclass
class _State:
    """A point of the path: edge angles, the far end's reaction, the path parameter."""

    theta: np.ndarray
    reaction: np.ndarray
    t: float


class _Bordered:
    """The bordered Newton system of one supported rod (module docstring)."""

    def __init__(self, natural: np.ndarray, theta0: float, scene: Scene, dl_over_lgb: float):
        n_nodes = natural.size + 2
        loads = scene.loads(n_nodes, dl_over_lgb)
        self.b, self.v, self.h = loads.stiffness, loads.vertical, loads.horizontal
        self.kappabar = 2.0 * np.tan(0.5 * natural)
        self.start = theta0 + np.concatenate(([0.0], np.cumsum(natural)))
        self.clamped = scene.support == "clamped-clamped"
        self.free = natural.size - (1 if self.clamped else 0)  # unknown edge angles
        length = n_nodes - 1.0
        far = scene.far_end
        self.p0 = np.array([np.cos(self.start).sum(), np.sin(self.start).sum()])
        self.p1 = length * np.array(far[:2])
        self.alpha0 = self.start[-1]
        self.alpha1 = far[2] if self.clamped else self.alpha0
        self.scale = 1.0 + kernels.load_scale(self.v, self.h)

    def support(self, t: float) -> tuple[np.ndarray, float, float]:
        """The far end's point, its last edge's angle and the load fraction at ``t``."""
        move = min(t, 1.0)
        return (self.p0 + move * (self.p1 - self.p0),
                self.alpha0 + move * (self.alpha1 - self.alpha0), max(t - 1.0, 0.0))

    def parts(self, state: _State):
        """Residuals, the free block of ``H_L`` and ``A`` at ``state``."""
        theta, r = state.theta.copy(), state.reaction
        point, alpha, lam = self.support(state.t)
        if self.clamped:
            theta[-1] = alpha
        m = theta.size - 1
        sin_t, cos_t = np.sin(theta), np.cos(theta)
        grad, diag, off = np.empty(m), np.empty(m), np.empty(max(m - 1, 0))
        tau_max = kernels.gradient_hessian(sin_t, cos_t, self.kappabar, self.b, self.v, self.h,
                                           lam, grad, diag, off)
        grad += r[0] * sin_t[1:] - r[1] * cos_t[1:]
        diag += r[0] * cos_t[1:] + r[1] * sin_t[1:]
        n = self.free
        a = np.vstack([-sin_t[1:n + 1], cos_t[1:n + 1]])
        miss = np.array([cos_t.sum(), sin_t.sum()]) - point
        scale = self.scale + tau_max + abs(r[0]) + abs(r[1])
        return (grad[:n], miss, diag[:n].copy(), off[:n - 1].copy(), a, scale, theta)

    @staticmethod
    def solve(diag: np.ndarray, off: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        piv = np.empty(diag.size)
        out = np.empty(diag.size)
        ldlt_factor(diag, off, 0.0, piv)
        ldlt_solve(off, piv, np.ascontiguousarray(rhs), out)
        return out

    def inertia(self, diag: np.ndarray, off: np.ndarray, a: np.ndarray) -> tuple[int, float]:
        """Negative eigenvalues of the bordered matrix and the smallest relative |pivot|."""
        piv = np.empty(diag.size)
        if ldlt_factor(diag, off, 0.0, piv) == 0.0 or not np.all(np.isfinite(piv)):
            return -1, 0.0
        schur = a @ np.column_stack([self.solve(diag, off, a[0]), self.solve(diag, off, a[1])])
        eig = np.linalg.eigvalsh(0.5 * (schur + schur.T))
        smallest = float(np.abs(piv).min() / max(np.abs(diag).max(), 1e-300))
        return int((piv < 0.0).sum() + (eig > 0.0).sum()), smallest

    def newton(self, state: _State) -> tuple[bool, int, float]:
        """Bordered Newton at ``state.t`` from ``state`` (in place); ``(converged, iterations,
        residual)``."""
        residual = math.inf
        for it in range(MAX_ITER + 1):
            grad, miss, diag, off, a, scale, _ = self.parts(state)
            residual = max(np.abs(grad).max() / scale, np.abs(miss).max() / len(state.theta))
            if residual <= TOL:
                return True, it, residual
            if it == MAX_ITER:
                break
            piv = np.empty(diag.size)
            if ldlt_factor(diag, off, 0.0, piv) == 0.0:
                return False, it, residual
            # [[H, A^T], [A, 0]] [d; u] = [-g; -miss], u = -dR: Schur complement on u
            h_g = self.solve(diag, off, grad)
            h_a = np.column_stack([self.solve(diag, off, a[0]), self.solve(diag, off, a[1])])
            schur = a @ h_a
            try:
                u = np.linalg.solve(schur, miss - a @ h_g)
            except np.linalg.LinAlgError:
                return False, it, residual
            step = -h_g - h_a @ u
            shrink = min(1.0, MAX_NEWTON_STEP / max(np.abs(step).max(), 1e-300))
            state.theta[1:self.free + 1] += shrink * step
            state.reaction -= shrink * u
        return False, MAX_ITER, residual

    def stable(self, state: _State) -> tuple[bool, float]:
        """Whether ``state`` is a strict minimum on the rods that meet the support."""
        _, _, diag, off, a, _, _ = self.parts(state)
        negative, pivot = self.inertia(diag, off, a)
        return negative == 2, pivot


def _follow(system: _Bordered, state: _State) -> tuple[_State, int, int, float]:
    """The continuation of the module docstring from ``state`` at ``t = 0`` to ``t = 2``:
    ``(last state, iterations, steps, fold parameter or NaN)``."""
    previous = None
    dt = MAX_PATH_STEP
    iterations = steps = 0
    while state.t < 2.0 and steps < 100000:
        steps += 1
        target = min(2.0, state.t + dt)
        trial = _State(state.theta.copy(), state.reaction.copy(), target)
        if previous is not None:  # secant predictor
            ratio = (target - state.t) / (state.t - previous.t)
            trial.theta += ratio * (state.theta - previous.theta)
            trial.reaction += ratio * (state.reaction - previous.reaction)
        predicted = trial.theta.copy()
        ok, its, _ = system.newton(trial)
        iterations += its
        if ok and np.abs(trial.theta - predicted).max() <= MAX_CORRECTION:
            if system.stable(trial)[0]:
                previous, state = state, trial
                dt = min(1.5 * dt, MAX_PATH_STEP)
                continue
        dt *= 0.5
        if dt < FOLD_STEP:
            return state, iterations, steps, state.t
    return state, iterations, steps, math.nan


def solve_supported(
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
        to its support or the loads rising, ``fold_load`` the load fraction). ``info`` holds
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
        raise InputError("solve_supported needs a clamped-clamped or clamped-pinned scene")
    system = _Bordered(natural, theta0, scene, dl_over_lgb)
    if system.clamped:
        last = np.array([math.cos(system.alpha1), math.sin(system.alpha1)])
        if np.hypot(*(system.p1 - last)) > natural.size + 1e-12:
            raise InputError("a clamped far end at that point and angle lies further from "
                             "the clamp than the rod's length")
    state, iterations, steps, fold = _follow(system, _State(system.start.copy(), np.zeros(2),
                                                            0.0))
    _, _, _, _, _, _, theta = system.parts(state)
    stable, pivot = system.stable(state)
    reached = math.isnan(fold)
    turning = np.diff(theta)
    xy = np.vstack([[0.0, 0.0], np.cumsum(np.column_stack([np.cos(theta), np.sin(theta)]), 0)])
    info = {"reaction": state.reaction.tolist(), "continuation_steps": steps,
            "smallest_pivot": pivot,
            "fold_stage": None if reached else ("support" if fold < 1.0 else "loads")}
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
    system = _Bordered(np.asarray(natural_turning, dtype=float), float(theta[0]), scene,
                       dl_over_lgb)
    return system.stable(_State(np.array(theta, dtype=float), np.asarray(reaction, float), 2.0))
