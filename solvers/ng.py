"""``ng:NAME``: any optimiser of Nevergrad's registry, ``nevergrad.optimizers.registry``.

``ng:NGOpt`` (Nevergrad's wizard, which picks an optimiser from the dimension, budget and
number of workers), ``ng:TwoPointsDE``, ``ng:PSO`` and every other name of that registry search
the box of natural turning angles, ``[dth_min, dth_max]^(N-2)``, through Nevergrad's ask/tell
interface. Nevergrad is told the budget (the full-rod solves the task's work or evaluation
budget allows, none where only time bounds the task) and the number of workers; each round
asks ``num_workers`` candidates, evaluates them as one batch of forward solves
(:meth:`~rodbench.benchmark.objective.Objective.batch`) and tells their values back, until the
budget is spent or the target is solved. The answer is the best shape evaluated.

The names are built on first use (the namespace ``ng``, see
:meth:`rodbench.benchmark.registry.Registry.register_namespace`), so Nevergrad is imported only
by a run that uses it. Nevergrad is an optional extra: ``pip install -e ".[nevergrad]"``.
An exception raised inside Nevergrad is re-raised as :class:`NevergradError`, one sentence
with the optimiser, Nevergrad's version and the library's own message, so the task fails with
that sentence and the run goes on.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from typing import Any, ClassVar, TypeVar

import numpy as np

from rodbench.benchmark.objective import BudgetExhausted, Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.solver import Solver, solver_registry
from rodbench.errors import InputError
from rodbench.solvers._box import BOX, box_bounds

INSTALL = ('the ng: solvers need Nevergrad, which is not installed: pip install -e '
           '".[nevergrad]" in a rodbench checkout, or pip install nevergrad')
"""The one sentence an ``ng:`` name gets where Nevergrad is missing."""

NAMES_HINT = ('python -c "import nevergrad; print(sorted(nevergrad.optimizers.registry))"')
"""The command that prints every name an ``ng:`` solver accepts."""

R = TypeVar("R")


class NevergradError(RuntimeError):
    """An exception raised inside Nevergrad, as one sentence that names the optimiser."""


class Nevergrad(Solver):
    """One optimiser of ``nevergrad.optimizers.registry`` over the box, batch by batch.

    ``ng`` stands for the namespace; ``ng:NAME`` is the subclass whose :attr:`optimizer` is
    ``NAME``.

    Parameters
    ----------
    num_workers : int
        Candidates asked per round and evaluated as one batch; Nevergrad is told it as its
        number of workers (its wizard ``NGOpt`` picks a parallel optimiser above 1).
    dth_min, dth_max : float
        Box of the natural turning angles.
    """

    name = "ng"
    family = "heuristic"
    scenes = ("default", "clamped-free", "clamped-clamped", "clamped-pinned")
    requires = ("nevergrad",)
    parameters: ClassVar[dict[str, Any]] = {**BOX, "num_workers": 4}
    search_space: ClassVar[dict[str, Range | Choice]] = {
        "num_workers": Range(1, 64, log=True, integer=True),
    }
    optimizer: ClassVar[str] = ""
    """Name of the optimiser in ``nevergrad.optimizers.registry``."""
    names: ClassVar[str] = ("any optimiser of nevergrad.optimizers.registry (ng:NGOpt, "
                            f"ng:TwoPointsDE, ng:PSO...); print the names: {NAMES_HINT}")
    """What the namespace holds and how to see its names, for ``rodbench list solvers``."""

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray:
        import nevergrad

        if not self.optimizer:
            raise InputError(f"name a Nevergrad optimiser, ng:NAME; the names: {NAMES_HINT}")
        workers = int(self.params["num_workers"])
        if workers < 1:
            raise ValueError(f"num_workers must be at least 1, got {workers}")
        self.message = f"nevergrad {nevergrad.__version__} {self.optimizer}"
        optimizer = self._library(self._make, nevergrad, problem, objective, rng, workers)
        while not objective.solved:
            asked = self._library(lambda: [optimizer.ask() for _ in range(workers)])
            self._note_choice(optimizer)
            values = objective.batch(np.array([c.value for c in asked]))
            self._library(self._tell, optimizer, asked, values)
        return objective.best

    def _make(self, nevergrad: Any, problem: Problem, objective: Objective,
              rng: np.random.Generator, workers: int) -> Any:
        """The optimiser on the box, seeded from ``rng``, told the budget and the workers."""
        low, high = box_bounds(self.params)
        m = objective.dimension
        space = nevergrad.p.Array(init=np.clip(np.zeros(m), low, high), lower=low, upper=high)
        space.random_state = np.random.RandomState(int(rng.integers(2**32)))
        return nevergrad.optimizers.registry[self.optimizer](
            parametrization=space, budget=objective.budget.evals_left(), num_workers=workers)

    @staticmethod
    def _tell(optimizer: Any, asked: list[Any], values: np.ndarray) -> None:
        for candidate, value in zip(asked, values, strict=True):
            optimizer.tell(candidate, float(value))

    def _library(self, step: Callable[..., R], *args: Any) -> R:
        """Run one call into Nevergrad; its exceptions become :class:`NevergradError`."""
        try:
            return step(*args)
        except BudgetExhausted:
            raise
        except Exception as exc:
            raise NevergradError(
                f"{self.message} failed inside Nevergrad: {type(exc).__name__}: {exc}"
            ) from exc

    def _note_choice(self, optimizer: Any) -> None:
        """Add the optimiser a wizard (``NGOpt``...) chose, once it has chosen, to the message."""
        chosen = str(getattr(optimizer, "_info", dict)().get("sub-optim", ""))
        if chosen and "(chose" not in self.message:
            self.message += f" (chose {chosen.partition('(')[0]})"


def nevergrad_solver(name: str) -> type[Nevergrad]:
    """The solver class ``ng:NAME`` for optimiser ``name`` of Nevergrad's registry.

    Raises
    ------
    InputError
        Where Nevergrad is not installed (:data:`INSTALL`).
    KeyError
        For a name Nevergrad's registry does not hold.
    """
    if importlib.util.find_spec("nevergrad") is None:
        raise InputError(INSTALL)
    import nevergrad

    if name not in nevergrad.optimizers.registry:
        raise KeyError(f"Nevergrad has no optimiser named {name!r}; the names: {NAMES_HINT}")
    doc = f"``ng:{name}``: Nevergrad's ``{name}`` over the box, see :class:`Nevergrad`."
    return type(f"Nevergrad_{name}", (Nevergrad,),
                {"name": f"ng:{name}", "optimizer": name, "__module__": __name__,
                 "__doc__": doc})


solver_registry.register_namespace(Nevergrad, nevergrad_solver)
