"""The stages of ``closest-stable`` (see :mod:`rodbench.solvers.closest_stable`).

Each stage is a function of the problem, an objective (the share of the budget it may spend),
a random generator, the closest design so far and the solver's settings; it yields designs
that hold with the margin, each closer than the one before and than the design it was given.
It stops when its objective raises :class:`~rodbench.benchmark.objective.BudgetExhausted`.

With the settings' smoothness rule (:mod:`rodbench.inverse.smoothness`), a design is kept only
where it keeps to the rule, "closer" compares the cost ``e + miss_weight d + smooth_weight rho``
(eq. 7 error, largest node distance over ``L`` and roughness), the global search draws its
natural shapes from a B-spline basis and the CMA-ES runs minimise the cost.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, replace
from operator import attrgetter
from typing import Any

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.closest import closest_holding_shape
from rodbench.inverse.ipop_cmaes import Generation, ipop_cmaes
from rodbench.inverse.levenberg_marquardt import (
    MAX_NATURAL_TURNING,
    LevenbergMarquardt,
    clip_natural,
)
from rodbench.inverse.margin import assess_margin
from rodbench.inverse.smoothness import SmoothRule, spline_basis
from rodbench.model.contact import self_contact
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import error_eq7, max_deviation
from rodbench.solvers._box import BOX, box_bounds

REACH_TOL = 1e-6
"""Largest node distance (units of dl) at which a forward solve reaches the designed shape."""
PATH_STEPS = 12
"""Bisection steps along the path from a start toward an unreached designed shape."""
SLSQP_EVALUATIONS_PER_SOLVE = 1
"""Evaluations of the deformed-coordinate search's error (eq. 7 and the smallest eigenvalue,
with gradients) that the local stage may spend per forward solve of its share: one costs
about as much as a solve (1.5 ms against 0.7 ms and 2.6 ms on rods of 40 and 101 nodes), so
under an evaluation or work budget the stage ends in proportion to it, as the others do."""

CONTACT_COST = 1.0
"""Cost added, in a search kept smooth with a ``contact_radius``, to a candidate whose natural
or deformed shape passes through itself: a miss of ``L``, so that the search turns away from
coils before the check refuses them."""


@dataclass(frozen=True)
class MarginDesign:
    """A natural shape that holds with the margin, its deformed turning angles, its eq. (7)
    error, its largest node distance over ``L`` and its cost (:meth:`Settings.cost_of`; the
    error where the search is not kept smooth)."""

    natural: np.ndarray
    turning: np.ndarray
    error: float
    miss: float
    cost: float


@dataclass(frozen=True)
class Settings:
    """The solver's parameters that the stages read (see ``ClosestStable``)."""

    margin: float
    floors: tuple[float, ...]
    global_sigma: float
    global_population: int
    n_random: int
    refine_iter: int
    cma_evals: int
    cma_sigma: float
    smooth: SmoothRule | None
    smooth_weight: float
    smooth_modes: int
    miss_weight: float
    contact_radius: float | None

    @classmethod
    def of(cls, params: Mapping[str, Any], target_turning: np.ndarray) -> Settings:
        """The settings of a solver's parameters; ``floors`` sorted, lowest first; the
        smoothness rule of ``target_turning`` where ``params["smooth"]`` is true."""
        smooth = SmoothRule.of(target_turning) if params["smooth"] else None
        return cls(
            margin=float(params["margin"]),
            floors=tuple(sorted(float(f) for f in params["floors"])),
            global_sigma=float(params["global_sigma"]),
            global_population=int(params["global_population"]),
            n_random=int(params["n_random"]),
            refine_iter=int(params["refine_iter"]),
            cma_evals=int(params["cma_evals"]),
            cma_sigma=float(params["cma_sigma"]),
            smooth=smooth,
            smooth_weight=float(params["smooth_weight"]),
            smooth_modes=int(params["smooth_modes"]),
            miss_weight=float(params["miss_weight"]),
            contact_radius=(None if params["contact_radius"] is None
                            else float(params["contact_radius"])),
        )

    def penalty(self, naturals: np.ndarray) -> np.ndarray:
        """``weight rho`` of each row of ``naturals``, shape (P, m) -> (P,); 0 unless kept
        smooth."""
        naturals = np.atleast_2d(naturals)
        if self.smooth is None:
            return np.zeros(naturals.shape[0])
        return self.smooth_weight * self.smooth.roughness(naturals)

    def cost_of(self, error: float, miss: float, natural: np.ndarray) -> float:
        """The cost of a design: its eq. (7) ``error``, and kept smooth ``miss_weight`` times
        its largest node distance ``miss`` over ``L`` plus :meth:`penalty`."""
        if self.smooth is None:
            return error
        return error + self.miss_weight * miss + float(self.penalty(natural)[0])

    def kept(self, design: MarginDesign | None) -> MarginDesign | None:
        """``design`` with its cost, if it keeps to the rule (itself unless kept smooth)."""
        if design is None or self.smooth is None:
            return design
        if not self.smooth.allows(design.natural):
            return None
        return replace(design, cost=self.cost_of(design.error, design.miss, design.natural))

    def cost(self, objective: Objective) -> Callable[[np.ndarray], np.ndarray]:
        """Costs of a batch of natural shapes, shape (P, m) -> (P,): ``objective.batch``
        (eq. 7, one parallel batch) unless kept smooth, else :meth:`cost_of` from one counted
        solve of each (the miss needs the shape)."""
        if self.smooth is None:
            return objective.batch
        target, theta0 = objective.problem.target, objective.problem.theta0

        def evaluate(naturals: np.ndarray) -> np.ndarray:
            costs = []
            for natural in naturals:
                eq, value = objective.evaluate(natural)
                miss = max_deviation(eq.xy + target[0], target)
                cost = self.cost_of(value, miss, natural)
                if self.contact_radius is not None and touches(natural, eq.xy, theta0,
                                                               self.contact_radius):
                    cost += CONTACT_COST
                costs.append(cost)
            return np.array(costs)
        return evaluate


