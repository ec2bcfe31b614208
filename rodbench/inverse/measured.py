"""A measured shape fitted as it was measured: points as noisy observations of a rod.

The rod is its clamp point ``p0``, clamp angle ``theta0``, edge length ``dl`` and deformed
turning angles ``phi`` (paper eq. 11); its nodes are
``X_k = p0 + dl sum_{j<k} (cos theta_j, sin theta_j)``, ``theta_j = theta0 + sum_{i<=j} phi_i``.
The observations are the measured points ``Y_i``, each matched to a place ``s_i`` on the rod
(in edges from the clamp):

- points about one edge apart, as many as the rod has nodes, are matched node to node,
  ``s_i = i``, without resampling;
- a dense or irregular polyline is matched to the rod's deformed curve, the uniform
  Catmull-Rom cubic through the nodes (:func:`_catmull_rom`; the rod between two nodes is a
  smooth piece of the continuum, and chords would cut its corners): each ``s_i`` is fitted
  with the rod (orthogonal distance regression; first and last point pinned to the clamp and
  the free end), so at the optimum ``X(s_i)`` is the foot of the perpendicular from ``Y_i`` to
  that curve and the residual is the distance of each point to it. Without a stated length
  the curve fit starts from a smoothing spline's length and frees it only where the points
  are quiet (:data:`FREE_LENGTH_NOISE`);
- a dense trace, more than :data:`DENSE_POINTS_PER_NODE` points a node, is first reduced to
  one estimate per node, a local quadratic regression of the points nearest it along the
  trace (:func:`_node_estimates`), and those are matched node to node, each residual weighted
  by its estimate's noise: ``O(M)`` for ``M`` points, where one place per point would cost
  ``O(M^3)``.

The fit is Tikhonov-regularised least squares (after Tong, Hao, Li, Huang, IJNME 2025):

    min  sum_i |X(s_i) - Y_i|^2 + alpha sum_i (D4 phi)_i^2,
    (D4 phi)_i = phi_i - 4 phi_{i+1} + 6 phi_{i+2} - 4 phi_{i+3} + phi_{i+4},

over whichever of ``p0``, ``theta0`` and ``dl`` are not stated, and ``phi``; the penalty is
on the fourth differences of the turning angles (:data:`PENALTY_ORDER`), which are small on a
smooth rod and of order ``sigma / dl`` for noise (on noisy tendrils and random smooth rods
they gave smaller errors against the clean shape than second differences, which in turn did
better than first differences or the angles themselves). The weight ``alpha`` is chosen
by generalised cross-validation (GCV, Golub, Heath and Wahba 1979) when the noise is not
stated: it needs no noise level, it estimates one (reported), and it did better than the
discrepancy principle with an estimated noise level (the estimate reads high where the
curvature varies, and the principle then over-smooths); ``rodbench bench measured`` measures
the designs it gives (docs/physics.md, section 8). When the noise
``sigma`` is stated, Morozov's discrepancy principle uses it: the largest ``alpha`` whose
residual is no larger than the noise itself, ``sum |r|^2 = d M sigma^2`` (``d = 2``
coordinates node to node, ``d = 1`` normal component on a curve); the residual grows
monotonically with ``alpha``, so a bisection finds it. The L-curve was not used: its corner
is ill-defined when the fit has a floor (a curve fit to a polyline). The
deformed shape then fixes the natural shape by the closed form (docs/physics.md, section 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rodbench.errors import InputError
from rodbench.inverse.levenberg_marquardt import (
    LM_ITERATIONS,
    MACHINE_RMS,
    LMIterate,
    levenberg_marquardt,
)
from rodbench.inverse.regularisation import differences, discrepancy_principle
from rodbench.model.geometry import (
    SPACING_RTOL,
    check_shape,
    edge_lengths,
    turning_to_xy,
    turning_to_xy_jacobian,
    xy_to_turning,
)
from rodbench.validation import check_count, check_real

SPACING_SPREAD = 0.8
"""Largest interquartile range of the point spacings over their median for points to count as
one edge apart (node to node); beyond it they are a polyline fitted to the curve. Noise of
``sigma`` per coordinate gives about ``1.9 sigma / dl`` (0.34 at the benchmark's largest
noise, 3e-3 L on 60 nodes); points at uniformly random places give ``log(3) / log(2) = 1.58``."""
FREE_LENGTH_NOISE = 0.02
"""Noise (over ``dl``) below which a curve fit with no stated length frees the length after
choosing ``alpha``: the spline's length (:func:`_start`) reads long by up to 0.5% even on
exact irregular points, where the fit itself pins it; with more noise the fit would lengthen
the rod to zigzag through the points, and the spline's estimate is kept."""
DENSE_POINTS_PER_NODE = 8
"""Points per node above which a polyline is a dense trace: it is reduced to one estimate per
node (:func:`_node_estimates`) and those are fitted node to node, in ``O(M)`` for ``M``
points; up to this many, each point is fitted to the curve (its place one more unknown)."""
ARC_RUNS_PER_EDGE = 4
"""Most runs of points per rod edge whose means measure a dense trace's arc length
(:func:`_arc_fractions`): fewer, longer runs cut the corners of the curve (the arc length
reads short by ``(theta / k)^2 / 24`` over an edge turning by ``theta`` in ``k`` runs)."""
RUN_POINTS = 10
"""Fewest points a run has, where that leaves at least one run per edge: a mean of fewer
points is too noisy a step along the trace (on the hook of 51 nodes, 10 points a node: the
fit was 0.26 sigma from the clean nodes with runs of 10 points, 0.49 sigma with runs of 2.5,
medians of 8)."""
MIN_WINDOW_POINTS = 6
"""Fewest points a node's estimate of a dense trace is fitted to (:func:`_node_estimates`)."""
MAX_DEFAULT_NODES = 1001
"""Points up to which the fitted rod has one node per point unless told otherwise; a longer
polyline, unless it is an equally spaced rod, gets :data:`DENSE_DEFAULT_NODES`."""
DENSE_DEFAULT_NODES = 101
"""Nodes of the rod fitted to a polyline of more than :data:`MAX_DEFAULT_NODES` points
(the paper's tendril has 101): edges of 1% of its length."""
MAX_NODES = 3001
"""Most nodes a measured shape is fitted with: the fit and the design's Gauss-Newton cost
``O(N^3)``, about 10 s at 3001 nodes on the development machine."""
PENALTY_ORDER = 4
"""Order ``k`` of the differences of the deformed turning angles that the fit penalises
(:func:`~rodbench.inverse.regularisation.differences`): small on a smooth rod (a curvature
that is a cubic in arc length has none), of order ``sigma / dl`` for noise. Against second
differences it lowered the design's error from the clean shape on noisy tendrils and random
smooth rods at every noise level (``rodbench bench measured``, docs/physics.md, section 8):
a higher order leaves a curving rod's slowly varying curvature alone, so ``alpha`` can be
larger and take out more of the noise. A rod of fewer than ``k + 3`` nodes gets the order
``N - 3``, the highest with a difference to penalise."""
LM_RTOL = 1e-9
"""A fit at fixed ``alpha`` stops when a step lowers its cost by less than this fraction: the
cost is a sum of squared residuals at the noise level, so the shape is then converged to about
``sqrt(LM_RTOL)`` of the noise, far below what changes a design."""


