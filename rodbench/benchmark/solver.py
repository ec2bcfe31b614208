"""The solver plug-in contract, its registry, and running one solver on one problem.

A solver is a small class with a ``name``, a ``family`` of method, the optional packages it
``requires``, ``parameters`` (hyperparameters with defaults) and the ``search_space`` of those
a tuner may change (:mod:`rodbench.benchmark.search_space`). Its :meth:`Solver.solve`
receives the problem, the counted :class:`~rodbench.benchmark.objective.Objective` and a seeded
``numpy.random.Generator``, and returns natural turning angles. Solvers register with the
:data:`register_solver` decorator (a duplicate name is an error) or, from other installed
packages, through the entry-point group ``rodbench.solvers`` (see
:mod:`rodbench.benchmark.registry`).
"""

from __future__ import annotations

import importlib.util
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from rodbench.benchmark.objective import BudgetExhausted, Objective, TracePoint
from rodbench.benchmark.problem import ClampedDesign, Problem, Score
from rodbench.benchmark.registry import Registry
from rodbench.benchmark.search_space import Choice, Range
from rodbench.benchmark.space import (
    DesignSpace,
    SolverBox,
    SpaceObjective,
    SpaceProblem,
    space_of,
)
from rodbench.errors import InputError

ENTRY_POINT_GROUP = "rodbench.solvers"


class Solver:
    """Base class of solver plug-ins.

    Class attributes
    ----------------
    name : str
        Registry name, e.g. ``"bottom-up"``.
    family : str
        Family of method: ``"exact"``, ``"bottom-up"``, ``"gradient"``, ``"heuristic"``,
        ``"model-based"``...
    requires : tuple of str
        Importable modules the solver needs; missing ones make it unavailable.
    parameters : dict
        Hyperparameters and their defaults; a run overrides them by name. A parameter that
        bounds a run's length (iterations, generations, trials) defaults to ``None``: "from
        the budget", the solver runs (restarting where it converges or stalls) until the
        objective's budget is spent.
    search_space : dict
        Parameter name -> :class:`~rodbench.benchmark.search_space.Range` or
        :class:`~rodbench.benchmark.search_space.Choice`: what ``rodbench tune`` may change.
    scenes : tuple of str
        The scenes the solver designs for (:func:`scene_kind`): ``"default"`` (a uniform
        clamped-free rod under its own weight, every solver's), ``"clamped-free"`` (any
        clamped-free scene: profiles, point masses and forces, buoyancy), ``"clamped-clamped"``
        and ``"clamped-pinned"`` (rods held at both ends). The runner runs a solver only on
        problems whose scene it claims.
    searches_spaces : bool or None
        The solver can search a design space (:mod:`rodbench.benchmark.space`) through its
        views; ``None``: exactly where its ``family`` is ``"heuristic"`` or
        ``"model-based"`` (whole-vector searches that read only the objective's
        ``dimension`` unknowns in their box and its values, :meth:`in_spaces`).
    spaces : tuple of str or None
        The kinds of design space it searches, where :attr:`searches_spaces` (``statics``:
        ``("thickness",)``); None: every one.
    deterministic : bool
        Its first start is fixed by the problem, not drawn from its seed: the seed enters only
        through the random restarts that follow a first fit that did not reach the target
        (the closed form and the gradient fits). Repeats of such a solver give the same
        answer wherever its first fit reaches the target, so an experiment runs it with one
        seed and the randomised solvers (False, the default) with several
        (``reports/experiment.toml``).

    Attributes
    ----------
    message : str
        A note a solve leaves for its result (e.g. that no rod can hold the target);
        :func:`run_solver` copies it into :attr:`SolveResult.message`.
    """

    name: ClassVar[str] = ""
    family: ClassVar[str] = ""
    requires: ClassVar[tuple[str, ...]] = ()
    parameters: ClassVar[dict[str, Any]] = {}
    search_space: ClassVar[dict[str, Range | Choice]] = {}
    scenes: ClassVar[tuple[str, ...]] = ("default",)
    searches_spaces: ClassVar[bool | None] = None
    spaces: ClassVar[tuple[str, ...] | None] = None
    deterministic: ClassVar[bool] = False

    def __init__(self, **params: Any) -> None:
        unknown = sorted(set(params) - set(self.parameters))
        if unknown:
            raise ValueError(f"solver {self.name!r} has no parameter {', '.join(unknown)}")
        self.params = {**self.parameters, **params}
        self.message = ""

    def solve(
        self, problem: Problem, objective: Objective, rng: np.random.Generator
    ) -> np.ndarray | ClampedDesign:
        """Return natural turning angles, shape (N-2,). Run the model only via ``objective``.

        Where the problem's clamp was measured (``problem.clamp_known`` false), a
        :class:`~rodbench.benchmark.problem.ClampedDesign` may answer the clamp as well.
        """
        raise NotImplementedError

    @classmethod
    def in_spaces(cls, space: str | None = None) -> bool:
        """The solver can search a design space (:attr:`searches_spaces`), the space ``space``
        (e.g. ``"arcs:4"``) where given (:attr:`spaces`)."""
        searches = (cls.family in ("heuristic", "model-based") if cls.searches_spaces is None
                    else cls.searches_spaces)
        if space is None or cls.spaces is None:
            return searches
        return searches and space.split(":")[0] in cls.spaces

    @classmethod
    def available(cls) -> bool:
        """True when every module in ``requires`` can be imported."""
        return all(importlib.util.find_spec(m) is not None for m in cls.requires)


