"""``mismatch``: targets made by another model than the one solvers design with.

Solvers design with the inextensible static model
(:func:`rodbench.model.inextensible.solve_static`); these targets come from

- ``der-*``: the paper's extensible, dynamic DER model
  (:func:`rodbench.model.der.simulate_der`) of a random smooth natural rod. ``der-paper`` has the
  paper's r/dl = 0.1 (dl/L_gb = 0.1, N = 41); ``der-soft`` dl/L_gb = 0.3; ``der-thick`` r/dl = 0.5,
  so stretching matters more.
- ``elastica-*``: the continuum elastica of a straight cantilever (:mod:`rodbench.model.elastica`,
  docs/physics.md, section 5) at load q = 1, 25 and 39.24, solved on a fine mesh and resampled
  to N nodes.
  The discrete model converges to it at first order in dl, so its design differs from straight.

The DER rod's edges stretch a little and the elastica is a smooth curve, so each is resampled
to N equally spaced nodes (:func:`rodbench.model.geometry.resample_polyline`; for DER keeping the
clamped first edge's direction) and scaled to unit spacing. The elastica's first chord points
slightly below its clamp tangent, and the target's clamp angle is that chord's. ``natural`` is
the natural shape the other model was given; its static solve is close to the target but not
equal to it (``tags["truth_deviation"]``).
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.errors import SolveError
from rodbench.model.elastica import cantilever_elastica
from rodbench.model.geometry import edge_lengths, resample_polyline
from rodbench.problems._common import certified_problem, clamp_resample, random_natural, rng_for

FAMILY = "mismatch"
ELASTICA_SAMPLES = 16
"""Points per edge at which the elastica is sampled before resampling."""
ELASTICA_TOL = 1e-8
"""``solve_bvp`` tolerance: positions to about 1e-8 L, several times faster than 1e-10."""

DER = {
    "der-paper": (41, 0.1, 0.1, "DER rod, r/dl = 0.1 (the paper's)"),
    "der-soft": (41, 0.3, 0.1, "soft DER rod, dl/L_gb = 0.3"),
    "der-thick": (41, 0.1, 0.5, "thick DER rod, r/dl = 0.5"),
}
"""Instance -> (N, dl/L_gb, r/dl, description)."""
ELASTICA = {"elastica-q1": (31, 1.0), "elastica-q25": (41, 25.0), "elastica-q39": (61, 39.24)}
"""Instance -> (N, q = rho A g L^3 / EI)."""


def _unit_spacing(nodes: np.ndarray) -> np.ndarray:
    return (nodes - nodes[0]) / edge_lengths(nodes).mean()


def _der(instance: str, seed: int) -> Problem:
    from rodbench.model.der import simulate_der

    n_nodes, dl_over_lgb, radius_over_dl, description = DER[instance]
    natural = random_natural(rng_for(FAMILY, instance, seed), n_nodes)
    eq = simulate_der(natural, dl_over_lgb, radius_over_dl=radius_over_dl)
    if not eq.ok:
        raise SolveError(f"{FAMILY}/{instance}: the DER relaxation did not come to rest")
    return certified_problem(
        FAMILY, instance, seed, _unit_spacing(clamp_resample(eq.xy, n_nodes)), dl_over_lgb,
        natural=natural, description=description,
        tags={"model": "der", "radius_over_dl": radius_over_dl,
              "max_strain": eq.info.get("max_strain")},
    )


def _elastica(instance: str, seed: int) -> Problem:
    n_nodes, q = ELASTICA[instance]
    solution = cantilever_elastica(q, tol=ELASTICA_TOL)
    polyline = solution.at(np.linspace(0.0, 1.0, ELASTICA_SAMPLES * (n_nodes - 1) + 1))
    return certified_problem(
        FAMILY, instance, seed, _unit_spacing(resample_polyline(polyline, n_nodes)),
        (2.0 * q) ** (1.0 / 3.0) / (n_nodes - 1),
        natural=np.zeros(n_nodes - 2),
        description=f"continuum elastica of a straight cantilever, q = {q:g}",
        tags={"model": "elastica", "q": q},
    )


@register_family
class Mismatch(ProblemFamily):
    """``mismatch``: targets made by another model than the one solvers design with."""

    name = FAMILY
    description = 'targets made by another model than the one solvers design with.'

    def instances(self) -> list[str]:
        return list(DER) + list(ELASTICA)

    def build(self, instance: str, seed: int) -> Problem:
        """Instance ``instance``; DER instances draw their natural shape with ``seed``."""
        if instance in DER:
            return _der(instance, seed)
        return _elastica(instance, seed)