def _clamp_point(value: object) -> tuple[float, float]:
    """``(x, y)`` of a stated clamp point, else :class:`InputError`."""
    try:
        x, y = (float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise InputError(f"clamp_point must be two numbers (x, y), got {value!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"clamp_point must be finite, got {value!r}")
    return x, y


@dataclass(frozen=True)
class MeasuredFit:
    """A rod fitted to measured points.

    Attributes
    ----------
    turning : ndarray, shape (N-2,)
        Fitted deformed turning angles.
    clamp_point : ndarray, shape (2,)
        Clamp (node 0), in the points' units; stated or fitted.
    clamp_angle : float
        Clamp angle, radians; stated or fitted.
    dl : float
        Edge length, in the points' units; stated (``length / (N - 1)``) or fitted.
    noise : float
        Noise level ``sigma`` per coordinate, in the points' units; stated, or estimated by
        GCV (0 for an exact rod).
    noise_estimated, clamp_point_fitted, clamp_angle_fitted : bool
        Where each came from.
    node_to_node : bool
        Points matched node to node (else to the curve).
    alpha : float
        Regularisation weight that GCV or the discrepancy principle chose (0: none).
    rms : float
        RMS residual per point, in the points' units.
    """

    turning: np.ndarray
    clamp_point: np.ndarray
    clamp_angle: float
    dl: float
    noise: float
    noise_estimated: bool
    clamp_point_fitted: bool
    clamp_angle_fitted: bool
    node_to_node: bool
    alpha: float
    rms: float

    @property
    def xy(self) -> np.ndarray:
        """Fitted node coordinates in the points' units, shape (N, 2)."""
        return _nodes(np.concatenate((self.clamp_point, [self.clamp_angle, self.dl],
                                      self.turning)))


def _nodes(u: np.ndarray) -> np.ndarray:
    """Nodes of the rod ``u = (p0x, p0y, theta0, dl, phi_1..phi_{N-2})``, shape (N, 2)."""
    return turning_to_xy(u[4:], u[2], u[3], (u[0], u[1]))


def _ghosted(x: np.ndarray) -> np.ndarray:
    """Nodes (or their Jacobian, node first) with a ghost node at each end, on the parabola
    through the three end nodes (``X_{-1} = 3 X_0 - 3 X_1 + X_2``, and likewise past the free
    end): row ``k + 1`` is node ``k``. A straight extrapolation would bulge the end edge
    wherever the rod curls, as the tendril's tip does."""
    return np.concatenate((3 * x[:1] - 3 * x[1:2] + x[2:3], x,
                           3 * x[-1:] - 3 * x[-2:-1] + x[-3:-2]))


def _catmull_rom(f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weights of the ghosted rows ``a .. a + 3`` (nodes ``a - 1 .. a + 2``) of the uniform
    Catmull-Rom cubic at ``s = a + f``, and their derivatives in ``f``, shape (M, 4) each.

    The rod between two nodes is a smooth piece of the continuum, so points on a curve are
    matched to this C1 cubic through the nodes, not to their polyline, whose chords cut the
    corners by about ``kappa dl^2 / 8``. Node to node (``f = 0``) it is the node itself.
    """
    f2, f3 = f * f, f * f * f
    w = 0.5 * np.column_stack((-f + 2 * f2 - f3, 2 - 5 * f2 + 3 * f3,
                               f + 4 * f2 - 3 * f3, -f2 + f3))
    dw = 0.5 * np.column_stack((-1 + 4 * f - 3 * f2, -10 * f + 9 * f2,
                                1 + 8 * f - 9 * f2, -2 * f + 3 * f2))
    return w, dw


class _MeasuredLeastSquares:
    """The fit of a rod to measured points as a least-squares problem
    (:class:`~rodbench.inverse.levenberg_marquardt.LeastSquaresProblem`): over the rod's free
    parameters and, on a curve, the places ``s_i`` of the interior points (orthogonal
    distance regression).

    The state is ``v = (p0x, p0y, theta0, dl, phi_1..phi_{N-2}, s_0..s_{M-1})``; the unknowns
    ``x = v[free]``, the rest held at ``state``: ``free`` masks the rod's stated parameters,
    and ``s`` is fixed node to node (``s_i = i``) and at the two end points on a curve. The
    unknowns mix lengths, angles and places, so the damping is Marquardt's, scaled to the
    normal matrix's diagonal; places are kept on the rod, ``0 <= s_i <= N - 1``. Point ``i``'s
    residual is scaled by ``weights[i]`` (all 1 unless given), the inverse of its standard
    deviation relative to the others', so that every scaled residual has the same variance.
    """

    gain_rtol = LM_RTOL

    def __init__(self, points: np.ndarray, state: np.ndarray, free: np.ndarray,
                 node_to_node: bool, weights: np.ndarray | None = None) -> None:
        self.points, self.state, self.node_to_node = points, state, node_to_node
        self.weights = np.ones(points.shape[0]) if weights is None else weights
        self.n_nodes = n = state.size - points.shape[0] - 2
        places_free = np.zeros(points.shape[0], dtype=bool)
        if not node_to_node:
            places_free[1:-1] = True
        self.free = np.concatenate((free, places_free))
        penalty = differences(n - 2, min(PENALTY_ORDER, n - 3))  # a row from 5 nodes on
        reg = np.zeros((penalty.shape[0], state.size))
        reg[:, 4 : n + 2] = penalty
        self.reg = reg[:, self.free]
        self.exact_rms = MACHINE_RMS * (n - 1) * state[3]

    def full(self, x: np.ndarray) -> np.ndarray:
        """The state ``v`` with unknowns ``x``."""
        v = self.state.copy()
        v[self.free] = x
        return v

    def start(self, alpha: float) -> LMIterate:
        """The iterate at :attr:`state`, ``Phi`` taken at ``alpha``."""
        return self.evaluate(self.state[self.free], alpha)

    def _curve(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Rows of the ghosted nodes around each place ``s_i`` (:func:`_ghosted`), shape
        (M, 4), and their Catmull-Rom weights and derivatives (:func:`_catmull_rom`)."""
        s = v[self.n_nodes + 2 :]
        a = np.clip(np.floor(s).astype(int), 0, self.n_nodes - 2)
        w, dw = _catmull_rom(s - a)
        return a[:, None] + np.arange(4), w, dw

    def evaluate(self, x: np.ndarray, alpha: float) -> LMIterate:
        """Residuals ``w_i (X(s_i) - Y_i)``, flattened (x, y per point)."""
        v = self.full(x)
        index, w, _ = self._curve(v)
        nodes = _ghosted(_nodes(v[: self.n_nodes + 2]))
        r = (np.einsum("ik,ikc->ic", w, nodes[index]) - self.points) * self.weights[:, None]
        return LMIterate(x, r.ravel(), float(np.sum((self.reg @ x) ** 2)), alpha, True)

    def jacobian(self, iterate: LMIterate) -> np.ndarray:
        """``dr/dx``: through the nodes
        (:func:`~rodbench.model.geometry.turning_to_xy_jacobian`) and, on a curve, along it at
        each free place."""
        v = self.full(iterate.x)
        n = self.n_nodes
        m_points = self.points.shape[0]
        if self.node_to_node:  # point i is node i: its rows are node i's, no places
            j_nodes = turning_to_xy_jacobian(v[4 : n + 2], v[2], v[3])
            j_nodes *= self.weights[:, None, None]
            return j_nodes.reshape(2 * m_points, -1)[:, self.free[: n + 2]]
        index, w, dw = self._curve(v)
        nodes = _ghosted(_nodes(v[: n + 2]))
        jac = _ghosted(turning_to_xy_jacobian(v[4 : n + 2], v[2], v[3]))
        j_rod = np.einsum("ik,ikcp->icp", w, jac[index])
        j_places = np.zeros((m_points, 2, m_points))
        j_places[np.arange(m_points), :, np.arange(m_points)] = np.einsum(
            "ik,ikc->ic", dw, nodes[index])
        j = np.concatenate((j_rod, j_places), axis=2) * self.weights[:, None, None]
        return j.reshape(2 * m_points, -1)[:, self.free]

    def project(self, x: np.ndarray) -> np.ndarray:
        """``x`` with its places clipped to the rod, ``[0, N - 1]``."""
        v = self.full(x)
        v[self.n_nodes + 2 :] = np.clip(v[self.n_nodes + 2 :], 0.0, self.n_nodes - 1.0)
        return v[self.free]

    def damping(self, normal: np.ndarray) -> np.ndarray:
        """Marquardt's ``D = diag(A)``, floored at ``1e-12 max diag(A)``."""
        return np.diag(normal) + 1e-12 * np.max(np.diag(normal))

    def fit_at(self, iterate: LMIterate, alpha: float) -> LMIterate:
        """The fit at weight ``alpha`` from ``iterate`` (:func:`levenberg_marquardt`)."""
        return levenberg_marquardt(self, iterate.at(alpha), LM_ITERATIONS)


def _start_state(points: np.ndarray, u: np.ndarray, node_to_node: bool) -> np.ndarray:
    """Start state from rod parameters ``u``: places ``s_i = i`` node to node, else by chord
    length along the points."""
    n_nodes = u.size - 2
    s = np.arange(points.shape[0], dtype=float)
    if not node_to_node:
        chord = np.concatenate(([0.0], np.cumsum(edge_lengths(points))))
        s = chord / chord[-1] * (n_nodes - 1)
    return np.concatenate((u, s))


def fit_measured(
    points: np.ndarray,
    *,
    n_nodes: int | None = None,
    length: float | None = None,
    clamp_point: tuple[float, float] | None = None,
    clamp_angle: float | None = None,
    noise: float | None = None,
) -> MeasuredFit:
    """Fit a rod to measured points, in the points' units.

    Parameters
    ----------
    points : array_like, shape (M, 2)
        Measured points from the clamp to the free end.
    n_nodes : int, optional
        Nodes of the rod; default ``M`` up to :data:`MAX_DEFAULT_NODES` points (1001) or for
        equally spaced points, else :data:`DENSE_DEFAULT_NODES` (101); at most
        :data:`MAX_NODES` (3001). With more than :data:`DENSE_POINTS_PER_NODE` points a node
        the points are a dense trace, reduced to one estimate per node
        (:func:`_node_estimates`) and fitted node to node, in ``O(M)``.
    length : float, optional
        Rod length ``(N - 1) dl``. When not given it is fitted node to node, and on a curve
        taken from a smoothing spline through the points (a curve fit leaves the length
        nearly free: wiggles of the rod absorb it).
    clamp_point : (float, float), optional
        Clamp (node 0); fitted when not given (never read off the first point).
    clamp_angle : float, optional
        Clamp angle, radians; fitted when not given (never read off the first edge).
    noise : float, optional
        Noise level ``sigma`` per coordinate; 0 fits the points without regularisation; a
        stated level sets ``alpha`` by the discrepancy principle. When not given it is 0 for
        points equally spaced to ``SPACING_RTOL`` (1e-6; noise of ``sigma`` spreads the
        spacings by about ``sigma / dl``, so such points are an exact rod), else ``alpha`` is
        chosen by GCV (:func:`_gcv`), which also estimates the noise.

    Raises
    ------
    InputError
        For fewer than 3 points or nodes, more than :data:`MAX_NODES` nodes, a NaN or
        repeated point, a trace with no length, or a non-positive length or noise.
    """
    points = _checked_points(points)
    n = _node_count(points, n_nodes)
    if length is not None:
        length = check_real("length", length, "positive")
    if noise is not None:
        noise = check_real("noise", noise, "nonnegative")
    if clamp_point is not None:
        clamp_point = _clamp_point(clamp_point)
    if clamp_angle is not None:
        clamp_angle = check_real("clamp_angle", clamp_angle)
    weights, spread, dense = None, 1.0, None
    if points.shape[0] > DENSE_POINTS_PER_NODE * n:
        dense = _node_estimates(points, n)
        points, weights, spread = dense.estimates, dense.weights, dense.spread
        node_to_node, exact = True, False
    else:
        gaps = edge_lengths(points)
        quartiles = np.percentile(gaps, [25.0, 75.0])
        node_to_node = n == points.shape[0] and bool(
            (quartiles[1] - quartiles[0]) / np.median(gaps) <= SPACING_SPREAD
        )
        exact = n == points.shape[0] and np.ptp(gaps) <= SPACING_RTOL * np.mean(gaps)
    stated = clamp_point is not None or clamp_angle is not None or length is not None
    if exact and not stated and not noise:
        return _as_measured(points)
    u = _start(points, n, length, clamp_point, clamp_angle)
    free = np.ones(n + 2, dtype=bool)
    free[:2] = clamp_point is None
    free[2] = clamp_angle is None
    free[3] = length is None and node_to_node
    problem = _MeasuredLeastSquares(points, _start_state(points, u, node_to_node), free,
                                    node_to_node, weights)
    fit = problem.fit_at(problem.start(0.0), 0.0)
    sigma = 0.0 if noise is None else float(noise)
    if noise is not None:
        level = math.sqrt(2.0 if node_to_node else 1.0) * sigma * spread
        if sigma > 0.0 and fit.rms < level and n > 4:
            fit = discrepancy_principle(problem.fit_at, fit, level, LOG_ALPHA)[0]
    elif not exact and n > 4:
        fit, sigma = _gcv(problem, fit)
        if dense is not None:
            sigma = dense.noise
    v = problem.full(fit.x)
    if length is None and not node_to_node and sigma < FREE_LENGTH_NOISE * v[3]:
        free[3] = True  # quiet points fix the length better than the spline through them
        problem = _MeasuredLeastSquares(points, v, free, node_to_node)
        fit = problem.fit_at(problem.start(fit.alpha), fit.alpha)
        v = problem.full(fit.x)
    return MeasuredFit(
        turning=v[4 : n + 2], clamp_point=v[:2].copy(), clamp_angle=float(v[2]),
        dl=float(v[3]), noise=sigma, noise_estimated=noise is None,
        clamp_point_fitted=clamp_point is None, clamp_angle_fitted=clamp_angle is None,
        node_to_node=node_to_node, alpha=fit.alpha,
        rms=fit.rms if weights is None else _rms(fit.residuals.reshape(-1, 2) / weights[:, None]),
    )


def _checked_points(points: object) -> np.ndarray:
    """The points as an (M, 2) float array, else :class:`InputError` naming the problem (the
    checks of :func:`~rodbench.model.geometry.check_shape` on a polyline, any spacing)."""
    try:
        array = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InputError("a measured shape must be an (M, 2) array of points (x, y)") from None
    if array.ndim != 2 or array.shape[1] != 2 or array.shape[0] < 3:
        raise InputError("a measured shape needs at least 3 points (x, y)")
    return check_shape(array, require_equal_spacing=False)


def _node_count(points: np.ndarray, n_nodes: object) -> int:
    """Nodes of the fitted rod: ``n_nodes`` if given, else one per point up to
    :data:`MAX_DEFAULT_NODES` points or for equally spaced points (an exact rod), else
    :data:`DENSE_DEFAULT_NODES`; at most :data:`MAX_NODES`."""
    m = points.shape[0]
    gaps = edge_lengths(points)
    if n_nodes is not None:
        n = check_count("n_nodes", n_nodes, 3)
    elif m <= MAX_DEFAULT_NODES or np.ptp(gaps) <= SPACING_RTOL * np.mean(gaps):
        n = m
    else:
        n = DENSE_DEFAULT_NODES
    if n > MAX_NODES:
        raise InputError(
            f"a rod of {n} nodes is more than a fit and design take (at most {MAX_NODES}: "
            f"their cost grows as N^3); ask for fewer (n_nodes, on the command line --n-nodes)"
        )
    return n


def _rms(residuals: np.ndarray) -> float:
    """RMS length of the rows of ``residuals``, shape (M, 2)."""
    return float(np.sqrt(np.mean(np.sum(residuals**2, axis=1))))


def _arc_fractions(points: np.ndarray, n_runs: int) -> np.ndarray:
    """Each point's place along a dense trace, as a fraction of its length, shape (M,).

    The points, in their order, are cut into ``n_runs`` runs of (nearly) equal count, whose
    means ``m_b`` have noise ``sigma sqrt(n_runs / M)``. The arc length at run ``b``'s mean
    index is ``t_b = sum_{a<b} (m_{a+1} - m_a) . T_a``, each step projected on the tangent
    ``T_a`` along ``m_{a+2} - m_{a-1}``: the means' noise along the trace telescopes in that
    sum, and the noise across it, which lengthens each chord by about its square over the
    step, enters only through the tangent (on the hook at 20 points a node, runs of 5: fits
    0.37 sigma from the clean nodes with the chord lengths, 0.27 sigma with the projected
    steps, medians of 8). A point's ``t`` is interpolated on its index between the runs'; past the
    first and the last run's it follows the least-squares line through the ``t_b`` of two
    edges' runs (the trace's ends are where its first and last point are), and
    ``u = (t - t_0) / (t_{M-1} - t_0)``, made nondecreasing.

    Raises
    ------
    InputError
        Where the trace has no length (all its runs share one mean).
    """
    m = points.shape[0]
    bounds = np.linspace(0, m, min(n_runs, m) + 1).round().astype(int)
    means = np.add.reduceat(points, bounds[:-1], axis=0) / np.diff(bounds)[:, None]
    centres = 0.5 * (bounds[:-1] + bounds[1:] - 1)
    steps = np.diff(means, axis=0)
    step = np.arange(steps.shape[0])
    tangent = means[np.minimum(step + 2, means.shape[0] - 1)] - means[np.maximum(step - 1, 0)]
    norm = np.hypot(*tangent.T)
    along_step = np.where(norm > 0.0, np.sum(steps * tangent, axis=1) / np.where(
        norm > 0.0, norm, 1.0), np.hypot(*steps.T))
    t = np.concatenate(([0.0], np.cumsum(np.maximum(along_step, 0.0))))
    if not t[-1] > 0.0:
        raise InputError("the points have no length: their runs all average to one point")
    index = np.arange(m, dtype=float)
    along = np.interp(index, centres, t)
    k = max(2, min(2 * ARC_RUNS_PER_EDGE, t.size // 2))
    for outside, runs in ((index < centres[0], slice(0, k)), (index > centres[-1],
                                                              slice(-k, None))):
        along[outside] = np.polynomial.Polynomial.fit(centres[runs], t[runs], 1)(index[outside])
    along = np.maximum.accumulate(along)  # the lines meet the interpolant within the noise
    return (along - along[0]) / (along[-1] - along[0])


def _local_quadratic(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The design ``X = [1, d, d^2]`` of a quadratic in ``d`` and its pseudo-inverse ``X^+``
    (least squares: coefficients ``X^+ P`` of points ``P``); a line, then a constant, where
    the places ``d`` do not fix a quadratic (fewer than 3 distinct)."""
    for degree in (2, 1, 0):
        design = d[:, None] ** np.arange(degree + 1)
        singular = np.linalg.svd(design, compute_uv=False)
        if singular[-1] > 1e-8 * singular[0]:
            break
    return design, np.linalg.pinv(design)


@dataclass(frozen=True)
class _DenseTrace:
    """A dense trace reduced to one estimate per node (:func:`_node_estimates`).

    Attributes
    ----------
    estimates : ndarray, shape (N, 2)
        Node estimates, node 0 first.
    weights : ndarray, shape (N,)
        ``f / f_k``: estimate ``k`` has noise ``sigma f_k`` per coordinate, ``f`` the RMS of
        the ``f_k``, so each weighted residual has noise ``sigma f``.
    spread : float
        ``f``.
    noise : float
        ``sigma``, the points' noise per coordinate, from their scatter about the local
        quadratics: ``sigma^2 = sum |P - X X^+ P|^2 / (2 sum (c_k - p_k))`` over windows of
        ``c_k`` points and ``p_k`` coefficients.
    """

    estimates: np.ndarray
    weights: np.ndarray
    spread: float
    noise: float


def _node_estimates(points: np.ndarray, n: int) -> _DenseTrace:
    """One estimate of each of the ``n`` nodes from a dense trace, its weight, and the noise.

    The rod's nodes are points of the curve one chord ``dl`` apart, so node ``k`` sits at
    arc length ``s_k = sum_{j<k} a_j``, where the arc over edge ``j`` is
    ``a_j = dl (theta_j / 2) / sin(theta_j / 2)``, ``theta_j = (phi_j + phi_{j+1}) / 2`` the
    angle it turns through (``phi`` the turning angles at the nodes, the end ones repeated).
    The places are first taken at equal arc lengths, then at these from the turning angles
    of that first estimate (the correction is of order ``theta^2 / 24``; equal arc lengths
    alone put the nodes up to 1e-4 L off along the curve of a sagging hook). Node ``k``'s
    estimate is the value at its place ``c_k = s_k / s_{n-1}`` (a fraction of the trace,
    :func:`_arc_fractions`) of the quadratic fitted by least squares to the points whose
    fractions are nearer ``c_k`` than any other node's: a local quadratic regression,
    ``Y_k = e_0^T X^+ P`` with ``X = [1, d, d^2]`` and ``d = 2 (n - 1) (u - c_k)`` (in half
    edges); unbiased where the curve is quadratic over an edge, where a mean would lie
    ``kappa dl^2 / 24`` inside a bend. The windows do not overlap, so the estimates are
    independent; one with fewer than :data:`MIN_WINDOW_POINTS` points is widened to that
    many. With noise ``sigma`` per coordinate on the points, estimate ``k`` has noise
    ``sigma f_k``, ``f_k = |e_0^T X^+|``.
    """
    u = _arc_fractions(points, int(np.clip(points.shape[0] // RUN_POINTS, n - 1,
                                           ARC_RUNS_PER_EDGE * (n - 1))))
    first = _estimates_at(points, u, np.linspace(0.0, 1.0, n))[0]
    turning = xy_to_turning(first)[1]
    ends = np.concatenate((turning[:1], turning, turning[-1:]))
    arc = 1.0 / np.sinc(0.25 * (ends[:-1] + ends[1:]) / math.pi)  # over the chord
    estimates, spreads, noise = _estimates_at(
        points, u, np.concatenate(([0.0], np.cumsum(arc))) / arc.sum())
    spread = float(np.sqrt(np.mean(spreads**2)))
    return _DenseTrace(estimates, spread / spreads, spread, noise)


def _estimates_at(points: np.ndarray, u: np.ndarray,
                  places: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Local quadratic estimates of the trace at ``places`` (fractions, increasing) from the
    points at fractions ``u``, their noise over the points', and the points' noise
    (:func:`_node_estimates`, :class:`_DenseTrace`)."""
    m, n = points.shape[0], places.size
    bounds = np.searchsorted(u, np.concatenate(([-1.0], 0.5 * (places[:-1] + places[1:]),
                                                [2.0])))
    estimates, spreads = np.empty((n, 2)), np.empty(n)
    scatter, dof = 0.0, 0
    for k, centre in enumerate(places):
        lo, hi = int(bounds[k]), int(bounds[k + 1])
        if hi - lo < MIN_WINDOW_POINTS:
            lo = int(np.clip(np.searchsorted(u, centre) - MIN_WINDOW_POINTS // 2, 0,
                             m - MIN_WINDOW_POINTS))
            hi = lo + MIN_WINDOW_POINTS
        design, inverse = _local_quadratic(2.0 * (n - 1) * (u[lo:hi] - centre))
        coefficients = inverse @ points[lo:hi]
        estimates[k] = coefficients[0]
        spreads[k] = np.linalg.norm(inverse[0])
        scatter += float(np.sum((points[lo:hi] - design @ coefficients) ** 2))
        dof += 2 * (hi - lo - design.shape[1])
    return estimates, spreads, math.sqrt(scatter / dof) if dof > 0 else 0.0


def _as_measured(points: np.ndarray) -> MeasuredFit:
    """Equally spaced points with no noise stated: an exact rod, taken as it is (its clamp is
    the first point and edge; the unregularised fit's residual would be zero there)."""
    theta0, turning, dl = xy_to_turning(points)
    return MeasuredFit(
        turning=turning, clamp_point=points[0].copy(), clamp_angle=float(theta0), dl=float(dl),
        noise=0.0, noise_estimated=True, clamp_point_fitted=False, clamp_angle_fitted=False,
        node_to_node=True, alpha=0.0, rms=0.0,
    )


def _start(
    points: np.ndarray,
    n: int,
    length: float | None,
    clamp_point: tuple[float, float] | None,
    clamp_angle: float | None,
) -> np.ndarray:
    """Start: the clamp stated or at the first point, and the turning angles and length of a
    smoothing spline through the points (smoothing by generalised cross-validation, scipy's
    ``make_smoothing_spline``), sampled at ``n`` places by chord length."""
    s = np.concatenate(([0.0], np.cumsum(edge_lengths(points))))
    curve = _smoothing_spline(s, points) if points.shape[0] >= 5 else None
    if curve is not None:
        fine = np.column_stack([c(np.linspace(0.0, s[-1], 20 * n)) for c in curve])
        nodes = np.column_stack([c(np.linspace(0.0, s[-1], n)) for c in curve])
        smoothed = float(edge_lengths(fine).sum())
    else:
        nodes = np.column_stack([np.interp(np.linspace(0.0, s[-1], n), s, points[:, c])
                                 for c in range(2)])
        smoothed = s[-1]
    total = smoothed if length is None else float(length)
    theta = np.unwrap(np.arctan2(*np.diff(nodes, axis=0).T[::-1]))
    u = np.empty(n + 2)
    u[:2] = nodes[0] if clamp_point is None else clamp_point
    u[2] = theta[0] if clamp_angle is None else clamp_angle
    u[3] = total / (n - 1)
    turning = np.diff(theta)
    if clamp_angle is not None:
        turning[0] += theta[0] - clamp_angle
    u[4:] = turning
    return u


def _smoothing_spline(s: np.ndarray, points: np.ndarray) -> list | None:
    """scipy's ``make_smoothing_spline`` of each coordinate over ``s``, or ``None`` where it
    finds the problem ill-posed (its Cholesky factorisation fails); the start then follows
    the points themselves."""
    from scipy.interpolate import make_smoothing_spline

    try:
        return [make_smoothing_spline(s, points[:, c]) for c in range(2)]
    except (ValueError, np.linalg.LinAlgError):
        return None


GCV_STEP = 0.25
"""Step of the search over ``log10 alpha`` of :func:`_gcv`."""
GCV_PATIENCE = 3.0
"""Decades past its lowest value over which GCV must keep above it before :func:`_gcv` stops
climbing: GCV has shallow local minima at small ``alpha`` (with one decade, the paper's tendril
at 1e-4 L stopped at one and was 0.53x the noise's error from the clean shape, against 0.48x at
the lowest GCV over ``alpha`` up to 1e8)."""
GCV_REFINEMENTS = 2
"""Halvings of :data:`GCV_STEP` with which :func:`_gcv` refines the lowest GCV it found."""
LOG_ALPHA = (-12.0, 8.0)
"""Bracket of ``log10 alpha`` that the discrepancy principle searches (residuals in the
points' units, turning angles in radians)."""


def _gcv_score(problem: _MeasuredLeastSquares, fit: LMIterate,
               log_alpha: float) -> tuple[float, LMIterate, float]:
    """GCV at ``alpha = 10^log_alpha``, the fit there (warm-started from ``fit``) and the
    residual degrees of freedom ``m - tr A`` (:func:`_gcv`)."""
    alpha = 10.0**log_alpha
    fit = problem.fit_at(fit, alpha)
    j = problem.jacobian(fit)
    normal = j.T @ j
    reg_normal = problem.reg.T @ problem.reg
    dof = fit.residuals.size - float(np.trace(np.linalg.solve(normal + alpha * reg_normal,
                                                               normal)))
    return fit.misfit / dof**2, fit, dof


def _gcv(problem: _MeasuredLeastSquares, fit: LMIterate) -> tuple[LMIterate, float]:
    """The fit whose ``alpha`` minimises generalised cross-validation, and the noise it implies.

    ``GCV(alpha) = |r|^2 / (m - tr A)^2`` with ``A = J (J^T J + alpha R^T R)^{-1} J^T`` the
    influence matrix of the linearised fit and ``m`` the number of residuals; the noise per
    coordinate is then ``sigma^2 = |r|^2 / (m - tr A)`` (on a curve the places ``s_i`` are
    among the fitted parameters, so ``tr A`` counts the tangential residuals they absorb).
    ``alpha`` runs up from 1e-4 in steps of :data:`GCV_STEP` decades, each fit warm-started
    from the last, until GCV has stayed above its lowest value for :data:`GCV_PATIENCE`
    decades (or ``alpha`` passes 1e8); the lowest is then refined by :data:`GCV_REFINEMENTS`
    halvings of the step on either side.
    """
    best = None
    log_alpha = -4.0
    while log_alpha <= 8.0:
        score, fit, dof = _gcv_score(problem, fit, log_alpha)
        if best is None or score < best[0]:
            best = (score, fit, dof, log_alpha)
        elif log_alpha - best[3] >= GCV_PATIENCE:
            break
        log_alpha += GCV_STEP
    step = GCV_STEP
    for _ in range(GCV_REFINEMENTS):
        step /= 2.0
        centre = best
        for log_alpha in (centre[3] - step, centre[3] + step):
            score, fit, dof = _gcv_score(problem, centre[1], log_alpha)
            if score < best[0]:
                best = (score, fit, dof, log_alpha)
    _, fit, dof, _ = best
    return fit, math.sqrt(fit.misfit / dof) if dof > 0 else 0.0
