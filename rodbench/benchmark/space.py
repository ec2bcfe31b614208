"""The views a solver searches a design space through, and the space a problem is posed in.

The design spaces themselves (``turning``, ``arcs:K``, ``spline:K``, ``thickness``) are the
model's, :mod:`rodbench.model.design_space`; their names are importable from here too.

Every whole-vector solver searches a space unchanged through two views (:class:`SpaceProblem`
and :class:`SpaceObjective`), which :func:`~rodbench.benchmark.solver.run_solver` puts between
the solver and the counted objective: the solver's ``d`` unknowns (``objective.dimension``) in
its box ``[dth_min, dth_max]`` (``objective.bounds``) are the space's ``d`` parameters mapped
affinely onto their bounds, and each evaluation maps them to turning angles and runs one
counted full-rod forward solve.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

from rodbench.benchmark.budget import BudgetExhausted
from rodbench.benchmark.objective import CountedObjective, Objective
from rodbench.benchmark.problem import Problem
from rodbench.defaults import NATURAL_BOX
from rodbench.errors import InputError
from rodbench.model.design_space import (
    FIT_EVALS,
    FIT_EXACT,
    FIT_TOL,
    MAX_TURNING,
    SPACE_KINDS,
    ArcsSpace,
    DesignSpace,
    SplineSpace,
    ThicknessSpace,
    TurningSpace,
    parse_space,
)
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.metrics import node_residuals
from rodbench.model.scene import Scene

__all__ = ["FIT_EVALS", "FIT_EXACT", "FIT_TOL", "MAX_TURNING", "SPACE_KINDS", "ArcsSpace",
           "DesignSpace", "SolverBox", "SpaceObjective", "SpaceProblem", "SplineSpace",
           "ThicknessSpace", "TurningSpace", "parse_space", "space_of"]


def space_of(problem: Problem) -> DesignSpace | None:
    """The design space a problem is posed in (``tags["space"]``), or None; the thickness
    space's given natural shape is ``tags["natural"]`` (straight where it has none)."""
    spec = problem.tags.get("space")
    return None if spec is None else parse_space(spec, problem.n_nodes,
                                                 problem.tags.get("natural"), problem.scene)


# -- the views a solver searches a space through -------------------------------------------
@dataclass(frozen=True)
class SolverBox:
    """The affine map between a solver's box ``[low, high]^d`` and a space's bounds."""

    space: DesignSpace
    low: float = NATURAL_BOX[0]
    high: float = NATURAL_BOX[1]

    def parameters(self, x: np.ndarray) -> np.ndarray:
        """``p = lower + (x - low) / (high - low) (upper - lower)``, clipped to the bounds."""
        t = (np.asarray(x, dtype=float) - self.low) / (self.high - self.low)
        return self.space.clip(self.space.lower + t * (self.space.upper - self.space.lower))

    def coordinates(self, p: np.ndarray) -> np.ndarray:
        """The solver's ``x`` of parameters ``p``: the inverse of :meth:`parameters`."""
        space = self.space
        t = (np.asarray(p, dtype=float) - space.lower) / (space.upper - space.lower)
        return self.low + t * (self.high - self.low)


class SpaceProblem:
    """A :class:`~rodbench.benchmark.problem.Problem` as a solver of the space sees it.

    ``n_nodes`` is ``d + 2`` (a solver learns its ``d`` unknowns from the objective,
    ``objective.dimension``; the node count stays for plug-ins that read it);
    ``target_turning`` is the solver coordinates of the space's fit
    of the target's own turning angles (a solver's "start from the target"). The rest of the
    problem is ``base``.
    """

    def __init__(self, base: Problem, box: SolverBox) -> None:
        self.base, self.box, self.space = base, box, box.space
        self.name, self.family, self.instance = base.name, base.family, base.instance
        self.seed, self.tags, self.dl_over_lgb = base.seed, base.tags, base.dl_over_lgb
        self.n_nodes = box.space.dimension + 2

    @cached_property
    def target_turning(self) -> np.ndarray:
        """Solver coordinates of :meth:`DesignSpace.fit_problem` of the target (the fit of
        its turning angles; in the thickness space its moment balance)."""
        return self.box.coordinates(self.space.fit_problem(self.base))


