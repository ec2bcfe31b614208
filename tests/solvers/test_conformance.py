"""The solver contract, checked on every registered solver, plug-ins included.

Run it on one solver with ``python -m pytest tests/solvers/test_conformance.py -k NAME``.
The example plug-in of ``examples/plugin`` is made installed here through a dist-info folder
generated from its own ``pyproject.toml``, so that the registry finds it through
``importlib.metadata`` entry points exactly as it finds a pip-installed package.
"""

from __future__ import annotations

import itertools
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from shared_inputs import ROOT, tiny_problem, unreachable_problem

import rodbench
from rodbench.benchmark.objective import SOLVED
from rodbench.benchmark.registry import Registry
from rodbench.benchmark.solver import ENTRY_POINT_GROUP, Solver, run_solver, solver_registry
from rodbench.errors import InputError
from rodbench.model.geometry import turning_to_xy
from rodbench.runner.tasks import resolve_params

PLUGIN = ROOT / "examples" / "plugin"
BUDGET = 120
FAST = {
    "bottom-up": {"n_seed": 8, "iter_lim": 3},
    "ga": {"population": 12},
    "pso": {"n_particles": 12},
}
"""Smaller settings where the defaults would make the tiny check slow (the budget binds)."""
NEVERGRAD = ("ng:NGOpt", "ng:TwoPointsDE")
"""Nevergrad optimisers checked beside the registered solvers (``ng:NAME`` names are built on
use, so ``sorted(solver_registry)`` does not list them); skipped without the extra."""
NODES = {"ng:NGOpt": (33, 33)}
"""Rod nodes of the two check problems where a solver needs more than (6, 8): Nevergrad
1.0.12's NGOpt picks its metamodel at these budgets, which fails inside the library on NumPy
2.4 below about 20 variables ("TypeError: only 0-dimensional arrays can be converted to Python
scalars"; a failed task, see tests/solvers/test_nevergrad.py) and does not start to fit at 31."""
SPEND_BUDGET = 400
SPEND_TIME_S = 3.0
"""Budgets of the check that a solver spends what it is given (on a target no rod holds)."""


SCENE_KINDS = ("clamped-free", "clamped-clamped", "clamped-pinned")
"""The scenes beyond the default a solver may claim (:attr:`Solver.scenes`)."""


