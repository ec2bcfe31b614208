"""The edge sample of ``bench branch``: natural shapes that solvers answer where branches part.

Random rods (:func:`rodbench.studies.branch.sample_rods`) rarely sit at the edge of the
stable set; the designs that solvers answer for targets no rod holds, or holds but does not
reach, often do. Three sources, each rod recorded with the solver, problem and seed
it came from:

- ``reference``: the ``natural`` answer of every row of the committed run folders
  ``reports/reference*/results.jsonl`` on the families :data:`EDGE_FAMILIES`, on the
  problem that folder's ``problems.jsonl`` records (its ``dl/L_gb`` and clamp angle);
- ``fresh``: every available solver, seeded with :data:`FRESH_SEED`, on every instance of
  :data:`FRESH_FAMILIES`, with :data:`FRESH_WORK` full-rod solves and :data:`FRESH_TIME`
  seconds each (a solver that stops at the work budget answers the same shape on a rerun;
  one stopped by the clock may not, and the record says which stopped it);
- ``long cma-es``: ``cma-es`` with :data:`SEARCH_EVALS` evaluations (no time limit: a
  rerun answers the same shapes), seeds :data:`SEARCH_SEEDS`, on the soft targets
  :data:`SEARCH_TARGETS` with the clamp tilted up (no rod holds them; the search ends at the
  edge of the stable set).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver, solver_registry
from rodbench.benchmark.suites import get_family
from rodbench.model.geometry import turning_to_xy
from rodbench.runner.store import load_problems, load_rows, problem_id
from rodbench.studies import SampledRod

EDGE_FAMILIES = ("infeasible", "tendril-sweep", "unreached")
"""Families whose answers from the committed run folders join the edge sample."""
REFERENCE_GLOB = "reference*"
"""Run folders, under the reports folder, read for the ``reference`` source."""
FRESH_FAMILIES = ("tendril-sweep", "unreached")
"""Families every available solver is run on for the ``fresh`` source."""
FRESH_WORK = 300.0
"""Work budget (full-rod solves) of each fresh run."""
FRESH_TIME = 2.0
"""Time limit, seconds, of each fresh run (``closest-stable``'s SLSQP stage and the Optuna
samplers otherwise take minutes)."""
FRESH_SEED = 0
"""Seed of every fresh run."""
SEARCH_TARGETS: dict[str, tuple[int, float, float, float]] = {
    **{f"tilted-{theta0:.1f}": (21, 18.0, theta0, 0.0) for theta0 in (0.6, 0.8, 1.0, 1.2, 1.4)},
    "raised-arc": (21, 18.0, 0.3, 0.06),
}
"""Long-search target -> (N, L/L_gb, clamp angle theta0, turning angle at every node): soft
rods 18 L_gb long, straight and pointing up at theta0, or curving up from a clamp at 0.3 rad
(no rod that long holds them)."""
SEARCH_SEEDS = (0, 1, 2)
"""Seeds of the long ``cma-es`` searches."""
SEARCH_EVALS = 10000
"""Forward solves of each long search."""
SEARCH_FAMILY = "edge-search"
"""Family name of the long-search targets (not a registered family)."""


@dataclass(frozen=True)
class EdgeRod:
    """A solver's answer: the rod, and where it came from.

    Attributes
    ----------
    rod : SampledRod
        The natural shape, ``dl / L_gb`` and clamp angle of the problem it was answered on.
    source : str
        ``"reference"``, ``"fresh"`` or ``"long cma-es"``.
    family, problem, solver : str
        The problem's family, its id ``family/instance@seed``, and the solver (with preset).
    seed : int
        The solver's seed.
    origin : str
        The run folder (``reference``) or the budget (``fresh``, ``long cma-es``).
    status : str
        How the solver stopped: ``"done"`` (it returned), ``"budget"`` (a budget ran out), or
        for ``reference`` the row's status.
    """

    rod: SampledRod
    source: str
    family: str
    problem: str
    solver: str
    seed: int
    origin: str
    status: str

    def provenance(self) -> dict:
        """Everything but the arrays, for the report."""
        return {"source": self.source, "family": self.family, "problem": self.problem,
                "solver": self.solver, "seed": self.seed, "origin": self.origin,
                "status": self.status}


def _natural(value: object) -> np.ndarray | None:
    """A row's ``natural`` column (a list or its JSON text) as angles; None unless finite."""
    if value is None:
        return None
    natural = np.asarray(json.loads(value) if isinstance(value, str) else value, dtype=float)
    return natural if natural.ndim == 1 and np.all(np.isfinite(natural)) else None


