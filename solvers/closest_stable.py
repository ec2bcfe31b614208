"""``closest-stable``: the stable design closest to a target no rod holds, with a margin.

When the closed-form natural shape holds the target (docs/physics.md, section 4) and the loaded rod
reaches it (eq. 7 error at most :data:`EXACT_ERROR`), it is the answer. Otherwise (no rod holds the
target, or the rod loaded from zero gravity reaches another branch) the search runs in three
stages, each ending at a share of the time and of the forward solves still left (:class:`Stage`);
the global stage takes less of the solves than of the time, so that the later ones keep enough:

1. Global: IPOP-CMA-ES (the ``cmaes`` package) over the natural turning angles, from the straight
   rod with a wide step, restarting at random points of the box with twice the population. It
   searches what the forward model reaches, so it finds designs far from the target that a search
   from starts near the target misses (on the soft tendrils of ``tendril-sweep``).
2. Local, in deformed coordinates, where stability is explicit (:mod:`rodbench.inverse.closest`):
   first the straight path from the best design's deformed shape toward the target, as far as the
   forward model still reaches and holds it; then, from several shapes a rod holds, SLSQP finds
   the deformed shape closest to the target (eq. 7) whose smallest Hessian eigenvalue stays above
   a floor, and the closed form turns it into a design. The floor is raised until the design
   holds with the margin; where the forward model does not reach the designed shape, the design
   follows the straight path from the start toward it, as far as the forward model still
   reaches. SLSQP runs no forward solve, so it stops at the stage's deadline. On short rods,
   where the solves rather than the time bind, this stage finds the closest designs.
3. Polish: Levenberg-Marquardt on the node residuals, then CMA-ES with a small step on the
   natural turning angles around the best design, restarted from the best design until the
   budget is spent.

Every design kept holds with the stiffness margin (:mod:`rodbench.inverse.margin`): converged,
stable and close to the same shape with Young's modulus 1% lower and 1% higher (``dl/L_gb``
0.34% higher and 0.33% lower); a candidate of a CMA-ES generation is tested when it is the
closest so far.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import BudgetExhausted, Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import Solver, register
from rodbench.defaults import MARGIN
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.closest import closest_held_shape
from rodbench.inverse.levenberg_marquardt import (
    MAX_NATURAL_TURNING,
    LevenbergMarquardt,
    clip_natural,
)
from rodbench.inverse.margin import MarginCheck, check_margin
from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import error_eq7

GLOBAL_BOX = math.pi / 2
"""Largest natural turning angle of the global search, radians (the box of ``cma-es``)."""
EXACT_ERROR = 1e-9
"""Eq. (7) error at which the closed form's design counts as holding the target itself: a
target that is a stable equilibrium but not the one the loaded rod reaches (another branch)
is searched like one no rod holds, with the closed form as a candidate."""
REACH_TOL = 1e-6
"""Largest node distance (units of dl) at which a forward solve reaches the designed shape."""
PATH_STEPS = 12
"""Bisection steps along the path from a start toward an unreached designed shape."""


@dataclass(frozen=True)
class Design:
    """A natural shape that holds with the margin, its deformed turning angles and its eq. (7)
    error."""

    natural: np.ndarray
    turning: np.ndarray
    error: float


@dataclass(frozen=True)
class Stage:
    """Where a stage of the search ends: a wall time and a count of forward solves.

    Attributes
    ----------
    seconds : float
        Objective's elapsed time at which the stage ends (inf: no time limit).
    evals : float
        Objective's evaluation count at which the stage ends (inf: no evaluation budget).
    """

    seconds: float
    evals: float

    @classmethod
    def share(cls, objective: Objective, time_share: float, evals_share: float) -> Stage:
        """The stage that spends ``time_share`` of the time and ``evals_share`` of the solves
        still left."""
        seconds = evals = math.inf
        if objective.time_limit is not None:
            time_left = max(objective.time_limit - objective.elapsed, 0.0)
            seconds = objective.elapsed + time_share * time_left
        left = objective.evals_left()
        if left is not None:
            evals = objective.n_evals + evals_share * left
        return cls(seconds, evals)

    def over(self, objective: Objective) -> bool:
        """The stage's time or solves are spent."""
        return objective.elapsed >= self.seconds or objective.n_evals >= self.evals

    def deadline(self, objective: Objective) -> float:
        """The stage's end as a ``time.perf_counter()`` value."""
        return time.perf_counter() + (self.seconds - objective.elapsed)