class SpaceObjective(CountedObjective):
    """The counted objective of a space: solver coordinates -> parameters -> turning angles
    -> one counted full-rod forward solve of ``base`` (in the scene of the parameters where
    the space sets one).

    It shares ``base``'s budget (:attr:`budget`: the counts, the trace and the best turning
    angles are ``base``'s) and keeps the best parameters it evaluated
    (:attr:`best_parameters`); :attr:`best` is their solver coordinates (the former
    ``best_natural``, still read with a :class:`DeprecationWarning`).
    """

    _renamed: ClassVar[Mapping[str, str]] = {"best_natural": "best"}

    def __init__(self, base: Objective, box: SolverBox) -> None:
        if (box.space.designs_scene and not box.space.keeps_scene
                and base.problem.scene is not None):
            raise InputError(f"the {box.space.name} space sets the rod's scene; a problem in a "
                             f"scene of its own ({base.problem.scene.describe()}) cannot be "
                             "posed in it")
        self.base, self.box, self.space = base, box, box.space
        self.budget = base.budget
        self.best_parameters: np.ndarray | None = None
        self._best = math.inf

    @property
    def scene(self) -> Scene | None:
        """The problem's scene (a space that sets the scene sets it per candidate instead)."""
        return self.base.problem.scene

    @property
    def dimension(self) -> int:
        """Number ``d`` of the space's parameters."""
        return self.space.dimension

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The solver's box ``[low, high]^d``, lower and upper bounds."""
        return np.full(self.dimension, self.box.low), np.full(self.dimension, self.box.high)

    @property
    def best(self) -> np.ndarray | None:
        """Solver coordinates of the best parameters (None before the first)."""
        return None if self.best_parameters is None else self.box.coordinates(self.best_parameters)

    def _keep(self, value: float, p: np.ndarray) -> None:
        if value < self._best:
            self._best, self.best_parameters = value, np.array(p, dtype=float)

    def evaluate_parameters(self, p: np.ndarray) -> tuple[Equilibrium, float]:
        """The forward solve of parameters ``p`` and its value (counts one)."""
        p = self.space.clip(p)
        eq, value = self.base.evaluate(self.space.turning(p), self.space.scene(p))
        self._keep(value, p)
        return eq, value

    def __call__(self, x: np.ndarray) -> float:
        """Value of one candidate in solver coordinates (counts one)."""
        return self.evaluate_parameters(self.box.parameters(x))[1]

    def batch(self, x: np.ndarray) -> np.ndarray:
        """Values of P candidates in solver coordinates (counts P; see
        :meth:`Objective.batch` for a budget that ends inside the batch). In a space that
        sets the scene each candidate is its own scene, solved one after the other."""
        if self.space.designs_scene:
            return np.array([self(row) for row in np.atleast_2d(x)])
        ps = np.array([self.box.parameters(row) for row in np.atleast_2d(x)])
        turning = np.array([self.space.turning(p) for p in ps])
        try:
            values = self.base.batch(turning)
        except BudgetExhausted:  # the candidates that fitted were recorded by the base
            best = self.base.best_natural
            for p, row in zip(ps, turning, strict=True):
                if best is not None and np.array_equal(row, best):
                    self._keep(self.base.best_error, p)
            raise
        i = int(np.argmin(values))
        self._keep(float(values[i]), ps[i])
        return values

    def residuals(self, x: np.ndarray) -> np.ndarray:
        """Node residuals ``(X_i - Xhat_i) / L`` of one candidate, shape (2N,) (counts one)."""
        eq, _ = self.evaluate_parameters(self.box.parameters(x))
        return node_residuals(eq.xy, self.base.problem.target)