def reference_rods(reports: str | Path = "reports") -> list[EdgeRod]:
    """The answers on :data:`EDGE_FAMILIES` in the run folders ``reports/reference*``.

    Rows whose ``natural`` is missing or not finite (failed tasks) are left out, and so are
    repeats of the same answer (problem, solver and natural shape) in another folder.
    """
    rods, seen = [], set()
    for folder in sorted(Path(reports).glob(REFERENCE_GLOB)):
        if not (folder / "results.jsonl").is_file():
            continue
        problems = load_problems(folder)
        for row in load_rows(folder):
            natural = _natural(row.get("natural"))
            if row["family"] not in EDGE_FAMILIES or natural is None:
                continue
            key = (row["problem"], row["solver"], natural.tobytes())
            if key in seen:
                continue
            seen.add(key)
            problem = problems[row["problem"]]
            rods.append(EdgeRod(SampledRod(natural, problem.dl_over_lgb, problem.theta0),
                                "reference", row["family"], row["problem"], row["solver"],
                                int(row["seed"]), folder.as_posix(), row["status"]))
    return rods


def available_solvers() -> list[str]:
    """Registered solvers whose packages are installed, by name."""
    return sorted(name for name in solver_registry if solver_registry[name].available())


def _answer(source: str, problem: Problem, solver: str, seed: int, origin: str,
            **budget: float) -> EdgeRod:
    res = run_solver(solver, problem, seed=seed, **budget)
    stopped = res.status if res.status == "done" else f"budget ({res.message.split('; ')[-1]})"
    return EdgeRod(SampledRod(res.natural, problem.dl_over_lgb, problem.theta0), source,
                   problem.family, problem_id(problem), solver, seed, origin, stopped)


def fresh_rods(solvers: list[str] | None = None, work: float = FRESH_WORK,
               seconds: float = FRESH_TIME,
               families: tuple[str, ...] = FRESH_FAMILIES,
               instances: int | None = None) -> Iterator[EdgeRod]:
    """Every solver of ``solvers`` (default: :func:`available_solvers`) on every instance of
    ``families`` (the first ``instances`` of each, if given), seed :data:`FRESH_SEED`, with
    ``work`` full-rod solves and ``seconds`` each."""
    for family in families:
        fam = get_family(family)
        for instance in fam.instances()[:instances]:
            problem = fam.make(instance, 0)
            for solver in solvers or available_solvers():
                yield _answer("fresh", problem, solver, FRESH_SEED,
                              f"budget_work={work:g}, time_limit={seconds:g}",
                              budget_work=work, time_limit=seconds)


def search_problem(name: str) -> Problem:
    """The long-search target ``name`` of :data:`SEARCH_TARGETS` (eq. 11: the same turning
    angle at every node, from the clamp angle)."""
    n_nodes, length_over_lgb, theta0, turning = SEARCH_TARGETS[name]
    target = turning_to_xy(np.full(n_nodes - 2, turning), theta0)
    return Problem(SEARCH_FAMILY, name, 0, target, length_over_lgb / (n_nodes - 1),
                   feasible=False, description=f"soft rod {length_over_lgb:g} L_gb long from a "
                   f"clamp at {math.degrees(theta0):.0f} degrees, turning {turning:g} rad a node")


def search_rods(evals: int = SEARCH_EVALS, seeds: tuple[int, ...] = SEARCH_SEEDS,
                targets: tuple[str, ...] = tuple(SEARCH_TARGETS)) -> Iterator[EdgeRod]:
    """``cma-es`` with ``evals`` forward solves on each target of ``targets``, each seed."""
    for name in targets:
        problem = search_problem(name)
        for seed in seeds:
            yield _answer("long cma-es", problem, "cma-es", seed, f"budget_evals={evals}",
                          budget_evals=evals)


def save_edge_rods(path: str | Path, rods: list[EdgeRod], reference_xy: list[np.ndarray],
                   reached: list[bool]) -> None:
    """Write the edge sample as padded arrays (no pickles needed to read it).

    Keys: ``natural`` (R, max N - 2) and ``reference_xy`` (R, max N, 2), NaN past each rod's
    ``n_nodes``; ``dl_over_lgb``, ``theta0``, ``reference_reached`` (the 4000-step
    continuation reached full load); ``source``, ``family``, ``problem``, ``solver``,
    ``seed``, ``origin``, ``status``.
    """
    size = max(r.rod.n_nodes for r in rods)
    natural = np.full((len(rods), size - 2), np.nan)
    xy = np.full((len(rods), size, 2), np.nan)
    for k, (r, ref) in enumerate(zip(rods, reference_xy, strict=True)):
        natural[k, : r.rod.n_nodes - 2] = r.rod.natural
        xy[k, : r.rod.n_nodes] = ref
    np.savez(path, natural=natural, n_nodes=np.array([r.rod.n_nodes for r in rods]),
             dl_over_lgb=np.array([r.rod.dl_over_lgb for r in rods]),
             theta0=np.array([r.rod.theta0 for r in rods]), reference_xy=xy,
             reference_reached=np.array(reached),
             **{key: np.array([r.provenance()[key] for r in rods])
                for key in ("source", "family", "problem", "solver", "seed", "origin",
                            "status")})