def scene_kind(problem: Problem) -> str:
    """``"default"`` for a problem of the default scene, else its support (``"clamped-free"``,
    ``"clamped-clamped"``, ``"clamped-pinned"``): what :attr:`Solver.scenes` lists."""
    return "default" if problem.scene is None else problem.scene.support


def supports(cls: type[Solver], problem: Problem) -> bool:
    """Whether solver ``cls`` claims the scene of ``problem``: a scene it lists, or a problem
    posed in a space that sets its scene's magnetisation (the space carries that scene's exact
    sensitivities, docs/physics.md, section 14) for a solver that searches the space."""
    if scene_kind(problem) in cls.scenes:
        return True
    spec = str(problem.tags.get("space", ""))
    return spec.split(":")[0] == "magnetisation" and cls.in_spaces(spec)


solver_registry: Registry[type[Solver]] = Registry("solver", "rodbench.solvers",
                                                   ENTRY_POINT_GROUP)
"""The solvers: the public modules of :mod:`rodbench.solvers` and the entry-point group (the
problem families' is :data:`rodbench.benchmark.family.family_registry`)."""
register_solver = solver_registry.register
"""Class decorator that registers a solver under its ``name``."""
registry = solver_registry
"""Deprecated alias of :data:`solver_registry`, kept for plug-ins written before it."""
register = register_solver
"""Deprecated alias of :data:`register_solver`, kept for plug-ins written before it."""


def available_solver(name: str) -> type[Solver]:
    """The registered solver class ``name``, checked to be usable here.

    The one check of a solver name, shared by :func:`rodbench.design` and the runner's tasks.

    Raises
    ------
    InputError
        For a name no solver is registered under (listing the registered ones), or a solver
        whose ``requires`` are not all importable.
    """
    try:
        cls = solver_registry[name]
    except KeyError as exc:
        raise InputError(exc.args[0]) from None
    if not cls.available():
        raise InputError(
            f"solver {name!r} needs {', '.join(cls.requires)}, not all of which are installed"
        )
    return cls


@dataclass(frozen=True)
class SolveResult:
    """What one solver run produced, scored by the problem."""

    solver: str
    params: dict[str, Any]
    natural: np.ndarray
    score: Score
    status: str
    n_evals: int
    n_node_evals: int
    wall_time_s: float
    trace: list[TracePoint] = field(default_factory=list)
    message: str = ""
    work: float = 0.0
    forward_time_s: float = 0.0
    clamp: tuple[np.ndarray, float] | None = None
    """``(clamp_point, clamp_angle)`` the solver answered, where the problem's clamp was
    measured (else None: the target's own)."""
    space: DesignSpace | None = None
    """The design space searched (:mod:`rodbench.benchmark.space`), else None."""
    parameters: np.ndarray | None = None
    """The answer's parameters in ``space`` (``natural`` is their turning angles)."""

    @property
    def solver_time_s(self) -> float:
        """Wall time spent outside forward solves: the solver's (or sampler's) own work."""
        return max(self.wall_time_s - self.forward_time_s, 0.0)


