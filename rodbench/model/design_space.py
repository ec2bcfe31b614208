"""Design spaces: parametrisations of the natural shape that a workshop can make.

A design space maps a parameter vector ``p`` inside box bounds to the natural turning angles
of an N-node rod, with its exact Jacobian ``d dthbar / dp`` (docs/physics.md, section 12):

- ``turning``: every natural turning angle free (``p`` is the natural shape itself);
- ``arcs:K``: K circular arcs laid end to end, their lengths and curvatures free;
- ``spline:K``: the natural curvature a natural cubic spline through K values equally spaced
  along the rod;
- ``thickness``: a given natural shape (straight by default) and the radius of each edge free
  within ``[r_min, r_max]``: the parameters set the rod's scene (its stiffness and weight
  profiles), not its natural shape (:attr:`DesignSpace.designs_scene`);
- ``magnetisation`` (per edge) or ``magnetisation:K`` (K equal segments): a given natural
  shape in a magnetic scene and the magneto-elastic number of each edge or segment free
  within ``[-lam_max, lam_max]`` (docs/physics.md, section 14); it keeps the problem's scene
  (field, weight, profiles) and sets its magnetisation.

The spaces are the model's: a space reads of a problem only the target's turning angles, its
clamp angle, ``dl_over_lgb`` and its scene (:class:`PosedTarget`). The views a solver searches
a space through are :mod:`rodbench.benchmark.space`'s.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import replace
from functools import cached_property
from typing import Protocol, TypeVar

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import least_squares

from rodbench.defaults import MAGNETISATION_MAX, SPACE_CURVATURE_MAX, THICKNESS_RADIUS_RANGE
from rodbench.errors import InputError
from rodbench.model import _inextensible_kernels, magnetic
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import edge_angles
from rodbench.model.parameters import gravity_weight
from rodbench.model.profile import (
    edge_sections,
    scene_of_sections,
    section_jacobian,
    sections_of_ratios,
)
from rodbench.model.scene import Scene
from rodbench.model.sensitivity import residual_jacobian


class PosedTarget(Protocol):
    """What a design space reads of a problem (a
    :class:`~rodbench.benchmark.problem.Problem` is one): its target's turning angles, clamp
    angle, ``dl_over_lgb`` and scene."""

    @property
    def target_turning(self) -> np.ndarray: ...

    @property
    def theta0(self) -> float: ...

    @property
    def dl_over_lgb(self) -> float: ...

    @property
    def scene(self) -> Scene | None: ...


Posed = TypeVar("Posed", bound=PosedTarget)


MAX_TURNING = math.pi - 1e-3
"""Largest natural turning angle of the ``turning`` space (the forward model needs ``< pi``)."""
SPACE_KINDS = ("arcs", "spline", "turning", "thickness", "magnetisation")
"""Names of the design spaces, as ``--space`` spells them (``arcs:K``, ``spline:K``,
``thickness`` or ``thickness:R_MIN:R_MAX``, ``magnetisation`` or ``magnetisation:K``)."""
FIT_TOL = 1e-14
"""``ftol``, ``xtol`` and ``gtol`` of the least-squares fit of a space to turning angles."""
FIT_EVALS = 100
"""Evaluations of the map in one least-squares fit from one start: an exact fit converges in
a few; an inexact one is only a start for the forward fit."""
FIT_EXACT = 1e-24
"""Sum of squared turning-angle misfits (radians) at which a fit is exact: no further start."""


def _kappa(turning: np.ndarray) -> np.ndarray:
    """Discrete curvature ``kappa = 2 tan(dth / 2)`` (docs/physics.md, section 1)."""
    return 2.0 * np.tan(0.5 * np.asarray(turning, dtype=float))


def _turning(kappa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Turning angles ``2 atan(kappa / 2)`` and their derivative ``1 / (1 + kappa^2 / 4)``."""
    return 2.0 * np.arctan(0.5 * kappa), 1.0 / (1.0 + 0.25 * kappa**2)


