"""Radius profiles of a rod: per-edge sections, the scene they make, and its sensitivities.

Per-edge radii ``r_e`` enter the scene of docs/physics.md, section 10 as

    x_e = (r_e / r)^2                         (cross-section of edge e, reference radius r)
    b_i = x_i^2                               (stiffness of node i: its outer edge, i)
    w_k m_k = (x_{k-1} + x_k) / 2,  x_{N-1} = 0 (node k lumps half of each edge beside it)

(:func:`scene_of_sections`, :func:`sections_of_ratios`). :func:`edge_sections` is the sweep of
the moment balance from the free end that gives the sections holding a shape
(:mod:`rodbench.inverse.thickness` builds the design on it), and :func:`section_jacobian` the
exact sensitivity of an equilibrium's nodes to the radius ratios, for the ``thickness``
design space (:mod:`rodbench.model.design_space`).
"""

from __future__ import annotations

import math

import numpy as np

from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import edge_angles
from rodbench.model.parameters import gravity_weight
from rodbench.model.scene import Scene


def positive_roots(a: float, b: float, c: float) -> list[float]:
    """The positive real roots of ``a x^2 + b x + c = 0``, ascending, computed without
    cancellation (``q = -(b + sign(b) sqrt(b^2 - 4ac)) / 2``, roots ``q / a`` and ``c / q``)."""
    if a == 0.0:
        return [-c / b] if b != 0.0 and -c / b > 0.0 else []
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return []
    q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    roots = [q / a] + ([c / q] if q != 0.0 else [])
    return sorted(x for x in roots if x > 0.0)


def edge_sections(turning: np.ndarray, natural: np.ndarray, theta0: float,
                  gamma: float, torque: np.ndarray | None = None
                  ) -> tuple[np.ndarray, int | None, tuple[int, ...]]:
    """The sweep from the free end: ``x_e = (r_e / r)^2`` per edge (the balance of
    :mod:`rodbench.inverse.thickness`).

    ``torque`` (per edge, N-1 values) is a magnetisation's torque on edge l per unit section,
    ``a_l lam`` (:func:`~rodbench.model.magnetic.torque_coefficients`) for a rod magnetised
    uniformly through its cross-section (``lam_e = lam x_e``; docs/physics.md, section 14):
    it adds ``a_i lam x_i`` to node i's quadratic and the torques beyond edge i to its
    constant.

    Returns the sections (NaN from a node without a root to the clamp), that node, and the
    nodes with two positive roots.
    """
    n_edges = turning.size + 1
    theta = edge_angles(turning, theta0)
    kappa = 2.0 * np.tan(0.5 * turning)
    change = (kappa - 2.0 * np.tan(0.5 * natural)) * (1.0 + 0.25 * kappa**2)
    x = np.full(n_edges + 1, np.nan)
    x[n_edges] = 0.0            # no edge beyond the free end
    beyond = 0.0                # weight of the nodes beyond node i+1
    moment = 0.0                # S_{i+1}: moment of the weight beyond edge i
    magnetic = 0.0              # the magnetic torques beyond edge i
    ambiguous = []
    for i in range(n_edges - 1, 0, -1):
        cos_i = math.cos(theta[i])
        rest = beyond + 0.5 * x[i + 1]
        own = 0.0 if torque is None else torque[i]
        roots = positive_roots(change[i - 1], 0.5 * gamma * cos_i + own,
                               gamma * (cos_i * rest + moment) + magnetic)
        if not roots:
            x[:i + 1] = np.nan
            return x[:n_edges], i, tuple(ambiguous)
        if len(roots) == 2:
            ambiguous.append(i)
        x[i] = roots[-1]
        magnetic += own * x[i]
        beyond = rest + 0.5 * x[i]      # now the weight beyond node i
        moment += cos_i * beyond
    x[0] = x[1]
    return x[:n_edges], None, tuple(ambiguous)


