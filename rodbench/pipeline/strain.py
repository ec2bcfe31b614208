"""The elastic limit of a design: its loaded rod's largest bending strain, and a design that
exceeds the material's yield strain counted as a miss with its reason.

The last step of :func:`rodbench.pipeline.steps.run_design`: where the rod's radius is known
(a rod's material, or ``radius_over_dl`` given) the result gets ``max_strain``, the largest
``r |kappa - kappabar|`` of its loaded rod (:func:`rodbench.model.metrics.bending_strain`,
a radius profile's radius at each node); where a yield strain is given and the strain exceeds
it, the design is not ``reached`` and the verdict says so, in the words of
:mod:`rodbench.pipeline.verdict`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rodbench.model.metrics import bending_strain
from rodbench.model.scene import Scene
from rodbench.pipeline.contact import ContactRadius
from rodbench.pipeline.result import DesignResult
from rodbench.pipeline.verdict import joined


def radius_at_nodes(radius_over_dl: float, scene: Scene | None, n_nodes: int) -> np.ndarray:
    """The radius over ``dl`` at each interior node: the reference radius times
    ``b_i^(1/4)`` where a scene has a stiffness profile, read as one of radius (``b_i =
    (r_i / r)^4`` of a radius profile, docs/physics.md, section 10)."""
    if scene is None or scene.stiffness is None:
        return np.full(n_nodes - 2, radius_over_dl)
    return radius_over_dl * np.asarray(scene.stiffness, dtype=float) ** 0.25


def strain_sentence(strain: float, yield_strain: float, place: float) -> str:
    """The reason of a rod loaded beyond the elastic limit, ``place`` the arc length of its
    largest strain from the clamp, in the shape's units."""
    return (f"exceeds the elastic limit: strain {strain:.3g} > {yield_strain:.3g} (the loaded "
            f"rod's largest bending strain r |kappa - kappabar|, at {place:.3g} from the clamp "
            "in the shape's units; a thicker or stiffer rod strains less)")


def worst_strain(natural_turning: np.ndarray, turning: np.ndarray,
                 radius_over_dl: np.ndarray) -> tuple[float, int]:
    """The largest :func:`~rodbench.model.metrics.bending_strain` and its node (0 and node 1
    for a rod without interior nodes)."""
    strains = bending_strain(natural_turning, turning, radius_over_dl)
    if strains.size == 0:
        return 0.0, 1
    worst = int(np.argmax(strains))
    return float(strains[worst]), worst + 1


def limit_strain(result: DesignResult, radius: ContactRadius, yield_strain: float | None,
                 scene: Scene | None) -> DesignResult:
    """The design with its ``max_strain`` where the radius is known (else as it is), and a
    miss with its reason where that strain exceeds ``yield_strain``."""
    if not radius.known:
        return result
    dl = result.length / (result.n_nodes - 1)
    strain, node = worst_strain(result.natural_turning, result.deformed_turning,
                                radius_at_nodes(radius.radius / dl, scene, result.n_nodes))
    if yield_strain is None or strain <= yield_strain:
        return replace(result, max_strain=strain)
    reason = strain_sentence(strain, yield_strain, node * dl)
    if result.reached:
        reason += "; the design reaches the target's shape only beyond the elastic limit"
    return replace(result, max_strain=strain, reached=False,
                   verdict=joined(result.verdict, reason,
                                  f"exceeds the elastic limit: strain {strain:.3g} > "
                                  f"{yield_strain:.3g}"))