@dataclass
class Allowance:
    """Evaluations of the error that the deformed-coordinate search may still spend; ``None``:
    no limit but the objective's deadline."""

    left: int | None

    @classmethod
    def of(cls, objective: Objective) -> Allowance:
        """:data:`SLSQP_EVALUATIONS_PER_SOLVE` per full-rod solve ``objective`` has left."""
        solves = objective.budget.evals_left()
        return cls(None if solves is None else SLSQP_EVALUATIONS_PER_SOLVE * solves)

    @property
    def spent(self) -> bool:
        return self.left is not None and self.left <= 0

    def spend(self, evaluations: int) -> None:
        if self.left is not None:
            self.left -= evaluations


def touches(natural: np.ndarray, deformed: np.ndarray, theta0: float, radius: float) -> bool:
    """The natural shape (turning angles ``natural`` from the clamp at ``theta0``) or the
    ``deformed`` nodes pass through themselves at ``radius`` (units of ``dl``)."""
    shape = turning_to_xy(natural, theta0)
    return self_contact(shape, radius).found or self_contact(deformed, radius).found


def closer(design: MarginDesign | None, best: MarginDesign | None) -> bool:
    """``design`` exists and costs less than ``best`` (or there is no best)."""
    return design is not None and (best is None or design.cost < best.cost)


@dataclass(frozen=True)
class DesignCheck:
    """Turns candidates into designs that hold with the margin, through one objective; with
    ``settings`` whose rule is set, only candidates that keep to it (tested before any
    solve)."""

    problem: Problem
    objective: Objective
    margin: float
    settings: Settings | None = None

    def _smooth(self, natural: np.ndarray) -> bool:
        rule = None if self.settings is None else self.settings.smooth
        return rule is None or rule.allows(natural)

    def _touches(self, natural: np.ndarray, deformed: np.ndarray) -> bool:
        """The natural or the deformed shape passes through itself at the settings'
        ``contact_radius`` (never where there is none)."""
        radius = None if self.settings is None else self.settings.contact_radius
        return radius is not None and touches(natural, deformed, self.problem.theta0, radius)

    def _solve(self, natural: np.ndarray, dl_over_lgb: float) -> Equilibrium:
        if dl_over_lgb == self.problem.dl_over_lgb:
            return self.objective.equilibrium(natural)
        return self.objective.equilibrium_at(natural, dl_over_lgb)

    def if_holds(self, natural: np.ndarray) -> MarginDesign | None:
        """``natural`` as a design if it holds with the margin (three solves) and, with the
        settings' ``contact_radius``, neither shape passes through itself."""
        if not self._smooth(natural):
            return None
        check = assess_margin(natural, self.problem.dl_over_lgb, self.margin, self._solve)
        if not check.holds or self._touches(natural, check.nominal.xy):
            return None
        target = self.problem.target
        natural = np.asarray(natural, dtype=float)
        xy = check.nominal.xy + target[0]
        error, miss = error_eq7(xy, target), max_deviation(xy, target)
        cost = error if self.settings is None else self.settings.cost_of(error, miss, natural)
        return MarginDesign(natural, check.nominal.turning, error, miss, cost)

    def if_reached(self, turning: np.ndarray) -> MarginDesign | None:
        """The closed-form design of the deformed ``turning`` if the forward model reaches it
        (within :data:`REACH_TOL`) and it holds with the margin."""
        problem = self.problem
        natural = natural_from_turning(turning, problem.dl_over_lgb, problem.theta0).natural
        if not self._smooth(natural):
            return None
        eq = self.objective.equilibrium(natural)
        shape = turning_to_xy(turning, eq.theta0)
        if not (eq.ok and np.max(np.abs(eq.xy - shape)) <= REACH_TOL):
            return None
        return self.if_holds(natural)

    def furthest_along(self, start: np.ndarray, shape: np.ndarray) -> MarginDesign | None:
        """MarginDesign of the furthest point from ``start`` toward ``shape`` that is reached and
        holds: :data:`PATH_STEPS` bisection steps on the straight path
        ``(1 - t) start + t shape`` in deformed coordinates."""
        design, low, high = None, 0.0, 1.0
        for _ in range(PATH_STEPS):
            mid = 0.5 * (low + high)
            trial = self.if_reached((1.0 - mid) * start + mid * shape)
            if trial is None:
                high = mid
            else:
                low, design = mid, trial
        return design