class DesignSpace:
    """A parametrisation of the natural turning angles of an N-node rod.

    Attributes
    ----------
    name : str
        The space as ``--space`` spells it, e.g. ``"arcs:4"``.
    n_nodes : int
        Nodes N of the rod.
    lower, upper : ndarray, shape (d,)
        Box bounds of the parameters.
    labels : tuple of str
        One name per parameter, for the JSON of a design.
    """

    name: str
    n_nodes: int
    lower: np.ndarray
    upper: np.ndarray
    labels: tuple[str, ...]
    designs_scene: bool = False
    """The parameters set the rod's scene (:meth:`scene`), not its natural shape."""
    keeps_scene: bool = False
    """The space sets part of the problem's own scene (the magnetisation of its field)."""

    @property
    def dimension(self) -> int:
        """Number ``d`` of parameters."""
        return self.lower.size

    def turning(self, p: np.ndarray) -> np.ndarray:
        """Natural turning angles of parameters ``p``, shape (N-2,)."""
        raise NotImplementedError

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        """Exact ``d dthbar_i / d p_j``, shape (N-2, d)."""
        raise NotImplementedError

    def scene(self, p: np.ndarray) -> Scene | None:
        """The scene of parameters ``p``; None: the problem's own (the space shapes only the
        natural shape)."""
        return None

    def posed(self, problem: Posed, p: np.ndarray | None) -> Posed:
        """``problem`` (a dataclass) in the scene of parameters ``p`` (itself where the space
        sets no scene or ``p`` is None): what a design of the space is scored in."""
        return problem

    def fit_problem(self, problem: PosedTarget) -> np.ndarray:
        """:meth:`fit_target` of ``problem``'s target."""
        return self.fit_target(problem.target_turning, problem.theta0, problem.dl_over_lgb)

    def fit_target(self, turning: np.ndarray, theta0: float, dl_over_lgb: float) -> np.ndarray:
        """The space's projection of a target of turning angles ``turning`` (clamp angle
        ``theta0``, at ``dl_over_lgb``) without a forward solve: the fit (:meth:`fit`) of its
        own turning angles."""
        return self.fit(turning)

    def residual_jacobian(self, eq: Equilibrium, p: np.ndarray, dl_over_lgb: float,
                          scene: Scene | None = None) -> np.ndarray:
        """Exact Jacobian of the node residuals with respect to ``p`` at the equilibrium
        ``eq`` of ``p`` in ``scene`` (None: the default), shape (2N, d):
        ``(dr / d dthbar)(d dthbar / dp)`` (section 12)."""
        return residual_jacobian(eq, self.turning(p), dl_over_lgb, scene) @ self.jacobian(p)

    def clip(self, p: np.ndarray) -> np.ndarray:
        """``p`` clipped into the bounds."""
        return np.clip(np.asarray(p, dtype=float), self.lower, self.upper)

    def starts(self, turning: np.ndarray) -> list[np.ndarray]:
        """Starting parameters for :meth:`fit` of ``turning``."""
        return [0.5 * (self.lower + self.upper)]

    def fit(self, turning: np.ndarray) -> np.ndarray:
        """The parameters whose turning angles are nearest ``turning`` (least squares in the
        angles, bounded, from each of :meth:`starts`; no forward solve).

        The space's projection of a natural shape: the default start of the gradient solver
        is the fit of the closed-form design (docs/physics.md, sections 4 and 12).
        """
        turning = np.asarray(turning, dtype=float)
        best, best_cost = None, math.inf
        for start in self.starts(turning):
            result = least_squares(
                lambda p: self.turning(p) - turning, self._interior(start),
                jac=self.jacobian, bounds=(self.lower, self.upper), method="trf",
                ftol=FIT_TOL, xtol=FIT_TOL, gtol=FIT_TOL, max_nfev=FIT_EVALS,
            )
            if result.cost < best_cost:
                best, best_cost = result.x, result.cost
            if 2.0 * best_cost <= FIT_EXACT:
                break
        return self.clip(best)

    def _interior(self, p: np.ndarray) -> np.ndarray:
        """``p`` moved strictly inside the bounds (``least_squares`` needs a feasible start)."""
        span = self.upper - self.lower
        return np.clip(p, self.lower + 1e-9 * span, self.upper - 1e-9 * span)

    def describe(self, p: np.ndarray, length: float) -> dict[str, object]:
        """The parameters by name, for a design's JSON; ``length`` is the rod's, any unit."""
        return {"space": self.name, "parameters": dict(zip(self.labels, map(float, p),
                                                           strict=True))}


