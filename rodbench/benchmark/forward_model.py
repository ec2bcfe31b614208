"""The forward model of one problem, and the value of a candidate against its target.

:class:`ForwardModel` picks the forward solve of every evaluation (rodbench's inextensible
static solver or the paper's dynamic DER model), in the problem's scene or another one, and
the solves of the sub-rods from an edge to the free end (paper Fig. 4C) with the target's tail
each is compared with. It counts nothing: the counted
:class:`~rodbench.benchmark.objective.Objective` charges its budget before each solve.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.model._metrics_kernels import distance_sum
from rodbench.model.der import paper_equilibrium, simulate_der
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inextensible import solve_static, solve_static_batch
from rodbench.model.metrics import rod_length
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

PENALTY = 1.0
"""Added to the error of a candidate whose forward solve is not a converged, stable
equilibrium, so that a solver never prefers a shape no rod can hold. Eq. (7) errors of
sensible candidates are well below 1."""

Forward = Callable[[np.ndarray, float, float], Equilibrium]
ForwardBatch = Callable[[np.ndarray, float, float], list[Equilibrium]]
FORWARD_MODELS = ("static", "der")
"""Names of the forward models (the ``model`` keyword of
:class:`~rodbench.benchmark.objective.Objective`)."""


@dataclass(frozen=True)
class SubRod:
    """The sub-rod from edge ``first_edge`` to the free end, clamped along the target's edge.

    Attributes
    ----------
    offset : ndarray, shape (n, 2)
        The target's nodes from ``first_edge`` on, shifted to start at the origin.
    norm : float
        ``n L`` of eq. (7) over them.
    theta0 : float
        Clamp angle of the sub-rod: the target's edge ``first_edge``.
    solve : Forward
        Its forward solve (in a scene, the sub-rod carries the loads beyond its clamp).
    """

    offset: np.ndarray
    norm: float
    theta0: float
    solve: Forward

    @property
    def n_nodes(self) -> int:
        return self.offset.shape[0]

    def value(self, eq: Equilibrium) -> float:
        """Eq. (7) of ``eq`` against the target's tail, plus :data:`PENALTY` where it is not
        converged and stable."""
        error = distance_sum(eq.xy, self.offset) / self.norm
        return error if eq.ok else error + PENALTY


class ForwardModel:
    """The forward model of every evaluation of one problem.

    Parameters
    ----------
    problem : Problem
        The instance: its scene, and the target candidates are compared with.
    name : {"static", "der"}, default "static"
        Rodbench's inextensible static solver
        (:func:`~rodbench.model.inextensible.solve_static`), or the paper's dynamic DER model
        (:func:`~rodbench.model.der.simulate_der`: extensible, relaxed until the free end is
        slower than a threshold), as in the paper's own searches.
    der_options : dict, optional
        Keyword arguments of :func:`~rodbench.model.der.simulate_der` for the DER model
        (``radius_over_dl``, default 0.1, the paper's 1 mm / 1 cm; ``tip_speed_tol``...);
        unused by the static model. With the DER model a relaxation counts as converged and
        stable by the paper's rule alone (:func:`~rodbench.model.der.paper_equilibrium`).

    Attributes
    ----------
    solve, solve_batch : callable
        One and P forward solves ``(natural, dl_over_lgb, theta0)`` in the problem's scene.
    """

    def __init__(self, problem: Problem, name: str = "static",
                 der_options: Mapping[str, Any] | None = None) -> None:
        self.problem = problem
        self.name = name
        self.der_options = dict(der_options or {})
        self.solve, self.solve_batch = forward_solves(name, self.der_options, problem.scene)
        self._norm = problem.n_nodes * rod_length(problem.target)
        self._offset_target = np.ascontiguousarray(problem.target - problem.target[0], dtype=float)
        self._tails: dict[int, SubRod] = {}

    def in_scene(self, scene: Scene) -> Forward:
        """The forward solve of this model in ``scene`` instead of the problem's."""
        return forward_solves(self.name, self.der_options, scene)[0]

    def value(self, eq: Equilibrium) -> float:
        """Eq. (7) against the target (``_norm`` is ``N L``), plus :data:`PENALTY` where the
        solve is not converged and stable.

        ``eq.xy`` comes from the forward model with the target's shape, node 0 at the origin;
        the target is held shifted the same way, so the kernel needs no checks.
        """
        error = distance_sum(eq.xy, self._offset_target) / self._norm
        return error if eq.ok else error + PENALTY

    def subrod(self, first_edge: int) -> SubRod:
        """The sub-rod from edge ``first_edge`` to the free end; built once per edge."""
        if first_edge not in self._tails:
            problem = self.problem
            tail = problem.target[first_edge:]
            d = tail[1] - tail[0]
            solve = self.solve if problem.scene is None else self.in_scene(
                problem.scene.tail(first_edge, problem.n_nodes))
            self._tails[first_edge] = SubRod(np.ascontiguousarray(tail - tail[0], dtype=float),
                                             tail.shape[0] * rod_length(tail),
                                             math.atan2(d[1], d[0]), solve)
        return self._tails[first_edge]


def _scene_solves(scene: Scene) -> tuple[Forward, ForwardBatch]:
    """Single and batch static solves ``(natural, dl_over_lgb, theta0)`` in ``scene``."""

    def solve(natural: np.ndarray, dl_over_lgb: float, theta0: float) -> Equilibrium:
        return solve_scene(natural, dl_over_lgb, theta0, scene)

    def solve_batch(naturals: np.ndarray, dl_over_lgb: float, theta0: float) -> list:
        return [solve(natural, dl_over_lgb, theta0) for natural in naturals]

    return solve, solve_batch


def forward_solves(model: str, der_options: Mapping[str, Any],
                   scene: Scene | None = None) -> tuple[Forward, ForwardBatch]:
    """Single and batch forward solves ``(natural, dl_over_lgb, theta0)`` of ``model``, in
    ``scene`` (None: the default scene, whose static solves are :func:`solve_static`'s; the
    DER model runs every scene, held far ends included)."""
    if model == "static":
        return (solve_static, solve_static_batch) if scene is None else _scene_solves(scene)
    if model == "der":

        def der(natural: np.ndarray, dl_over_lgb: float, theta0: float) -> Equilibrium:
            return paper_equilibrium(simulate_der(natural, dl_over_lgb, theta0, scene=scene,
                                                  **der_options))

        def der_batch(naturals: np.ndarray, dl_over_lgb: float, theta0: float) -> list:
            return [der(natural, dl_over_lgb, theta0) for natural in naturals]

        return der, der_batch
    raise ValueError(f"forward model must be one of {', '.join(FORWARD_MODELS)}, got {model!r}")
