"""Helpers shared by the problem families: seeding, forward targets, certified problems."""

from __future__ import annotations

import zlib
from typing import Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.errors import SolveError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.model.geometry import clamp_angle, edge_lengths, resample_polyline
from rodbench.model.inextensible import solve_static
from rodbench.model.parameters import STANDARD_GRAVITY, dl_over_lgb_from_physical

PAPER_RADIUS = 1e-3
"""Rod radius of the paper's rods, m (paper section 2.1)."""
PAPER_DENSITY = 1000.0
"""Density of the paper's rods, kg/m^3."""
PAPER_DL = 0.01
"""Edge length of the paper's rods, m."""
PAPER_YOUNGS_MODULUS = 1.78e7
"""Young's modulus of the paper's default rod, Pa (dl/L_gb = 0.1639)."""
REACH_TOL = 1e-6
"""Largest node distance (units of dl) at which the forward solve of the true natural shape
counts as reproducing the target; the static solver's tolerance gives 1e-14 to 1e-7."""


def eq21_youngs_moduli(
    n_values: int = 7, e_min: float = 5e7, e_max: float = 5e9
) -> np.ndarray:
    """Paper eq. (21): ``n_values`` Young's moduli uniform in log space, Pa (Fig. 9)."""
    return 10.0 ** np.linspace(np.log10(e_min), np.log10(e_max), n_values)


def rng_for(family: str, instance: str, seed: int) -> np.random.Generator:
    """Generator seeded from ``(family, instance, seed)`` by CRC-32: stable across runs."""
    key = [zlib.crc32(family.encode()), zlib.crc32(instance.encode()), int(seed)]
    return np.random.default_rng(key)


def physical(youngs_modulus: float, dl: float = PAPER_DL) -> dict[str, float]:
    """Physical parameters of a paper rod (r = 1 mm, rho = 1000 kg/m^3) and its dl/L_gb."""
    return {
        "youngs_modulus": youngs_modulus,
        "radius": PAPER_RADIUS,
        "density": PAPER_DENSITY,
        "gravity": STANDARD_GRAVITY,
        "dl": dl,
        "dl_over_lgb": dl_over_lgb_from_physical(youngs_modulus, PAPER_RADIUS, PAPER_DENSITY, dl),
    }


def forward_target(natural: np.ndarray, dl_over_lgb: float, theta0: float = 0.0) -> np.ndarray:
    """Deformed shape (units of dl, node 0 at the origin) of a natural shape under gravity.

    Raises
    ------
    SolveError
        If the static solve does not end at a converged, stable equilibrium.
    """
    eq = solve_static(natural, dl_over_lgb, theta0)
    if not eq.ok:
        raise SolveError(f"forward solve failed (residual {eq.residual:.2g})")
    return eq.xy


def clamp_resample(points: np.ndarray, n_nodes: int) -> np.ndarray:
    """Equally spaced ``n_nodes`` from a measured polyline whose first edge is the clamp.

    ``points[1:]`` is resampled to ``n_nodes - 1`` nodes; node 0 is put one edge back along the
    clamp direction ``points[1] - points[0]`` and moved to the origin, so the clamp angle is
    kept exactly and all edges share one length.
    """
    nodes = resample_polyline(points[1:], n_nodes - 1)
    clamp = points[1] - points[0]
    first = nodes[0] - edge_lengths(nodes).mean() * clamp / np.hypot(*clamp)
    return np.vstack([first, nodes]) - first


def certified_problem(
    family: str,
    instance: str,
    seed: int,
    target: np.ndarray,
    dl_over_lgb: float,
    *,
    tags: dict[str, Any] | None = None,
    **fields: Any,
) -> Problem:
    """A :class:`Problem` whose ``feasible`` flag is the closed-form stability certificate.

    The closed-form natural shape of the target (docs/physics.md, section 4) holds it as an
    equilibrium; the target is feasible exactly when that equilibrium is stable. The
    smallest LDL^T pivot of the certificate is kept in ``tags["closed_form_pivot"]``.

    Where the true natural shape is given, ``tags["truth_deviation"]`` is the largest node
    distance between its forward solve and the clean target (the target itself when there is
    no clean one), and ``tags["reachable"]`` says whether that is within :data:`REACH_TOL`:
    a target can be a stable equilibrium of its natural shape and still not be the one the
    rod reaches under load (several equilibria).
    """
    certificate = natural_from_target(target, dl_over_lgb)
    tags = {**(tags or {}), "closed_form_pivot": certificate.smallest_pivot}
    if fields.get("natural") is not None:
        reference = fields.get("clean_target")
        reference = target if reference is None else reference
        eq = solve_static(fields["natural"], dl_over_lgb, clamp_angle(reference))  # true clamp
        deviation = float(np.hypot(*(eq.xy + reference[0] - reference).T).max())
        tags["truth_deviation"] = deviation
        tags["reachable"] = bool(eq.ok and deviation <= REACH_TOL)
    return Problem(
        family=family,
        instance=instance,
        seed=seed,
        target=target,
        dl_over_lgb=dl_over_lgb,
        feasible=certificate.stable,
        tags=tags,
        **fields,
    )