@register
class ClosestStable(Solver):
    """Closest stable design with a stiffness margin: a global search over the natural shape,
    a local one in deformed coordinates.

    Parameters
    ----------
    margin : float
        Relative error of Young's modulus the design must tolerate (default 0.01): the answer
        is converged, stable and within ``margin.SHAPE_TOL`` L of the same shape at
        ``(1 - margin) E`` and ``(1 + margin) E``. 0 asks only for a stable design.
    global_share : tuple of float
        Shares of the time and of the forward solves left that the global stage spends (less
        of the solves: where they bind, on short rods, the local stage needs them more). It
        draws from a child of the solver's generator, so the later stages draw their random
        starts and seeds as they would without it.
    global_sigma : float
        Initial step of the global CMA-ES, radians (0.17 of the box ``[-pi/2, pi/2]``, the
        step of the ``cma-es`` preset tuned for ``reports/reference``).
    global_population : int
        Population of the global CMA-ES's first run.
    local_share : float
        Share of the time and of the solves left after the global stage that the
        deformed-coordinate search spends; the polish has the rest.
    floors : tuple of float
        Stability floors (smallest Hessian eigenvalue, units of EI/dl) tried in turn, lowest
        first, until a design holds with the margin.
    n_random : int
        Random smooth natural shapes whose equilibria are starts, beside the closed form, the
        target's turning angles, the straight rod and constant curvatures of either sign.
    refine_iter : int
        Levenberg-Marquardt iterations of the polish.
    cma_evals : int
        Forward solves of each CMA-ES polish run (0: none), restarted from the answer until the
        budget is spent; on a 3-node rod, of one scan of its one natural angle instead.
    cma_sigma : float
        Initial step of the CMA-ES polish, radians.

    Notes
    -----
    The solver spends its whole budget (evaluations, work or time), stage by stage. Each
    start costs about one forward solve, each floor tried three (the margin test), a path
    bisection up to :data:`PATH_STEPS`; the deformed-coordinate search itself runs no forward
    solve and stops at its stage's deadline, so the time limit holds. When the budget runs out
    the best design that held so far is the answer (the best evaluated candidate need not
    hold with the margin).
    """

    name = "closest-stable"
    family = "gradient"
    requires: ClassVar[tuple[str, ...]] = ("cmaes",)
    parameters: ClassVar[dict[str, Any]] = {
        "margin": MARGIN,
        "floors": (1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2),
        "global_share": (0.8, 0.4),
        "global_sigma": 0.54,
        "global_population": 20,
        "local_share": 0.7,
        "n_random": 4,
        "refine_iter": 20,
        "cma_evals": 10000,
        "cma_sigma": 0.05,
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        self._problem, self._objective = problem, objective
        self._best: Design | None = None
        inverse = natural_from_turning(problem.target_turning, problem.dl_over_lgb, problem.theta0)
        try:
            if inverse.stable:
                self._keep(self._holding(inverse.natural))
                if self._best is not None and self._best.error <= EXACT_ERROR:
                    return self._best.natural
            time_share, evals_share = (float(x) for x in self.params["global_share"])
            self._global(Stage.share(objective, time_share, evals_share), rng.spawn(1)[0])
            local_share = float(self.params["local_share"])
            self._local(Stage.share(objective, local_share, local_share), inverse.natural, rng)
            if self._best is not None:
                self._polish(self._best)
                while self._cma(self._best, rng):
                    pass
        except BudgetExhausted:
            if self._best is None:
                raise
        if self._best is None:
            self.message = "no start reached a design that holds with the margin"
            return np.zeros(problem.n_nodes - 2)
        return self._best.natural

    def _keep(self, design: Design | None) -> None:
        """Make ``design`` the answer when it is closer than the answer so far."""
        if design is not None and (self._best is None or design.error < self._best.error):
            self._best = design

    # -- steps ----------------------------------------------------------------------------
    def _check(self, natural: np.ndarray) -> MarginCheck:
        return check_margin(natural, self._problem.dl_over_lgb, float(self.params["margin"]),
                            self._solve)

    def _solve(self, natural: np.ndarray, dl_over_lgb: float):
        if dl_over_lgb == self._problem.dl_over_lgb:
            return self._objective.equilibrium(natural)
        return self._objective.equilibrium_at(natural, dl_over_lgb)

    def _holding(self, natural: np.ndarray) -> Design | None:
        """``natural`` as a design if it holds with the margin."""
        check = self._check(natural)
        if not check.holds:
            return None
        target = self._problem.target
        return Design(np.asarray(natural, dtype=float), check.nominal.turning,
                      error_eq7(check.nominal.xy + target[0], target))

    def _global(self, stage: Stage, rng: np.random.Generator) -> None:
        """IPOP-CMA-ES over the natural turning angles in ``[-GLOBAL_BOX, GLOBAL_BOX]``.

        The first run starts at the straight rod, each restart (after the package's stopping
        tests) at a random point of the box with twice the population. Candidates are clipped
        to the box and told clipped; each generation's best candidate becomes the answer when
        it is closer and holds with the margin. A 3-node rod is left to :meth:`_scan`.
        """
        import cmaes

        m = self._problem.n_nodes - 2
        population = int(self.params["global_population"])
        mean = np.zeros(m)
        while m > 1 and not stage.over(self._objective):
            optimizer = cmaes.CMA(mean=mean, sigma=float(self.params["global_sigma"]),
                                  population_size=population, seed=int(rng.integers(2**31)))
            while not (optimizer.should_stop() or stage.over(self._objective)):
                candidates = np.clip([optimizer.ask() for _ in range(population)],
                                     -GLOBAL_BOX, GLOBAL_BOX)
                self._generation(optimizer, candidates)
            population *= 2
            mean = rng.uniform(-GLOBAL_BOX, GLOBAL_BOX, m)

    def _generation(self, optimizer: Any, candidates: np.ndarray) -> None:
        """Evaluate and tell one generation; its best becomes the answer if closer and held."""
        values = self._objective.batch(candidates)
        optimizer.tell(list(zip(candidates, values, strict=True)))
        i = int(np.argmin(values))
        if self._best is None or values[i] < self._best.error:
            self._keep(self._holding(candidates[i]))

    def _local(self, stage: Stage, closed_form: np.ndarray, rng: np.random.Generator) -> None:
        """The path from the answer's deformed shape toward the target, then the
        deformed-coordinate search from each start in turn until ``stage`` ends."""
        if self._best is not None:
            self._keep(self._along(self._best.turning, self._problem.target_turning))
        for start in self._starts(closed_form, rng):
            if stage.over(self._objective):
                return
            self._keep(self._design_from(start, stage))

    def _starts(self, closed_form: np.ndarray, rng: np.random.Generator) -> list[np.ndarray]:
        """Deformed turning angles of stable equilibria of a few natural shapes."""
        problem = self._problem
        m = problem.n_nodes - 2
        curvature = 2.0 / problem.n_nodes
        naturals = [closed_form, problem.target_turning, np.zeros(m),
                    np.full(m, curvature), np.full(m, -curvature)]
        for _ in range(int(self.params["n_random"])):
            naturals.append(np.cumsum(rng.normal(0.0, 0.3 / m, m)) + rng.normal(0.0, curvature))
        starts = []
        for natural in naturals:
            eq = self._objective.equilibrium(clip_natural(natural))
            if eq.ok:
                starts.append(eq.turning)
        return starts

    def _design_from(self, start: np.ndarray, stage: Stage) -> Design | None:
        """The design from ``start`` at the lowest floor that the forward model reaches and holds.

        Floors are tried from the middle of ``floors``: down while the design holds, up until
        it does. When no floor's shape is reached and held, the best design along the paths
        from ``start`` toward them. The search stops trying floors when ``stage`` ends, and
        its SLSQP runs stop at the stage's deadline.
        """
        problem = self._problem
        floors = sorted(float(f) for f in self.params["floors"])
        middle = len(floors) // 2
        shapes, found = [], None
        for index in [*range(middle, len(floors)), *range(middle - 1, -1, -1)]:
            if stage.over(self._objective):
                break
            if found is not None and index > middle:
                continue
            shape = closest_held_shape(problem.target, problem.dl_over_lgb, problem.theta0,
                                       start, floors[index], stage.deadline(self._objective))
            design = self._held(shape)
            if design is None:
                shapes.append(shape)
                if found is not None:
                    break
            else:
                found = design if found is None or design.error < found.error else found
                if index >= middle:
                    middle = index
        if found is not None:
            return found
        return min(filter(None, (self._along(start, shape) for shape in shapes)), key=_error,
                   default=None)

    def _held(self, turning: np.ndarray) -> Design | None:
        """The closed-form design of ``turning`` if the forward model reaches it and it holds."""
        problem = self._problem
        natural = natural_from_turning(turning, problem.dl_over_lgb, problem.theta0).natural
        eq = self._objective.equilibrium(natural)
        shape = turning_to_xy(turning, eq.theta0)
        if not (eq.ok and np.max(np.abs(eq.xy - shape)) <= REACH_TOL):
            return None
        return self._holding(natural)

    def _along(self, start: np.ndarray, shape: np.ndarray) -> Design | None:
        """Design of the furthest point from ``start`` toward ``shape`` that holds.

        Bisection on the straight path ``(1 - t) start + t shape`` in deformed coordinates.
        """
        design, low, high = None, 0.0, 1.0
        for _ in range(PATH_STEPS):
            mid = 0.5 * (low + high)
            trial = self._held((1.0 - mid) * start + mid * shape)
            if trial is None:
                high = mid
            else:
                low, design = mid, trial
        return design

    def _polish(self, design: Design) -> None:
        """Levenberg-Marquardt from ``design``; the fit becomes the answer if it holds and is
        closer."""
        lm = LevenbergMarquardt(self._problem, self._objective, int(self.params["refine_iter"]))
        fit = lm.run(lm.evaluate(design.natural, 0.0), 0.0)
        if math.isfinite(fit.cost):
            self._keep(self._holding(fit.natural))

    def _cma(self, design: Design, rng: np.random.Generator) -> bool:
        """CMA-ES on the natural turning angles from ``design``, ``cma_evals`` solves at most;
        each generation's best candidate becomes the answer if closer and held. Returns
        whether a generation ran (the polish restarts from the answer until the budget is
        spent)."""
        import cmaes

        m = design.natural.size
        evals = int(self.params["cma_evals"])
        if evals <= 0:
            return False
        if m == 1:
            self._scan(evals)
            return False
        optimizer = cmaes.CMA(
            mean=design.natural.copy(), sigma=float(self.params["cma_sigma"]),
            bounds=np.tile([-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING], (m, 1)),
            seed=int(rng.integers(2**31)),
        )
        done = 0
        while done + optimizer.population_size <= evals and not optimizer.should_stop():
            candidates = np.array([optimizer.ask() for _ in range(optimizer.population_size)])
            self._generation(optimizer, candidates)
            done += candidates.shape[0]
        return done > 0

    def _scan(self, evals: int) -> None:
        """A 3-node rod has one natural angle: evaluate ``evals`` of them, equally spaced in
        ``[-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING]``; the closest that holds with the margin
        becomes the answer if it
        is closer."""
        grid = np.linspace(-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING, evals)[:, None]
        values = self._objective.batch(grid)
        for i in np.argsort(values):
            if self._best is not None and values[i] >= self._best.error:
                return
            held = self._holding(grid[i])
            if held is not None:
                self._keep(held)
                return


def _error(design: Design) -> float:
    return design.error