def _closer_generations(generations: Iterable[Generation], check: DesignCheck,
                        best: MarginDesign | None) -> Iterator[MarginDesign]:
    """Each generation's best candidate, as a design, when it is closer than the closest so
    far and holds with the margin (only then is the margin tested)."""
    for generation in generations:
        i = int(np.argmin(generation.values))
        if best is None or generation.values[i] < best.cost:
            design = check.if_holds(generation.candidates[i])
            if closer(design, best):
                best = design
                yield design


def global_search(problem: Problem, objective: Objective, rng: np.random.Generator,
                  best: MarginDesign | None, settings: Settings) -> Iterator[MarginDesign]:
    """Stage 1: IPOP-CMA-ES over the natural turning angles in the box :data:`BOX`.

    The first run starts at the straight rod with ``global_population``, each restart at a
    random point of the box with twice the population; candidates are clipped to the box and
    told clipped. Kept smooth, the search runs over the ``smooth_modes`` coefficients of
    :func:`~rodbench.inverse.smoothness.spline_basis` in the same box (a spline of them lies
    in it) and minimises the cost. A 3-node rod is left to the polish's scan.
    """
    m = objective.dimension
    if m < 2:
        return
    basis = np.eye(m) if settings.smooth is None else spline_basis(m, settings.smooth_modes)
    cost = settings.cost(objective)
    generations = ipop_cmaes(lambda coefficients: cost(coefficients @ basis.T),
                             np.zeros(basis.shape[1]), settings.global_sigma, rng,
                             box_bounds(BOX), sample_in_box=False,
                             population=settings.global_population)
    naturals = (Generation(g.candidates @ basis.T, g.values) for g in generations)
    yield from _closer_generations(naturals, DesignCheck(problem, objective, settings.margin,
                                                         settings), best)


def local_search(problem: Problem, objective: Objective, rng: np.random.Generator,
                 best: MarginDesign | None, settings: Settings,
                 closed_form: np.ndarray) -> Iterator[MarginDesign]:
    """Stage 2: the path from the best design's deformed shape toward the target, then the
    deformed-coordinate search from each start in turn until ``objective`` is spent, or the
    search's :class:`Allowance` (fixed from the solves ``objective`` has at the start).

    The random starts are drawn first, so the generator's later draws do not depend on where
    the stage ends.
    """
    check = DesignCheck(problem, objective, settings.margin, settings)
    allowance = Allowance.of(objective)
    naturals = _start_naturals(problem, objective.dimension, closed_form, settings.n_random,
                               rng)
    if best is not None:
        design = check.furthest_along(best.turning, problem.target_turning)
        if closer(design, best):
            best = design
            yield design
    for start in _starts(objective, naturals):
        if objective.budget.spent or allowance.spent:
            return
        design = _design_from(check, start, settings.floors, allowance)
        if closer(design, best):
            best = design
            yield design


def _start_naturals(problem: Problem, m: int, closed_form: np.ndarray, n_random: int,
                    rng: np.random.Generator) -> list[np.ndarray]:
    """Natural shapes whose equilibria start the local search: the closed form, the target's
    turning angles, the straight rod, constant curvatures ``+-2/N`` and ``n_random`` random
    smooth shapes, each of ``m`` angles."""
    curvature = 2.0 / problem.n_nodes
    naturals = [closed_form, problem.target_turning, np.zeros(m),
                np.full(m, curvature), np.full(m, -curvature)]
    for _ in range(n_random):
        naturals.append(np.cumsum(rng.normal(0.0, 0.3 / m, m)) + rng.normal(0.0, curvature))
    return naturals


