"""``ga``: a real-valued genetic algorithm with DEAP.

A heuristic of the paper's section 5: a population of natural shapes (lists of N - 2 turning
angles) evolves by tournament selection, simulated binary crossover and polynomial mutation
bounded to the box (Deb's operators), with the best individuals kept (elitism). Each
generation's new individuals are one batch of forward solves. The run lasts until the budget is
spent: a population whose best has not improved for ``stall`` generations is replaced by a
fresh random one (a restart), and the best individual ever evaluated is the answer.

DEAP draws from the stdlib ``random`` module; this wrapper seeds it and restores its state.
"""

from __future__ import annotations

import random
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.solvers._box import BOX, box_bounds

FITNESS = "RodbenchFitnessMin"
INDIVIDUAL = "RodbenchIndividual"


@contextmanager
def seeded_random(seed: int) -> Iterator[None]:
    """Seed the stdlib ``random`` module and restore its state afterwards."""
    state = random.getstate()
    random.seed(seed)
    try:
        yield
    finally:
        random.setstate(state)


def _individual_class() -> type:
    """DEAP's list-based individual class (with its fitness class), created once per process."""
    from deap import base, creator

    if not hasattr(creator, FITNESS):
        creator.create(FITNESS, base.Fitness, weights=(-1.0,))
    if not hasattr(creator, INDIVIDUAL):
        creator.create(INDIVIDUAL, list, fitness=getattr(creator, FITNESS))
    return getattr(creator, INDIVIDUAL)


@register_solver
class GeneticAlgorithm(Solver):
    """Generational GA with elitism over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    population : int
        Individuals per generation.
    generations : int or None
        Generations in all, restarts included; ``None``: until the budget is spent.
    stall : int
        Generations without a better best individual after which the population restarts.
    cxpb, mutpb : float
        Probability that a pair is crossed and that an individual is mutated.
    eta : float
        Crowding degree of the crossover and mutation (larger: children nearer the parents).
    indpb : float
        Probability that a mutated individual's angle changes.
    tournament : int
        Tournament size of the selection.
    elite : int
        Best individuals copied unchanged into the next generation.
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    name = "ga"
    family = "heuristic"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    requires = ("deap",)
    parameters: ClassVar[dict[str, Any]] = {
        **BOX,
        "population": 60,
        "generations": None,
        "stall": 100,
        "cxpb": 0.9,
        "mutpb": 0.3,
        "eta": 20.0,
        "indpb": 0.1,
        "tournament": 3,
        "elite": 2,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "population": Range(10, 300, log=True, integer=True),
        "stall": Range(10, 500, log=True, integer=True),
        "cxpb": Range(0.3, 1.0),
        "mutpb": Range(0.05, 1.0),
        "eta": Range(1.0, 100.0, log=True),
        "indpb": Range(0.01, 0.5, log=True),
        "tournament": Range(2, 8, integer=True),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        from deap import algorithms, base, tools

        p = self.params
        m = objective.dimension
        low, up = box_bounds(p)
        individual = _individual_class()
        toolbox = base.Toolbox()
        toolbox.register("mate", tools.cxSimulatedBinaryBounded, eta=p["eta"], low=low, up=up)
        toolbox.register(
            "mutate", tools.mutPolynomialBounded, eta=p["eta"], low=low, up=up, indpb=p["indpb"]
        )
        toolbox.register("select", tools.selTournament, tournsize=int(p["tournament"]))

        def evaluate(individuals: list) -> None:
            fresh = [ind for ind in individuals if not ind.fitness.valid]
            if fresh:
                for ind, value in zip(fresh, objective.batch(np.array(fresh)), strict=True):
                    ind.fitness.values = (float(value),)

        def new_population() -> list:
            population = [
                individual(random.uniform(low, up) for _ in range(m))
                for _ in range(int(p["population"]))
            ]
            evaluate(population)
            return population

        generations = p["generations"]
        with seeded_random(int(rng.integers(2**32))):
            population, stalled, best = new_population(), 0, objective.best_error
            generation = 0
            while not objective.solved and (generations is None or generation < generations):
                elite = tools.selBest(population, int(p["elite"]))
                offspring = toolbox.select(population, len(population) - len(elite))
                offspring = algorithms.varAnd(offspring, toolbox, p["cxpb"], p["mutpb"])
                evaluate(offspring)
                population = [toolbox.clone(ind) for ind in elite] + offspring
                generation += 1
                stalled = 0 if objective.best_error < best else stalled + 1
                best = objective.best_error
                if stalled >= p["stall"]:
                    population, stalled = new_population(), 0
        return objective.best