class TurningSpace(DesignSpace):
    """``turning``: the N - 2 natural turning angles themselves, in
    ``[-MAX_TURNING, MAX_TURNING]``; the Jacobian is the identity."""

    def __init__(self, n_nodes: int) -> None:
        self.name, self.n_nodes = "turning", n_nodes
        self.lower = np.full(n_nodes - 2, -MAX_TURNING)
        self.upper = np.full(n_nodes - 2, MAX_TURNING)
        self.labels = tuple(f"dthbar_{i}" for i in range(1, n_nodes - 1))

    def turning(self, p: np.ndarray) -> np.ndarray:
        return np.asarray(p, dtype=float).copy()

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        return np.eye(self.n_nodes - 2)

    def fit(self, turning: np.ndarray) -> np.ndarray:
        return self.clip(turning)


def _hat_integral(s: np.ndarray, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``H_i(s) = int_{-inf}^s phi_i`` and ``phi_i(s)`` of the hat functions of the nodes.

    ``phi_i(s) = max(0, 1 - |s - i|)`` (arc length ``s`` in units of ``dl``), so
    ``H_i = (u + 1)^2 / 2`` for ``-1 <= u = s - i <= 0`` and ``1 - (1 - u)^2 / 2`` for
    ``0 <= u <= 1``. Shapes: ``s`` (m,), ``nodes`` (n,), results (n, m).
    """
    u = np.clip(s[None, :] - nodes[:, None], -1.0, 1.0)
    integral = np.where(u <= 0.0, 0.5 * (u + 1.0) ** 2, 1.0 - 0.5 * (1.0 - u) ** 2)
    return integral, 1.0 - np.abs(u)


class ArcsSpace(DesignSpace):
    """``arcs:K``: K circular arcs end to end from the clamp (docs/physics.md, section 12).

    Parameters ``p = (f_1 .. f_{K-1}, c_1 .. c_K)``: arc j takes the fraction ``f_j`` in
    ``[0, 1]`` of the rod left after the arcs before it (the last arc the rest), so the arcs
    end at ``b_j = (N - 1) (1 - prod_{m <= j} (1 - f_m))`` (units of ``dl``) and always fill
    the rod; ``c_j = k_j L`` is arc j's curvature over the rod length, in
    ``[-SPACE_CURVATURE_MAX, SPACE_CURVATURE_MAX]``.

    The discrete curvature at interior node i is the natural curvature integrated against
    the node's hat function ``phi_i`` (width two edges), and the turning angle follows:

        kappabar_i = sum_j k_j dl (H_i(b_j) - H_i(b_{j-1})),   dthbar_i = 2 atan(kappabar_i / 2)

    Inside an arc that is ``k dl``, the paper's ``2 atan(k dl / 2)`` per node; an arc end
    inside edge ``[i, i + 1]`` shares the jump of curvature between nodes i and i + 1 in
    proportion to where it falls, so the turning angles are continuously differentiable in
    the arc ends (``d kappabar_i / d b_j = phi_i(b_j) (k_j - k_{j+1})``).
    """

    def __init__(self, n_arcs: int, n_nodes: int) -> None:
        self.name, self.n_nodes, self.n_arcs = f"arcs:{n_arcs}", n_nodes, n_arcs
        self.lower = np.concatenate([np.zeros(n_arcs - 1), np.full(n_arcs, -SPACE_CURVATURE_MAX)])
        self.upper = np.concatenate([np.ones(n_arcs - 1), np.full(n_arcs, SPACE_CURVATURE_MAX)])
        self.labels = (*(f"f_{j}" for j in range(1, n_arcs)),
                       *(f"c_{j}" for j in range(1, n_arcs + 1)))
        self._nodes = np.arange(1.0, n_nodes - 1.0)

    def ends(self, p: np.ndarray) -> np.ndarray:
        """Arc ends ``b_0 = 0 .. b_K = N - 1``, units of ``dl``, shape (K + 1,)."""
        f = np.asarray(p, dtype=float)[: self.n_arcs - 1]
        left = np.concatenate([[1.0], np.cumprod(1.0 - f), [0.0]])
        return (self.n_nodes - 1) * (1.0 - left)

    def _kappa(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``kappabar``, the arc ends, ``k dl`` per arc and the hat integrals at the ends."""
        ends = self.ends(p)
        k = np.asarray(p, dtype=float)[self.n_arcs - 1:] / (self.n_nodes - 1)
        integral, _ = _hat_integral(ends, self._nodes)
        return np.diff(integral, axis=1) @ k, ends, k, integral

    def turning(self, p: np.ndarray) -> np.ndarray:
        return _turning(self._kappa(p)[0])[0]

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        kappa, ends, k, integral = self._kappa(p)
        _, hat = _hat_integral(ends[1:-1], self._nodes)
        d_kappa_d_end = hat * (k[:-1] - k[1:])  # (N-2, K-1)
        d_end_d_f = self._end_jacobian(np.asarray(p, dtype=float)[: self.n_arcs - 1])
        d_kappa = np.hstack([d_kappa_d_end @ d_end_d_f,
                             np.diff(integral, axis=1) / (self.n_nodes - 1)])
        return _turning(kappa)[1][:, None] * d_kappa

    def _end_jacobian(self, f: np.ndarray) -> np.ndarray:
        """``d b_j / d f_m = (N - 1) prod_{l <= j, l != m} (1 - f_l)`` for ``m <= j``, else 0."""
        j, m, k = np.ogrid[: f.size, : f.size, : f.size]
        factors = np.where((k <= j) & (k != m), 1.0 - f[k], 1.0)
        return np.where(m[..., 0] <= j[..., 0], (self.n_nodes - 1) * factors.prod(axis=2), 0.0)

    def starts(self, turning: np.ndarray) -> list[np.ndarray]:
        """The best split of ``kappa`` into K constant pieces (:func:`_segments`), equal arcs,
        and that split with one cut moved by one or two nodes, each arc at its mean curvature
        (an arc end shares a node between two arcs, which the split cannot tell)."""
        kappa = _kappa(turning)
        best = _segments(kappa, self.n_arcs)
        cuts = [best, np.linspace(0, kappa.size, self.n_arcs + 1).round().astype(int)[1:-1]]
        for j in range(self.n_arcs - 1):
            for shift in (-2, -1, 1, 2):
                moved = best.copy()
                moved[j] += shift
                cuts.append(np.clip(moved, 0, kappa.size))
        return [self._from_cuts(kappa, np.sort(c)) for c in cuts]

    def _from_cuts(self, kappa: np.ndarray, cuts: np.ndarray) -> np.ndarray:
        """Parameters of arcs that end half an edge past node ``cuts`` (indices of ``kappa``)."""
        bounds = np.concatenate([[0], cuts, [kappa.size]])
        c = [kappa[a:b].mean() if b > a else 0.0 for a, b in itertools.pairwise(bounds)]
        ends = np.concatenate([[0.0], np.asarray(cuts, dtype=float) + 0.5,
                               [self.n_nodes - 1.0]])
        left = 1.0 - ends / (self.n_nodes - 1)
        f = 1.0 - left[1:-1] / np.maximum(left[:-2], 1e-12)
        return self.clip(np.concatenate([f, np.asarray(c) * (self.n_nodes - 1)]))

    def describe(self, p: np.ndarray, length: float) -> dict[str, object]:
        """Also ``arcs``: each arc's length, curvature and radius (``inf`` for a straight
        arc) in the units of ``length``, the table to bend wire to."""
        ends = self.ends(p) * length / (self.n_nodes - 1)
        k = np.asarray(p, dtype=float)[self.n_arcs - 1:] / length
        arcs = [{"arc": j + 1, "start": float(ends[j]), "length": float(ends[j + 1] - ends[j]),
                 "curvature": float(k[j]),
                 "radius": float(1.0 / abs(k[j])) if k[j] != 0.0 else math.inf,
                 "turns": "left" if k[j] > 0 else ("right" if k[j] < 0 else "straight")}
                for j in range(self.n_arcs)]
        return {**super().describe(p, length), "arcs": arcs}


def _segments(values: np.ndarray, pieces: int) -> np.ndarray:
    """Cut indices of the least-squares split of ``values`` into ``pieces`` constant runs
    (dynamic programming over the cumulative sums, O(pieces n^2))."""
    n = values.size
    pieces = min(pieces, n)
    s1 = np.concatenate([[0.0], np.cumsum(values)])
    s2 = np.concatenate([[0.0], np.cumsum(values**2)])
    a, b = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    length = np.maximum(b - a, 1)
    cost = np.where(b > a, s2[b] - s2[a] - (s1[b] - s1[a]) ** 2 / length, np.inf)
    best = cost[0].copy()  # best[b]: values[:b] in one piece
    back = []
    for _ in range(pieces - 1):
        total = best[:, None] + cost
        back.append(np.argmin(total, axis=0))
        best = np.min(total, axis=0)
    cuts, end = [], n
    for arg in reversed(back):
        end = int(arg[end])
        cuts.append(end)
    cuts = sorted(cuts)
    cuts += [n] * (pieces - 1 - len(cuts))
    return np.array(cuts[:pieces - 1], dtype=int)


class SplineSpace(DesignSpace):
    """``spline:K``: the natural curvature a natural cubic spline (zero second derivative at
    both ends) through K values ``c_j = k(s_j) L`` at ``s_j = j L / (K - 1)``, read at each
    interior node (docs/physics.md, section 12):

        kappabar_i = k(s_i) dl = (B c)_i / (N - 1),   dthbar_i = 2 atan(kappabar_i / 2)

    ``B`` is the spline's linear map from the K values to the N - 2 nodes, so the Jacobian is
    ``diag(1 / (1 + kappabar^2 / 4)) B / (N - 1)``.
    """

    def __init__(self, n_points: int, n_nodes: int) -> None:
        self.name, self.n_nodes, self.n_points = f"spline:{n_points}", n_nodes, n_points
        self.lower = np.full(n_points, -SPACE_CURVATURE_MAX)
        self.upper = np.full(n_points, SPACE_CURVATURE_MAX)
        self.labels = tuple(f"c_{j}" for j in range(1, n_points + 1))

    @cached_property
    def basis(self) -> np.ndarray:
        """``B``, shape (N-2, K): the spline of each unit vector at the interior nodes."""
        knots = np.linspace(0.0, self.n_nodes - 1.0, self.n_points)
        spline = CubicSpline(knots, np.eye(self.n_points), bc_type="natural")
        return spline(np.arange(1.0, self.n_nodes - 1.0))

    def turning(self, p: np.ndarray) -> np.ndarray:
        return _turning(self.basis @ np.asarray(p, dtype=float) / (self.n_nodes - 1))[0]

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        kappa = self.basis @ np.asarray(p, dtype=float) / (self.n_nodes - 1)
        return _turning(kappa)[1][:, None] * self.basis / (self.n_nodes - 1)

    def starts(self, turning: np.ndarray) -> list[np.ndarray]:
        """The linear least-squares fit of ``kappa`` by the spline."""
        fit = np.linalg.lstsq(self.basis, _kappa(turning) * (self.n_nodes - 1), rcond=None)[0]
        return [self.clip(fit)]

    def describe(self, p: np.ndarray, length: float) -> dict[str, object]:
        """Also ``points``: each control point's arc length and curvature in the units of
        ``length``."""
        s = np.linspace(0.0, length, self.n_points)
        points = [{"s": float(s[j]), "curvature": float(p[j] / length)}
                  for j in range(self.n_points)]
        return {**super().describe(p, length), "points": points}


class ThicknessSpace(DesignSpace):
    """``thickness``: a given natural shape (straight by default) and the radius of each edge
    free (docs/physics.md, section 12).

    Parameters ``p = (rho_1 .. rho_{N-2})``, ``rho_e = r_e / r`` the radius of edge e over
    the reference radius ``r`` whose ``dl / L_gb`` the problem gives, each in
    ``[r_min, r_max]`` (default :data:`~rodbench.defaults.THICKNESS_RADIUS_RANGE`); edge 0
    lies in the clamp, moves nothing and takes edge 1's radius. With ``x_e = rho_e^2`` the
    scene is ``b_i = x_i^2`` and ``w_k m_k = (x_{k-1} + x_k) / 2``
    (:func:`~rodbench.model.profile.scene_of_sections`); the natural turning angles stay
    the given ones. The exact Jacobian is
    :func:`~rodbench.model.profile.section_jacobian`.
    """

    designs_scene = True

    def __init__(self, n_nodes: int, natural: np.ndarray | None = None,
                 radius_range: tuple[float, float] = THICKNESS_RADIUS_RANGE) -> None:
        low, high = map(float, radius_range)
        if not 0.0 < low <= high or not math.isfinite(high):
            raise InputError(f"the thickness space needs 0 < r_min <= r_max, got [{low:g}, "
                             f"{high:g}]")
        default = (low, high) == tuple(THICKNESS_RADIUS_RANGE)
        self.name = "thickness" if default else f"thickness:{low:g}:{high:g}"
        self.n_nodes, self.radius_range = n_nodes, (low, high)
        self.natural = (np.zeros(n_nodes - 2) if natural is None
                        else np.array(natural, dtype=float))
        if self.natural.shape != (n_nodes - 2,):
            raise InputError(f"the natural shape has {self.natural.size} turning angles; a "
                             f"rod of {n_nodes} nodes needs {n_nodes - 2}")
        self.lower = np.full(n_nodes - 2, low)
        self.upper = np.full(n_nodes - 2, high)
        self.labels = tuple(f"rho_{e}" for e in range(1, n_nodes - 1))

    def turning(self, p: np.ndarray) -> np.ndarray:
        return self.natural.copy()

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        return np.zeros((self.n_nodes - 2, self.dimension))

    def scene(self, p: np.ndarray) -> Scene:
        return scene_of_sections(sections_of_ratios(self.clip(p)))

    def posed(self, problem: Posed, p: np.ndarray | None) -> Posed:
        return problem if p is None else replace(problem, scene=self.scene(p))

    def fit(self, turning: np.ndarray) -> np.ndarray:
        """The reference rod, ``rho = 1`` clipped into the bounds: turning angles alone fix no
        radius (:meth:`fit_target` sweeps the target's moment balance)."""
        return self.clip(np.ones(self.dimension))

    def fit_target(self, turning: np.ndarray, theta0: float, dl_over_lgb: float) -> np.ndarray:
        """The bottom-up moment balance of the target (docs/physics.md, section 12) clipped
        into the bounds: its design where that lies inside them. Edges the sweep left without
        a radius (it stopped at a node that none holds) take the reference radius."""
        x, _, _ = edge_sections(turning, self.natural, theta0, gravity_weight(dl_over_lgb))
        ratio = np.sqrt(x[1:])
        return self.clip(np.where(np.isnan(ratio), 1.0, ratio))

    def residual_jacobian(self, eq: Equilibrium, p: np.ndarray, dl_over_lgb: float,
                          scene: Scene | None = None) -> np.ndarray:
        """The sensitivity to the radii; the space sets the scene, so ``scene`` is unused."""
        return section_jacobian(eq, self.natural, dl_over_lgb, self.clip(p))

    def describe(self, p: np.ndarray, length: float) -> dict[str, object]:
        """Also ``radius_ratio``: ``r_e / r`` of every edge, edge 0 (in the clamp) first."""
        ratio = np.sqrt(sections_of_ratios(self.clip(p)))
        return {**super().describe(p, length), "radius_ratio": [float(v) for v in ratio]}


def scene_gradient_hessian(scene: Scene, theta: np.ndarray, natural: np.ndarray,
             dl_over_lgb: float) -> tuple[np.ndarray, np.ndarray]:
    """The scene's gradient and (dense) Hessian over the free edges at edge angles ``theta``
    (docs/physics.md, section 10)."""
    n = theta.size + 1
    loads = scene.loads(n, dl_over_lgb)
    grad, diag, off = np.empty(n - 2), np.empty(n - 2), np.empty(n - 3)
    _inextensible_kernels.gradient_hessian(
        np.sin(theta), np.cos(theta), np.ascontiguousarray(2.0 * np.tan(0.5 * natural)),
        loads.stiffness, loads.vertical, loads.horizontal, 1.0, grad, diag, off)
    return grad, np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)