def _starts(objective: Objective, naturals: list[np.ndarray]) -> list[np.ndarray]:
    """Deformed turning angles of the stable equilibria of ``naturals`` (clipped)."""
    starts = []
    for natural in naturals:
        eq = objective.equilibrium(clip_natural(natural))
        if eq.ok:
            starts.append(eq.turning)
    return starts


def _design_from(check: DesignCheck, start: np.ndarray, floors: tuple[float, ...],
                 allowance: Allowance) -> MarginDesign | None:
    """The design from ``start`` at the lowest floor that the forward model reaches and holds.

    Floors are tried from the middle of ``floors``: down while the design holds, up until
    it does. When no floor's shape is reached and held, the best design along the paths
    from ``start`` toward them. The search stops trying floors when the objective or the
    ``allowance`` is spent; its SLSQP runs stop at the objective's deadline and at the
    allowance's end, and are charged to it.
    """
    problem, objective = check.problem, check.objective
    middle = len(floors) // 2
    shapes, found = [], None
    for index in [*range(middle, len(floors)), *range(middle - 1, -1, -1)]:
        if objective.budget.spent or allowance.spent:
            break
        if found is not None and index > middle:
            continue
        holding = closest_holding_shape(problem.target, problem.dl_over_lgb, problem.theta0,
                                        start, floors[index], objective.budget.deadline,
                                        allowance.left)
        allowance.spend(holding.evaluations)
        shape = holding.turning
        design = check.if_reached(shape)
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
    return min(filter(None, (check.furthest_along(start, shape) for shape in shapes)),
               key=attrgetter("error"), default=None)


def polish(problem: Problem, objective: Objective, rng: np.random.Generator,
           best: MarginDesign, settings: Settings) -> Iterator[MarginDesign]:
    """Stage 3: Levenberg-Marquardt on the node residuals from ``best``, then CMA-ES with the
    step ``cma_sigma`` around the closest design, ``cma_evals`` solves a run, restarted from
    the closest design with the same population until the budget is spent (on a 3-node rod
    one scan of its natural angle instead). Kept smooth, Levenberg-Marquardt penalises the
    second differences with ``alpha = weight^2 N / (N - 4)`` (:func:`lm_alpha`) and the CMA-ES
    minimises the cost."""
    check = DesignCheck(problem, objective, settings.margin, settings)
    lm = LevenbergMarquardt(objective, problem.target, problem.dl_over_lgb,
                            settings.refine_iter)
    alpha = lm_alpha(settings, problem.n_nodes)
    fit = lm.run(lm.evaluate(best.natural, alpha), alpha)
    if math.isfinite(fit.cost):
        design = check.if_holds(fit.natural)
        if closer(design, best):
            best = design
            yield design
    if settings.cma_evals <= 0:
        return
    if best.natural.size == 1:
        design = _scan(check, settings.cma_evals, best)
        if closer(design, best):
            yield design
        return
    generations = ipop_cmaes(settings.cost(objective), best.natural.copy(), settings.cma_sigma,
                             rng, (-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING), inc_popsize=1.0,
                             restart_mean=lambda: best.natural.copy(),
                             run_evals=settings.cma_evals)
    for design in _closer_generations(generations, check, best):
        best = design  # the next restart starts here
        yield design


def lm_alpha(settings: Settings, n_nodes: int) -> float:
    """Weight of ``||D2 x||^2`` in the polish's Levenberg-Marquardt: 0 unless kept smooth, else
    ``weight^2 N / (N - 4)``, at which ``||r||^2 + alpha ||D2 x||^2`` is ``N (e^2 +
    (weight rho)^2)`` for node distances all alike (``||r||^2 = N e^2``; ``rho`` unweighted)."""
    if settings.smooth is None or n_nodes < 5:
        return 0.0
    return settings.smooth_weight**2 * n_nodes / (n_nodes - 4)


def _scan(check: DesignCheck, evals: int, best: MarginDesign) -> MarginDesign | None:
    """A 3-node rod has one natural angle: ``evals`` of them equally spaced in
    ``[-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING]``, evaluated in one batch; the closest that
    holds with the margin, if it is closer than ``best``."""
    grid = np.linspace(-MAX_NATURAL_TURNING, MAX_NATURAL_TURNING, evals)[:, None]
    values = check.objective.batch(grid)
    for i in np.argsort(values):
        if values[i] >= best.cost:
            return None
        design = check.if_holds(grid[i])
        if design is not None:
            return design
    return None
