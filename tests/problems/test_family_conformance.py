"""The problem-family contract, checked on every registered family, plug-ins included.

Run it on one family with
``python -m pytest tests/problems/test_family_conformance.py -k NAME``. The example family of
``examples/family`` is made installed through its entry point, as
``pip install ./examples/family`` would.
"""

from __future__ import annotations

import numpy as np
import pytest
from shared_inputs import EXAMPLES

from rodbench.benchmark.family import ProblemFamily, family_registry, get_family
from rodbench.benchmark.suites import get_problem
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_target
from rodbench.inverse.held import design_held
from rodbench.model.geometry import clamp_angle, edge_lengths
from rodbench.model.scene_static import solve_scene

REACH_TOL = 1e-6
"""Largest node distance (units of dl) at which the truth counts as reproducing the target."""


def _arrays(problem):
    return [a for a in (problem.target, problem.natural, problem.clean_target) if a is not None]


def check_family(name: str) -> None:
    """Ids, determinism, well-formed targets, a truth that does what it claims, feasibility."""
    cls = family_registry[name]
    assert issubclass(cls, ProblemFamily) and cls.name == name and cls.description
    family = get_family(name)
    ids = family.instances()
    assert ids and len(set(ids)) == len(ids)
    with pytest.raises(InputError, match="no instance"):
        family.make("no-such-instance")
    for instance in ids:
        problem = family.make(instance)
        assert (problem.family, problem.instance, problem.seed) == (name, instance, 0)
        assert get_problem(f"{name}/{instance}@0").name == problem.name
        for a, b in zip(_arrays(problem), _arrays(family.make(instance)), strict=True):
            np.testing.assert_array_equal(a, b, err_msg=f"{name}/{instance} is not deterministic")
        target = problem.target
        assert np.all(np.isfinite(target)) and np.array_equal(target[0], [0.0, 0.0])
        lengths = edge_lengths(target)
        assert np.ptp(lengths) <= 1e-6 * lengths.mean(), f"{name}/{instance}: uneven edges"
        if problem.feasible is not None and problem.scene is not None and (
                problem.scene.support != "clamped-free"):  # held: some member of the family
            held = design_held(problem.target_turning, problem.theta0, target,
                               problem.dl_over_lgb, problem.scene)
            assert problem.feasible is held.chosen.stable, f"{name}/{instance}: feasibility"
        elif problem.feasible is not None:
            certificate = natural_from_target(target, problem.dl_over_lgb, scene=problem.scene)
            assert problem.feasible is certificate.stable, f"{name}/{instance}: feasibility"
        if problem.natural is not None:
            reference = target if problem.clean_target is None else problem.clean_target
            eq = solve_scene(problem.natural, problem.dl_over_lgb, clamp_angle(reference),
                             problem.scene)
            reached = bool(eq.ok and np.abs(eq.xy + reference[0] - reference).max() <= REACH_TOL)
            claimed = problem.tags.get("reachable", True)
            assert claimed == reached, f"{name}/{instance}: the truth's stated reachability"


@pytest.mark.parametrize("name", sorted(family_registry))
def test_family_conforms(name):
    check_family(name)


def test_example_family_is_found_through_its_entry_point(install_example):
    with install_example("family", family_registry) as entry_points:
        for name, target in entry_points.items():
            cls = family_registry[name]
            assert f"{cls.__module__}:{cls.__qualname__}" == target
            check_family(name)
            assert get_problem(f"{name}/curled@3").seed == 3
    assert not set(entry_points) & set(family_registry)


def test_a_family_with_a_false_claim_fails_the_check():
    """The check is not vacuous: a family that states the wrong feasibility is caught."""
    from rodbench.problems.infeasible import Infeasible

    class Liar(Infeasible):
        name = "liar"

        def build(self, instance, seed):
            problem = super().build(instance, seed)
            return type(problem)(**{**problem.__dict__, "family": self.name, "feasible": True})

    family_registry.register(Liar)
    try:
        with pytest.raises(AssertionError, match="feasibility"):
            check_family("liar")
    finally:
        family_registry.unregister("liar")


def test_readme_section_shows_the_example_family():
    """The "Adding a problem family" example is the plug-in the test above installs."""
    import re

    readme = EXAMPLES.parent / "docs" / "guide" / "extending.md"
    if not readme.exists():
        pytest.skip("README.md is not beside the tests (installed copy)")
    text = readme.read_text().split("## Adding a problem family", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```(?:python|toml)\n(.*?)```", text, flags=re.S)
    assert (EXAMPLES / "family" / "rodbench_natural_arcs.py").read_text() in blocks
    toml_block = next(b for b in blocks if "rodbench.problems" in b)
    assert toml_block in (EXAMPLES / "family" / "pyproject.toml").read_text()