class MagnetisationSpace(DesignSpace):
    """``magnetisation`` or ``magnetisation:K``: a given natural shape (straight by default)
    in a magnetic scene, and the magneto-elastic number ``lam = A M B L^2 / EI`` of each edge
    (edges 1 to N-2; edge 0, in the clamp, takes edge 1's) or of K equal segments free in
    ``[-lam_max, lam_max]`` (:data:`~rodbench.defaults.MAGNETISATION_MAX`; docs/physics.md,
    section 14).

    The parameters set the scene's ``magnetoelastic_number`` and keep the rest of it (the
    field, the magnetisation's angle, the weight, the profiles). The equilibrium is affine in
    ``lam``: edge j's gradient holds ``a_j lam_j``
    (:func:`~rodbench.model.magnetic.torque_coefficients`), so ``dg / dp = diag(a) S`` with
    ``S`` the segments' map (:func:`~rodbench.model.magnetic.segment_matrix`),
    ``dtheta / dp = -H^{-1} dg / dp``, and the
    target's own balance ``g(target; lam) = 0`` is a linear least-squares problem in ``p``
    (:meth:`fit_target`), exact where the target is an equilibrium of the space. What a
    magnetisation cannot do: its forces sum to zero, so it turns edges but carries no net
    load, and an edge along its own moment's direction (``sin(theta + alpha - phi_B) = 0``)
    feels no torque however strong.
    """

    designs_scene = True
    keeps_scene = True

    def __init__(self, n_nodes: int, scene: Scene | None, segments: int | None = None,
                 natural: np.ndarray | None = None,
                 bound: float = MAGNETISATION_MAX) -> None:
        if scene is None or not scene.is_magnetic:
            raise InputError("the magnetisation space needs a magnetic field: give the scene's "
                             "magnetic_field (--magnetic-field BX,BY)")
        self.base, self.segments = scene, segments
        self.name = "magnetisation" if segments is None else f"magnetisation:{segments}"
        self.n_nodes = n_nodes
        self.natural = (np.zeros(n_nodes - 2) if natural is None
                        else np.array(natural, dtype=float))
        if self.natural.shape != (n_nodes - 2,):
            raise InputError(f"the natural shape has {self.natural.size} turning angles; a "
                             f"rod of {n_nodes} nodes needs {n_nodes - 2}")
        self.matrix = magnetic.segment_matrix(n_nodes, segments)
        d = self.matrix.shape[1]
        self.lower, self.upper = np.full(d, -float(bound)), np.full(d, float(bound))
        self.labels = (tuple(f"lam_{e}" for e in range(1, n_nodes - 1)) if segments is None
                       else tuple(f"lam_segment_{i}" for i in range(d)))

    def edge_numbers(self, p: np.ndarray) -> np.ndarray:
        """The magneto-elastic number of every edge, shape (N-1,)."""
        return self.matrix @ self.clip(p)

    def turning(self, p: np.ndarray) -> np.ndarray:
        return self.natural.copy()

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        return np.zeros((self.n_nodes - 2, self.dimension))

    def scene(self, p: np.ndarray) -> Scene:
        return replace(self.base, magnetoelastic_number=tuple(self.edge_numbers(p)))

    def posed(self, problem: Posed, p: np.ndarray | None) -> Posed:
        return problem if p is None else replace(problem, scene=self.scene(p))

    def fit(self, turning: np.ndarray) -> np.ndarray:
        """No magnetisation: turning angles alone fix none (:meth:`fit_target` balances the
        target)."""
        return self.clip(np.zeros(self.dimension))

    def _torque_matrix(self, theta: np.ndarray) -> np.ndarray:
        coefficient = magnetic.torque_coefficients(theta, self.base.magnetisation_angle,
                                                   self.base.magnetic_field)
        return coefficient[:, None] * self.matrix[1:]

    def fit_target(self, turning: np.ndarray, theta0: float, dl_over_lgb: float) -> np.ndarray:
        """The magnetisation that balances the target best: the least-squares solution, in
        the bounds, of ``g(target; 0) + diag(a) S p = 0`` (no forward solve)."""
        from scipy.optimize import lsq_linear

        theta = edge_angles(turning, theta0)
        unmagnetised = replace(self.base, magnetoelastic_number=0.0)
        g0, _ = scene_gradient_hessian(unmagnetised, theta, self.natural, dl_over_lgb)
        torque = self._torque_matrix(theta)
        scale = max(float(np.abs(torque).max()), 1e-300)
        fitted = lsq_linear(torque / scale, -g0 / scale, bounds=(self.lower, self.upper),
                            tol=1e-14, lsmr_tol="auto")
        return self.clip(fitted.x)

    def residual_jacobian(self, eq: Equilibrium, p: np.ndarray, dl_over_lgb: float,
                          scene: Scene | None = None) -> np.ndarray:
        """Exact Jacobian of the node residuals over ``p`` (the class docstring), (2N, d); the
        space sets the scene (its field and magnetisation), so ``scene`` is unused."""
        theta = edge_angles(eq.turning, eq.theta0)
        _, hessian = scene_gradient_hessian(self.scene(p), theta, self.natural, dl_over_lgb)
        dtheta = -np.linalg.solve(hessian, self._torque_matrix(theta))
        free = theta[1:]
        step = np.stack((-np.sin(free)[:, None] * dtheta, np.cos(free)[:, None] * dtheta),
                        axis=1)
        n = self.n_nodes
        nodes = np.zeros((n, 2, self.dimension))
        nodes[2:] = np.cumsum(step, axis=0)
        return nodes.reshape(2 * n, self.dimension) / (n - 1)

    def describe(self, p: np.ndarray, length: float) -> dict[str, object]:
        """Also ``magnetoelastic_number``: ``lam_e`` of every edge, edge 0 (in the clamp)
        first."""
        return {**super().describe(p, length),
                "magnetoelastic_number": [float(v) for v in self.edge_numbers(p)]}