def scene_of_sections(x: np.ndarray) -> Scene:
    """The scene of per-edge sections ``x_e``: ``b_i = x_i^2``, node weights
    ``(x_{k-1} + x_k) / 2`` over the uniform rod's ``w_k`` (1 inside, 1/2 at the free end)."""
    x = np.asarray(x, dtype=float)
    lumped = 0.5 * (np.concatenate(([x[0]], x)) + np.concatenate((x, [0.0])))
    lumped[0] = x[0]
    lumped[-1] *= 2.0
    return Scene(stiffness=tuple(x[1:] ** 2), weight=tuple(lumped))


def sections_of_ratios(ratio: np.ndarray) -> np.ndarray:
    """Per-edge sections ``x_e = rho_e^2`` of the radius ratios ``rho_1 .. rho_{N-2}`` of
    edges 1 to N-2, shape (N-1,): edge 0, in the clamp, takes edge 1's."""
    x = np.asarray(ratio, dtype=float) ** 2
    return np.concatenate(([x[0]], x))


def section_jacobian(eq: Equilibrium, natural: np.ndarray, dl_over_lgb: float,
                     ratio: np.ndarray) -> np.ndarray:
    """Exact Jacobian of the node residuals ``(X_k - Xhat_k) / L`` with respect to the radius
    ratios ``rho_e = r_e / r`` of edges 1 to N-2 (docs/physics.md, section 12), shape
    (2N, N-2), at the stable equilibrium ``eq`` of the scene :func:`scene_of_sections` of
    ``x_e = rho_e^2``.

    The equilibrium ``g_j = tau_j - tau_{j+1} + V_j cos(theta_j) = 0`` (section 10) depends on
    ``rho`` through ``b_i = rho_i^4`` and ``V_j = gamma sum_{k > j} (x_{k-1} + x_k) / 2``, so

        dg_j / drho_e = 4 rho_e^3 (kappa_e - kappabar_e) s_e (delta_je - delta_{j+1,e})
                        + cos(theta_j) gamma rho_e ([e > j] + [e >= j])
        dtheta / drho = -H^{-1} dg / drho,   H = D^T diag(c) D - diag(V_j sin(theta_j)),

    ``c_i = b_i s_i (s_i + (kappa_i - kappabar_i) kappa_i / 2)`` and ``D`` the difference of
    neighbouring edge angles, and ``dX_k / dtheta_j = (-sin(theta_j), cos(theta_j))`` for
    ``j < k``. Edge 0 moves nothing (nodes 0 and 1 are held by the clamp).
    """
    rho = np.asarray(ratio, dtype=float)
    theta = edge_angles(eq.turning, eq.theta0)[1:]           # free edges 1 .. N-2
    kappa = 2.0 * np.tan(0.5 * eq.turning)
    change = kappa - 2.0 * np.tan(0.5 * np.asarray(natural, dtype=float))
    s = 1.0 + 0.25 * kappa**2
    x = rho**2
    gamma = gravity_weight(dl_over_lgb)
    weights = 0.5 * (x + np.concatenate((x[1:], [0.0])))    # W_k, nodes 2 .. N-1
    vertical = gamma * np.cumsum(weights[::-1])[::-1]        # V_j, edges 1 .. N-2
    c = x**2 * s * (s + 0.5 * change * kappa)
    n = rho.size
    d = np.eye(n) - np.eye(n, k=-1)
    hessian = d.T @ (c[:, None] * d) - np.diag(vertical * np.sin(theta))
    bend = 4.0 * rho**3 * change * s
    j, e = np.indices((n, n))
    dv = gamma * rho[None, :] * ((e > j).astype(float) + (e >= j))
    dg = np.diag(bend) - np.diag(bend[1:], k=1) + np.cos(theta)[:, None] * dv
    dtheta = -np.linalg.solve(hessian, dg)
    step = np.stack((-np.sin(theta)[:, None] * dtheta, np.cos(theta)[:, None] * dtheta), axis=1)
    nodes = np.zeros((n + 2, 2, n))
    nodes[2:] = np.cumsum(step, axis=0)
    return nodes.reshape(2 * (n + 2), n) / (n + 1)
