"""``bottom-up``: the paper's bottom-up design method with its seeded grid search (Algorithm 1).

Qin, Zhu, Huang (2022), section 3. The natural turning angles are found one at a time from the
free end: step ``s`` designs the sub-rod made of the last ``s + 1`` edges, clamped along the
target's edge at its first node (paper Fig. 4C), with the ``s - 1`` angles found before held
fixed (eq. 13). Only that sub-rod is simulated. Each one-angle search is Algorithm 1. A sub-rod
solve of n nodes costs n / N of a full solve in a work budget (``--budget-work``).

So that the anytime trace shows a sweep's progress, ``checkpoints`` times a sweep the partial
design (the angles found so far, zero for the rest) is evaluated as a whole rod, which costs
that many full solves a sweep (0.4% of a 101-node sweep at the default 10).

The paper runs one sweep. Here a sweep whose whole rod misses ``e_tol`` is followed, while
budget is left, by another with ten times less asked of each sub-rod and twice the grid
points (a restart that can only refine), and the best whole rod of all sweeps is the answer.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, register_solver
from rodbench.solvers._box import BOX, box_bounds


@register_solver
class BottomUp(Solver):
    """Bottom-up design, one natural turning angle per step, free end first.

    Parameters
    ----------
    n_seed : int
        ``N_seed``, grid points per iteration of the range search (paper: 30).
    k_r : float
        Range factor: the next range is the interval of the two best angles widened by
        ``k_r`` times its width on each side (paper: 0.5).
    e_tol : float
        Eq. (7) error of the sub-rod below which a search stops; also the error of the whole
        rod at which the run ends.
    iter_lim : int
        Largest number of range iterations per angle.
    dth_min, dth_max : float
        Bounds ``[lb, ub]`` of every natural turning angle.
    rank_guess : bool
        Also rank the random guess, by its ``e(0)``, with each grid (see Notes).
    sweeps : int or None
        Sweeps from the free end; ``None``: as many as the budget allows (see above).
    checkpoints : int
        Whole-rod evaluations of the partial design per sweep, for the anytime trace (0: none,
        the paper's sweep exactly).

    Notes
    -----
    One search (Algorithm 1): a random angle in ``[dth_min, dth_max]`` gives ``e(0)``; each
    iteration evaluates ``N_seed`` equally spaced angles over the current range, sorts them by
    their errors, and shrinks the range to the two best widened by ``k_r``, until the best
    error is below ``e_tol``, ``iter_lim`` iterations are done, or the range stops changing.
    With adjacent best grid points a range shrinks by ``(N_seed - 1) / 2`` per iteration, and
    a minimum of an error that is locally symmetric about it stays bracketed, so each search
    reaches ``e_tol``. The algorithm's listing is ambiguous here: it sorts
    ``e = [e(0), e(1), ..., e(N_seed)]`` but takes the two best angles from the sorted
    ``N_seed``-vector of grid angles. ``rank_guess=True`` ranks the guess too; a guess that
    ranks second, on the same side of the minimum as the best grid point, can then leave the
    minimum outside the next range, and the later angles only partly make up for it: eq. (7)
    errors of 1e-5 to 3e-4 on the exact static model, seed-dependent, where the default
    reaches 1e-12 to 1e-10. The last step is the whole rod and goes through the full-rod objective.

    It runs the model only through the objective, whose sub-rods carry the loads beyond their
    clamps, so it designs for every clamped-free scene (docs/physics.md, section 10).
    """

    name = "bottom-up"
    family = "bottom-up"
    scenes = ("default", "clamped-free")
    parameters: ClassVar[dict[str, Any]] = {
        **BOX,
        "n_seed": 30,
        "k_r": 0.5,
        "e_tol": 1e-12,
        "iter_lim": 30,
        "rank_guess": False,
        "sweeps": None,
        "checkpoints": 10,
    }
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "n_seed": Range(5, 60, integer=True),
        "k_r": Range(0.1, 2.0),
        "iter_lim": Range(3, 60, integer=True),
    }

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        p = self.params
        sweeps, sweep = p["sweeps"], 0
        n_seed, e_tol = int(p["n_seed"]), float(p["e_tol"])
        while sweeps is None or sweep < sweeps:
            self._sweep(problem, objective, rng, n_seed, e_tol)
            sweep += 1
            if objective.best_error <= p["e_tol"]:
                break
            n_seed, e_tol = 2 * n_seed, e_tol / 10.0
        return objective.best

    def _sweep(
        self,
        problem: Problem,
        objective: Objective,
        rng: np.random.Generator,
        n_seed: int,
        e_tol: float,
    ) -> None:
        """One sweep from the free end (the paper's method) with a grid and a tolerance; its
        last step evaluates the whole rod, which the objective keeps if it is the best."""
        m = objective.dimension
        natural = np.zeros(m)
        count = int(self.params["checkpoints"])
        marks = set(np.linspace(m - 1, 0, count + 1, endpoint=False).astype(int)[1:])
        for first_edge in range(m - 1, -1, -1):
            if first_edge in marks and first_edge > 0:
                objective(natural)
            tail = natural[first_edge + 1 :]

            def errors(angles: np.ndarray, tail=tail, first_edge=first_edge) -> np.ndarray:
                candidates = np.column_stack(
                    (angles, np.broadcast_to(tail, (angles.size, tail.size)))
                )
                if first_edge == 0:
                    return objective.batch(candidates)
                return np.array([objective.subrod(c, first_edge) for c in candidates])

            natural[first_edge] = self._search(errors, rng, n_seed, e_tol)

    def _search(
        self,
        errors: Callable[[np.ndarray], np.ndarray],
        rng: np.random.Generator,
        n_seed: int,
        e_tol: float,
    ) -> float:
        """Algorithm 1: the angle of least sub-rod error by the shrinking seeded grid."""
        p = self.params
        lb, ub = box_bounds(p)
        guess = np.array([rng.uniform(lb, ub)])
        guess_error = errors(guess)
        best, best_error = float(guess[0]), float(guess_error[0])
        low, high = lb, ub
        last_pair: tuple[float, float] | None = None
        iteration = 1
        while best_error > e_tol and iteration <= p["iter_lim"]:
            angles = np.linspace(low, high, n_seed)
            values = errors(angles)
            if p["rank_guess"]:
                angles = np.concatenate((guess, angles))
                values = np.concatenate((guess_error, values))
            order = np.argsort(values, kind="stable")
            best, best_error = float(angles[order[0]]), float(values[order[0]])
            pair = (min(best, angles[order[1]]), max(best, angles[order[1]]))
            width = pair[1] - pair[0]
            if not width > 0 or pair == last_pair:
                break
            low = max(pair[0] - width * p["k_r"], lb)
            high = min(pair[1] + width * p["k_r"], ub)
            last_pair = pair
            iteration += 1
        return best