def run_solver(
    name: str,
    problem: Problem,
    *,
    params: Mapping[str, Any] | None = None,
    seed: int = 0,
    budget_evals: int | None = None,
    time_limit: float | None = None,
    budget_work: float | None = None,
    space: DesignSpace | None = None,
) -> SolveResult:
    """Run one registered solver on one problem and score its answer.

    In a design ``space`` (default: the problem's own, ``tags["space"]``, where it has one) the
    solver searches the space's parameters through :class:`~rodbench.benchmark.space.
    SpaceProblem` and :class:`~rodbench.benchmark.space.SpaceObjective`, in its box
    ``[dth_min, dth_max]`` where it has one; the answer is their turning angles, scored in
    the scene of its parameters where the space sets one (the thickness space,
    :meth:`~rodbench.benchmark.space.DesignSpace.posed`).

    ``status`` is ``"done"`` when the solver returned, ``"budget"`` when it ran out of budget
    (the best full-rod candidate it evaluated is then the answer). With no budget at all the
    objective allows :data:`~rodbench.defaults.BUDGET_WORK` full-rod solves.
    Exceptions other than :class:`~rodbench.benchmark.objective.BudgetExhausted` propagate
    to the caller.
    """
    cls = solver_registry[name]
    if not supports(cls, problem):
        raise InputError(f"solver {name!r} designs for the {', '.join(cls.scenes)} scenes, not "
                         f"for a {scene_kind(problem)} scene ({problem.scene.describe()})")
    solver = cls(**dict(params or {}))
    objective = Objective(
        problem, budget_evals=budget_evals, time_limit=time_limit, budget_work=budget_work
    )
    rng = np.random.default_rng(seed)
    space = space_of(problem) if space is None else space
    if space is not None and not cls.in_spaces(space.name):
        raise InputError(f"solver {name!r} does not search design spaces ({space.name}); "
                         "heuristic and model-based solvers and space-lm do")
    view = None if space is None else _space_view(space, solver.params, objective)
    start = time.perf_counter()
    status, message = "done", ""
    clamp = parameters = None
    try:
        if view is None:
            answer = solver.solve(problem, objective, rng)
        else:
            answer = solver.solve(SpaceProblem(problem, view.box), view, rng)
        if isinstance(answer, ClampedDesign):  # problem.score refuses it where the clamp is known
            clamp = (np.asarray(answer.clamp_point, dtype=float), float(answer.clamp_angle))
            answer = answer.natural
        if view is not None:
            parameters = view.box.parameters(answer)
            answer = space.turning(parameters)
        natural = np.asarray(answer, dtype=float)
    except BudgetExhausted as exc:
        status, message = "budget", str(exc)
        if view is not None and view.best_parameters is not None:
            parameters = view.best_parameters
            natural = space.turning(parameters)
        elif objective.best_natural is None:
            natural = np.zeros(problem.n_nodes - 2)
            message += "; no full-rod candidate evaluated, answered the straight rod"
        else:
            natural = objective.best_natural
    wall = time.perf_counter() - start
    message = "; ".join(m for m in (solver.message, message) if m)
    if natural.shape != (problem.n_nodes - 2,):
        raise ValueError(
            f"solver {name!r} returned shape {natural.shape}, expected ({problem.n_nodes - 2},)"
        )
    scored = problem if space is None else space.posed(problem, parameters)
    return SolveResult(
        solver=name,
        params=solver.params,
        natural=natural,
        score=scored.score(natural, clamp),
        clamp=clamp,
        status=status,
        n_evals=objective.budget.n_evals,
        n_node_evals=objective.budget.n_node_evals,
        wall_time_s=wall,
        trace=list(objective.budget.trace),
        message=message,
        work=objective.budget.work,
        forward_time_s=objective.budget.forward_seconds,
        space=space,
        parameters=parameters,
    )


def _space_view(space: DesignSpace, params: Mapping[str, Any],
                objective: Objective) -> SpaceObjective:
    """The objective of ``space`` in the solver's box (``dth_min``, ``dth_max`` where its
    parameters have them, else :data:`~rodbench.defaults.NATURAL_BOX`)."""
    if "dth_min" in params and "dth_max" in params:
        box = SolverBox(space, float(params["dth_min"]), float(params["dth_max"]))
    else:
        box = SolverBox(space)
    return SpaceObjective(objective, box)