def scene_problem(n_nodes: int = 6, support: str = "clamped-free"):
    """A reachable target in a scene: a tapered rod with a tip mass and a pull, free at its far
    end; or held there (``support``), its far end 10% nearer the clamp than its natural shape
    puts it (clamped at its natural angle), with a mass at the middle node."""
    from rodbench.benchmark.problem import Problem

    natural = 0.3 * np.sin(np.linspace(0.0, 3.0, n_nodes - 2))
    if support == "clamped-free":
        scene = rodbench.Scene(stiffness=np.linspace(1.5, 0.6, n_nodes - 2),
                               point_masses=[(-1, 0.5)], point_forces=[(-1, 0.2, 0.0)])
    else:
        shape = turning_to_xy(natural, theta0=0.2)
        far = 0.9 * shape[-1] / (n_nodes - 1)
        angle = 0.2 + natural.sum()
        scene = rodbench.Scene(point_masses=[(n_nodes // 2, 0.3)], support=support,
                               far_end=(*far, angle) if support == "clamped-clamped" else far)
    eq = rodbench.solve_scene(natural, 0.3, 0.2, scene)
    assert eq.ok
    return Problem("conformance", support, 0, eq.xy, 0.3, natural=natural, scene=scene)


def check_spends_budget(name: str) -> None:
    """On a target it does not solve to 1e-12, a solver spends at least 90% of its evaluation
    budget or of its time limit, or its message names the stationary point that stopped it."""
    problem = unreachable_problem(NODES.get(name, (6, 8))[1])
    result = run_solver(name, problem, params=FAST.get(name, {}), seed=3,
                        budget_evals=SPEND_BUDGET, time_limit=SPEND_TIME_S)
    assert result.score.error > SOLVED
    spent = (result.n_evals >= 0.9 * SPEND_BUDGET or result.wall_time_s >= 0.9 * SPEND_TIME_S
             or "stationary point" in result.message)
    assert spent, (f"{name} stopped after {result.n_evals} of {SPEND_BUDGET} evaluations and "
                   f"{result.wall_time_s:.2f} of {SPEND_TIME_S} s: {result.message!r}")
    assert result.n_evals <= SPEND_BUDGET
    assert result.work == pytest.approx(result.n_node_evals / problem.n_nodes)
    assert 0.0 <= result.forward_time_s <= result.wall_time_s


def check_conformance(name: str) -> None:
    """Shape of the answer, budget respected, trace monotone, same seed same answer."""
    cls = solver_registry[name]
    assert issubclass(cls, Solver) and cls.name == name and cls.family
    assert isinstance(cls.parameters, dict)
    if not cls.available():
        pytest.skip(f"{name} needs {', '.join(cls.requires)}")
    with pytest.raises(ValueError, match="no parameter"):
        cls(no_such_parameter=1)
    problem = tiny_problem(NODES.get(name, (6, 8))[0])
    params = FAST.get(name, {})
    first = run_solver(name, problem, params=params, seed=7, budget_evals=BUDGET)
    assert first.natural.shape == (problem.n_nodes - 2,)
    assert np.all(np.isfinite(first.natural)) and np.all(np.abs(first.natural) < math.pi)
    assert first.status in ("done", "budget")
    assert first.n_evals <= BUDGET
    assert first.score.error == problem.score(first.natural).error
    counts = [p.n_evals for p in first.trace]
    errors = [p.best_error for p in first.trace]
    seconds = [p.seconds for p in first.trace]
    assert counts == sorted(counts) and seconds == sorted(seconds)
    assert all(b <= a for a, b in itertools.pairwise(errors))
    assert all(0 < c <= BUDGET for c in counts)
    second = run_solver(name, problem, params=params, seed=7, budget_evals=BUDGET)
    assert np.array_equal(first.natural, second.natural)
    assert first.n_evals == second.n_evals
    check_spends_budget(name)


@pytest.mark.parametrize("name", sorted(solver_registry))
def test_solver_conforms(name):
    check_conformance(name)


@pytest.mark.parametrize("kind", SCENE_KINDS)
@pytest.mark.parametrize("name", sorted(solver_registry))
def test_solver_runs_on_each_scene_it_claims_and_refuses_the_others(name, kind):
    cls = solver_registry[name]
    if not cls.available():
        pytest.skip(f"{name} needs {', '.join(cls.requires)}")
    check_scene_claim(name, kind)


@pytest.mark.parametrize("kind", SCENE_KINDS)
@pytest.mark.parametrize("name", NEVERGRAD)
def test_nevergrad_solver_runs_on_each_scene_it_claims(name, kind):
    pytest.importorskip("nevergrad")
    check_scene_claim(name, kind)


def check_scene_claim(name: str, kind: str) -> None:
    """A solver claiming the ``kind`` of scene designs for it as in its default scene
    (answer's shape, budget, score, determinism; an exact one reaches the target), and one
    not claiming it is refused in one sentence."""
    cls = solver_registry[name]
    assert "default" in cls.scenes and set(cls.scenes) <= {"default", *SCENE_KINDS}
    problem = scene_problem(NODES.get(name, (6, 8))[0], kind)
    if kind not in cls.scenes:
        with pytest.raises(InputError, match="designs for the default"):
            run_solver(name, problem, budget_evals=BUDGET)
        return
    params = FAST.get(name, {})
    first = run_solver(name, problem, params=params, seed=7, budget_evals=BUDGET)
    assert first.natural.shape == (problem.n_nodes - 2,) and first.n_evals <= BUDGET
    assert first.score.error == problem.score(first.natural).error
    if cls.family == "exact":
        assert first.score.error < 1e-9 and first.score.stable
    second = run_solver(name, problem, params=params, seed=7, budget_evals=BUDGET)
    assert np.array_equal(first.natural, second.natural)


@pytest.mark.parametrize("name", NEVERGRAD)
def test_nevergrad_solver_conforms(name):
    pytest.importorskip("nevergrad")
    check_conformance(name)


def test_builtin_solvers_are_registered_and_available():
    builtin = {"bottom-up", "sa", "ga", "pso", "least-squares", "optuna-tpe", "optuna-cmaes",
               "cma-es", "statics", "gauss-newton"}
    assert builtin <= set(solver_registry)
    assert all(solver_registry[name].available() for name in builtin)


def test_the_old_names_of_the_solver_registry_still_work():
    from rodbench.benchmark import solver

    assert solver.registry is solver_registry
    assert solver.register is solver.register_solver


def test_registry_rejects_duplicates_and_flags_missing_dependencies():
    local = Registry("solver", "rodbench.solvers", ENTRY_POINT_GROUP)

    class Needy(Solver):
        name = "needy"
        family = "heuristic"
        requires = ("rodbench_no_such_module",)

    class Impostor(Solver):
        name = "needy"
        family = "heuristic"

    local.register(Needy)
    local.register(Needy)
    with pytest.raises(ValueError, match="already registered"):
        local.register(Impostor)
    assert not Needy.available()


def test_design_and_the_runner_refuse_an_unknown_or_unavailable_solver_alike():
    class Needy(Solver):
        name = "needy-conformance"
        family = "heuristic"
        requires = ("rodbench_no_such_module",)

    target = turning_to_xy(np.full(8, 0.1))
    messages = {}
    solver_registry.register(Needy)
    try:
        for name in (Needy.name, "no-such-solver"):
            with pytest.raises(InputError) as from_design:
                rodbench.design(target, dl_over_lgb=0.1, solver=name)
            with pytest.raises(InputError) as from_runner:
                resolve_params(name)
            assert str(from_design.value) == str(from_runner.value), name
            messages[name] = str(from_runner.value)
    finally:
        solver_registry.unregister(Needy.name)
    assert messages[Needy.name] == (
        "solver 'needy-conformance' needs rodbench_no_such_module, not all of which are installed"
    )
    assert messages["no-such-solver"].startswith("no solver named 'no-such-solver'; known: ")


def test_budget_exhaustion_is_not_caught_by_solvers():
    """With a budget of one evaluation the run, not the solver, answers."""
    problem = tiny_problem()
    for name in ("bottom-up", "gauss-newton", "least-squares", "sa"):
        result = run_solver(name, problem, params=FAST.get(name, {}), budget_evals=1)
        assert result.status == "budget" and "budget" in result.message


@pytest.fixture
def installed_plugin(install_example):
    """The example solver plug-in installed, with its entry point."""
    with install_example("plugin", solver_registry) as entry_points:
        yield entry_points


def test_example_plugin_is_found_through_its_entry_point(installed_plugin):
    import importlib.metadata

    found = {ep.name for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}
    assert set(installed_plugin) <= found
    for name, target in installed_plugin.items():
        cls = solver_registry[name]
        assert f"{cls.__module__}:{cls.__qualname__}" == target
        assert Path(sys.modules[cls.__module__].__file__).parent == PLUGIN
        check_conformance(name)
        assert run_solver(name, tiny_problem(), seed=1, budget_evals=2000).score.error < 0.1


def test_readme_section_shows_the_installed_example():
    """The "Adding a solver" example is the plug-in the test above installs."""
    readme = ROOT / "docs" / "guide" / "extending.md"
    text = readme.read_text() if readme.exists() else ""
    if "## Adding a solver" not in text:
        text = (PLUGIN / "README_SECTION.md").read_text()
    blocks = re.findall(r"```(?:python|toml)\n(.*?)```", text, flags=re.S)
    source = (PLUGIN / "rodbench_random_search.py").read_text()
    pyproject = (PLUGIN / "pyproject.toml").read_text()
    assert source in blocks
    toml_block = next(b for b in blocks if ENTRY_POINT_GROUP in b)
    assert toml_block in pyproject
