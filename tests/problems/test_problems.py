"""Problem families and suites: determinism, well-formedness, truth, noise, feasibility."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rodbench.benchmark.family import get_family
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.suites import (
    BUILTIN_FAMILIES,
    SCENE_FAMILIES,
    SMOKE_LEAVES_OUT,
    SUITES,
    get_problem,
    make_problem,
    suite,
    suite_members,
)
from rodbench.cli import _Parser
from rodbench.commands import list as list_command
from rodbench.commands import show as show_command
from rodbench.errors import InputError
from rodbench.inverse.closed_form import natural_from_target, natural_from_turning
from rodbench.model.geometry import clamp_angle, edge_lengths
from rodbench.model.scene_static import solve_scene
from rodbench.paper import curves
from rodbench.paper.rods import PAPER_YOUNGS_MODULUS
from rodbench.problems import random_smooth
from rodbench.problems._common import rng_for, special_problem

UNREACHABLE = {"hard/branch-semicircles", "hard/branch-conical", "tendril-sweep/E4"}
"""Stable targets that loading their natural shape does not reach (besides ``mismatch``)."""


@pytest.fixture(scope="module")
def problems() -> dict[str, Problem]:
    return {p.name: p for p in suite("full")}


def _arrays(p: Problem) -> list[np.ndarray]:
    return [a for a in (p.target, p.natural, p.clean_target) if a is not None]


def test_full_suite_holds_every_instance_of_every_family_once(problems):
    names = [f"{f}/{i}" for f, i, _ in suite_members("full")]
    expected = [f"{f}/{i}" for f in BUILTIN_FAMILIES for i in get_family(f).instances()]
    assert names == expected and len(set(names)) == len(names) == len(problems)
    smoke = {f for f, _, _ in suite_members("smoke")}
    assert smoke == set(BUILTIN_FAMILIES) - set(SMOKE_LEAVES_OUT)
    for s in SUITES.values():
        assert s.version >= 1 and s.members
        assert {f"{f}/{i}" for f, i, _ in s.members} <= set(names)


def test_every_family_is_deterministic(problems):
    curves._curve_target.cache_clear()
    for name, p in problems.items():
        again = make_problem(p.family, p.instance, p.seed)
        for a, b in zip(_arrays(p), _arrays(again), strict=True):
            np.testing.assert_array_equal(a, b, err_msg=name)
        assert again.dl_over_lgb == p.dl_over_lgb and again.feasible == p.feasible


def test_seeds_come_from_a_stable_hash_and_change_random_instances():
    assert rng_for("random-smooth", "00", 0).random() == pytest.approx(0.550643391885904, abs=0)
    for name in ("random-smooth/00", "hard/soft-1", "noisy/smooth-1e-3", "mismatch/der-paper"):
        a, b = get_problem(name), get_problem(f"{name}@1")
        assert b.seed == 1 and not np.array_equal(a.target, b.target), name


def test_every_suite_instance_is_well_formed(problems):
    for name, p in problems.items():
        assert np.all(np.isfinite(p.target)), name
        assert np.array_equal(p.target[0], [0.0, 0.0]), name
        lengths = edge_lengths(p.target)
        assert np.ptp(lengths) <= 1e-6 * lengths.mean(), name
        if p.family == "noisy":
            # noise lengthens a measured polyline; the clamp stays the clean one unless it
            # was measured too
            assert 0.95 < lengths.mean() < 1.07, name
            clean_clamp = p.theta0 == pytest.approx(clamp_angle(p.clean_target), abs=1e-12)
            assert clean_clamp == p.clamp_known, name
        else:
            assert lengths.mean() == pytest.approx(1.0, abs=1e-9), name
        if p.natural is not None:
            assert p.natural.shape == (p.n_nodes - 2,) and np.all(np.abs(p.natural) < math.pi)


def test_the_truth_reproduces_the_target_under_the_forward_model(problems):
    for name, p in problems.items():
        if p.natural is None:
            continue
        reference = p.target if p.clean_target is None else p.clean_target
        eq = solve_scene(p.natural, p.dl_over_lgb, clamp_angle(reference), p.scene)
        deviation = np.abs(eq.xy + reference[0] - reference).max()
        assert p.tags["reachable"] == (deviation <= 1e-6), name
        if name in UNREACHABLE or p.family == "mismatch":
            assert deviation > 1e-4, name
        else:
            assert eq.ok and deviation < 1e-6, (name, deviation)
            assert p.score(p.natural).natural_error == 0.0


def test_noisy_targets_differ_from_the_clean_one_by_about_the_stated_noise(problems):
    noisy = {n: p for n, p in problems.items() if p.family == "noisy"}
    assert sum(p.tags["noise"] > 0 for p in noisy.values()) == 12
    for name, p in noisy.items():
        length = p.n_nodes - 1
        deviation = np.sqrt(np.mean((p.target - p.clean_target) ** 2)) / length
        if p.tags["noise"] > 0:
            first = 2 if p.clamp_known else 0  # the clamp's two points are exact, or noisy too
            measured = p.tags["polyline"][first:] - p.clean_target[first:]
            assert np.std(measured) / length == pytest.approx(p.tags["noise"], rel=0.25), name
            assert 0.5 < deviation / p.tags["noise"] < 3.0, (name, deviation)
        else:
            assert 1e-6 < deviation < 5e-3, (name, deviation)
    base = [p.clean_target - p.clean_target[0] for n, p in noisy.items()
            if n.startswith("smooth-")]
    assert all(np.allclose(base[0], b, rtol=0, atol=1e-12) for b in base)


def test_feasibility_is_the_stability_certificate(problems):
    for name, p in problems.items():
        if p.scene is not None and p.scene.support != "clamped-free":
            continue  # held at both ends: tests/inverse/test_held_design.py
        certificate = natural_from_target(p.target, p.dl_over_lgb, scene=p.scene)
        assert p.feasible is certificate.stable, name
        if p.family == "infeasible":
            assert not p.feasible and certificate.smallest_pivot < 0.0, name
        elif p.family in ("random-smooth", "paper-special", "hard", "mismatch", *SCENE_FAMILIES):
            assert p.feasible, name
    sweep = [problems[f"tendril-sweep/E{i}"].feasible for i in range(1, 8)]
    assert sweep == [False, False, False, True, True, True, True]


def test_fig6_instance_lies_in_the_band_with_negative_second_derivative(problems):
    p = problems["infeasible/fig6-3node"]
    theta, gamma = p.target_turning[0], 0.5 * p.dl_over_lgb**3
    d2 = 1 / math.cos(theta / 2) ** 4 - gamma / 2 * (math.cos(theta) * math.tan(theta / 2)
                                                       + math.sin(theta))
    assert d2 < 0.0


def test_bistable_rod_has_a_second_stable_equilibrium(problems):
    p = problems["hard/bistable"]
    other = p.tags["other_equilibrium"]
    check = natural_from_turning(other, p.dl_over_lgb, p.theta0)
    assert check.stable
    np.testing.assert_allclose(check.natural, p.natural, atol=1e-7)
    assert np.abs(other - p.target_turning).max() > 0.1


@pytest.mark.parametrize(
    ("name", "n_nodes", "length"),
    [("conical-sine", 72, 0.71), ("semicircles", 64, 2 * math.pi * 0.1),
     ("parabola", 26, 0.25), ("tendril", 101, 1.0)],
)
def test_special_curves_have_the_lengths_the_paper_implies(problems, name, n_nodes, length):
    p = problems[f"paper-special/{name}"]
    assert p.n_nodes == n_nodes
    metres = p.target * p.tags["scale"] * p.physical["dl"]
    # N - 1 equal chords inscribed in a curve of the paper's arc length
    assert length * (1 - 3e-3) < edge_lengths(metres).sum() <= length
    x, y = metres.T
    if name == "semicircles":
        first = y > -0.2
        radius = np.where(first, np.hypot(x, y + 0.1), np.hypot(x, y + 0.3))
        np.testing.assert_allclose(radius, 0.1, atol=1e-5)
    elif name == "parabola":
        np.testing.assert_allclose(y, 16 * x**2 - 3 * x, atol=2e-5)
    elif name == "conical-sine":
        t = -y / curves.LAMBDA
        np.testing.assert_allclose(x, 0.015 * np.exp(t / 3) * np.sin(3 * t), atol=5e-4)
    else:
        arc = metres[:36]
        np.testing.assert_allclose(np.hypot(arc[:, 0] + 0.249, arc[:, 1] + 0.016),
                                   math.hypot(0.249, 0.016), atol=1e-5)
        _, _, centre = curves.tendril_spiral_start()
        assert np.hypot(*(metres[-1] - centre)) == pytest.approx(curves.H1, abs=2e-4)


def test_special_curves_use_the_softest_paper_rod_that_reaches_them():
    moduli = [PAPER_YOUNGS_MODULUS, *curves.EQ21]
    for name, curve in curves.CURVES.items():
        chosen = moduli.index(curve.youngs_modulus)
        p = special_problem("t", name, 0, name, curve.youngs_modulus, "")
        assert p.tags["reachable"], name
        if chosen > 0:
            softer = special_problem("t", name, 0, name, moduli[chosen - 1], "")
            assert not softer.tags.get("reachable", False), name


def test_tendril_sweep_spans_the_papers_dl_over_lgb(problems):
    ratios = [round(problems[f"tendril-sweep/E{i}"].dl_over_lgb, 4) for i in range(1, 8)]
    assert ratios == [0.1162, 0.09, 0.0696, 0.0539, 0.0418, 0.0323, 0.025]


def test_random_smooth_follows_the_papers_ranges(problems):
    for i in range(random_smooth.N_DRAWN):
        p = problems[f"random-smooth/{i:02d}"]
        assert 30 <= p.n_nodes <= 100 and 2e-2 <= p.dl_over_lgb <= 2e-1
        assert np.abs(p.natural).max() <= math.pi / 5
    assert problems["random-smooth/fig3-n62"].n_nodes == 62


def test_problem_names_parse_and_bad_names_say_what_exists():
    assert get_problem("hard/soft-1@2").seed == 2
    for bad, hint in [("nope/x", "families"), ("hard/nope", "instances"), ("hard", "look like")]:
        with pytest.raises(InputError, match=hint):
            get_problem(bad)
    with pytest.raises(InputError, match="suites"):
        suite_members("nope")


def _command(module, argv):
    parser = _Parser(prog="rodbench")
    module.register(parser.add_subparsers(dest="command", parser_class=_Parser))
    args = parser.parse_args(argv)
    return args.func(args)


def test_list_problems_prints_families_and_suites_with_sizes(capsys):
    assert _command(list_command, ["list", "problems"]) == 0
    out = capsys.readouterr().out
    for name in BUILTIN_FAMILIES:
        assert f"{name:<15} {len(get_family(name).instances()):>3}" in out
    for s in SUITES.values():
        assert f"{s.label:<15} {len(s.members):>3}" in out


def test_list_instances_prints_the_ids_show_takes(capsys):
    assert _command(list_command, ["list", "instances", "infeasible"]) == 0
    ids = [line.split()[0] for line in capsys.readouterr().out.splitlines()[1:]]
    assert ids == [f"infeasible/{i}" for i in get_family("infeasible").instances()]
    with pytest.raises(InputError, match="name the family"):
        _command(list_command, ["list", "instances"])
    with pytest.raises(InputError, match="list instances hard"):
        _command(list_command, ["list", "problems", "hard"])


def test_list_solvers_runs_whatever_the_registry_holds(capsys):
    from rodbench.benchmark.solver import registry

    assert _command(list_command, ["list", "solvers"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in registry) and out.strip()


def test_show_writes_a_png(tmp_path, capsys):
    path = tmp_path / "p.png"
    assert _command(show_command, ["show", "noisy/smooth-sparse", "-o", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "true natural shape, clean target" in capsys.readouterr().out
    with pytest.raises(InputError, match="no instance"):
        _command(show_command, ["show", "hard/nope", "-o", str(path)])
