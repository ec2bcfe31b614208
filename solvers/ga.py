"""``ga``: a real-valued genetic algorithm with DEAP.

A heuristic of the paper's section 5: a population of natural shapes (lists of N - 2 turning
angles) evolves by tournament selection, simulated binary crossover and polynomial mutation
bounded to the box (Deb's operators), with the best individuals kept (elitism). Each
generation's new individuals are one batch of forward solves.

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
from rodbench.benchmark.solver import Solver, register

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


@register
class GeneticAlgorithm(Solver):
    """Generational GA with elitism over ``[dth_min, dth_max]^(N-2)``.

    Parameters
    ----------
    population : int
        Individuals per generation.
    generations : int
        Generations after the initial population.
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
    requires = ("deap",)
    parameters: ClassVar[dict[str, Any]] = {
        "population": 60,
        "generations": 300,
        "cxpb": 0.9,
        "mutpb": 0.3,
        "eta": 20.0,
        "indpb": 0.1,
        "tournament": 3,
        "elite": 2,
        "dth_min": -np.pi / 2,
        "dth_max": np.pi / 2,
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        from deap import algorithms, base, tools

        p = self.params
        m = problem.n_nodes - 2
        low, up = float(p["dth_min"]), float(p["dth_max"])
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

        with seeded_random(int(rng.integers(2**32))):
            population = [
                individual(random.uniform(low, up) for _ in range(m))
                for _ in range(int(p["population"]))
            ]
            evaluate(population)
            for _ in range(int(p["generations"])):
                elite = tools.selBest(population, int(p["elite"]))
                offspring = toolbox.select(population, len(population) - len(elite))
                offspring = algorithms.varAnd(offspring, toolbox, p["cxpb"], p["mutpb"])
                evaluate(offspring)
                population = [toolbox.clone(ind) for ind in elite] + offspring
            best = tools.selBest(population, 1)[0]
        return np.array(best, dtype=float)