_SPEC = re.compile(r"^(?P<kind>[a-z]+)(:(?P<count>\d+))?$")
_THICKNESS_SPEC = re.compile(r"^thickness(:(?P<low>[0-9.eE+-]+):(?P<high>[0-9.eE+-]+))?$")


def parse_space(spec: str, n_nodes: int, natural: np.ndarray | None = None,
                scene: Scene | None = None) -> DesignSpace:
    """The design space ``spec`` (``arcs:K``, ``spline:K``, ``turning``, ``thickness`` or
    ``thickness:R_MIN:R_MAX``, ``magnetisation`` or ``magnetisation:K``) of an N-node rod;
    ``natural`` is the given natural shape of the thickness and magnetisation spaces (straight
    when not given; the other spaces ignore it), ``scene`` the magnetic scene the
    magnetisation space sets the magnetisation of.

    Raises
    ------
    InputError
        For a name that is none of :data:`SPACE_KINDS`, a count missing or out of range
        (``arcs:K`` needs 1 <= K <= N - 2, ``spline:K`` 2 <= K <= N - 2), a radius range
        that is not ``0 < R_MIN <= R_MAX``.
    """
    thickness = _THICKNESS_SPEC.match(str(spec).strip())
    if thickness:
        bounds = (THICKNESS_RADIUS_RANGE if thickness["low"] is None
                  else (_number(thickness["low"], spec), _number(thickness["high"], spec)))
        return ThicknessSpace(n_nodes, natural, bounds)
    match = _SPEC.match(str(spec).strip())
    kind = match["kind"] if match else None
    if kind not in SPACE_KINDS:
        raise InputError(f"design spaces look like arcs:K, spline:K, turning or thickness, got "
                         f"{spec!r}")
    if kind == "thickness":
        raise InputError(f"the thickness space is thickness or thickness:R_MIN:R_MAX, got "
                         f"{spec!r}")
    if kind == "magnetisation":
        count = None if match["count"] is None else int(match["count"])
        if count is not None and not 1 <= count <= n_nodes - 2:
            raise InputError(f"magnetisation:K needs 1 <= K <= {n_nodes - 2}, got {spec!r}")
        return MagnetisationSpace(n_nodes, scene, count, natural)
    if kind == "turning":
        if match["count"] is not None:
            raise InputError(f"the turning space takes no count, got {spec!r}")
        return TurningSpace(n_nodes)
    if match["count"] is None:
        raise InputError(f"{kind}:K needs a count K, got {spec!r}")
    count = int(match["count"])
    low = 1 if kind == "arcs" else 2
    if not low <= count <= n_nodes - 2:
        raise InputError(f"{kind}:K needs {low} <= K <= {n_nodes - 2} (N - 2 for a rod of "
                         f"{n_nodes} nodes), got {spec!r}")
    return ArcsSpace(count, n_nodes) if kind == "arcs" else SplineSpace(count, n_nodes)


def _number(text: str, spec: str) -> float:
    """A bound of ``thickness:R_MIN:R_MAX``, or one sentence why not."""
    try:
        return float(text)
    except ValueError:
        raise InputError(f"thickness:R_MIN:R_MAX needs two numbers, got {spec!r}") from None
