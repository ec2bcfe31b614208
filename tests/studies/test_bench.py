"""The ``bench`` command: tiny --quick runs write reports with the expected fields.

Timings are never asserted. The parser is built here from ``rodbench.commands.bench.register``
so that these tests do not depend on the command list of :mod:`rodbench.cli`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from shared_inputs import bench_main

import rodbench
from rodbench.machine import describe_machine
from rodbench.studies import CANTILEVER, markdown_table, spline_turning, stability
from rodbench.studies import peers as bench_peers

MACHINE_KEYS = {"cpu_model", "logical_cores", "usable_cores", "memory_gib", "os", "python",
                "numpy", "scipy", "numba", "numba_threads"}


def test_machine_description_has_the_fields():
    machine = describe_machine()
    assert MACHINE_KEYS <= machine.keys()
    assert machine["numba_threads"] >= 1 and isinstance(machine["cpu_model"], str)


def test_cantilever_is_the_papers_rod():
    assert CANTILEVER.length_over_lgb == pytest.approx(0.6 / 0.2337, rel=1e-3)
    assert CANTILEVER.dl_over_lgb(61) == pytest.approx(CANTILEVER.length_over_lgb / 60)
    assert CANTILEVER.radius_over_dl(61) == pytest.approx(0.1)


def test_spline_shapes_sample_one_curve_at_every_n():
    knots = np.random.default_rng(3).standard_normal(6)
    coarse, fine = spline_turning(knots, 31, 3.0), spline_turning(knots, 301, 3.0)
    assert np.abs(coarse).sum() == pytest.approx(3.0) == np.abs(fine).sum()
    # the same curvature profile: at a shared node the angle scales with dl, here 10 : 1
    np.testing.assert_allclose(coarse, 10 * fine[9::10], rtol=0.05, atol=0.01)


def test_markdown_table_aligns_columns():
    table = markdown_table(["a", "bb"], [[1, 22], [333, 4]]).splitlines()
    assert len({len(line) for line in table}) == 1 and table[1].startswith("|-")


def test_bench_forward_quick_writes_the_report(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(bench_peers, "load_pyelastica", lambda: None)
    assert bench_main(["bench", "forward", "--quick", "--repeats", "2", "--peers",
                  "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert 'pip install -e ".[peers]"' in printed
    assert (tmp_path / "forward.md").read_text().startswith("# rodbench forward benchmark")
    data = json.loads((tmp_path / "forward.json").read_text())
    assert data["benchmark"] == "forward" and data["quick"] is True and data["repeats"] == 2
    assert MACHINE_KEYS <= data["machine"].keys()
    static = data["static"]
    for rows in (static["cantilever"], static["random"]):
        assert [r["n_nodes"] for r in rows] == [31, 101, 301, 1001]
        assert all(r["time_s"] > 0 for r in rows)
    assert all(r["ok"] and r["iterations"] > 0 for r in static["cantilever"])
    assert all(r["all_ok"] and r["iterations_max"] >= 1 for r in static["random"])
    errors = [r["tip_error_over_L"] for r in static["cantilever"]]
    assert errors == sorted(errors, reverse=True) and errors[-1] < 2e-3  # first order in dl
    assert set(static["ratio_1001_over_101"]) == {"cantilever", "random"}
    batch = data["batch"]
    assert batch["n_nodes"] == 101 and batch["all_ok"]
    assert {"time_all_s", "time_one_s", "throughput_all_per_s", "throughput_one_per_s",
            "speedup", "threads"} <= batch.keys()
    der = data["der"]
    assert der["available"] in (True, False)
    if der["available"]:
        assert [r["n_nodes"] for r in der["rows"]] == [61]
        assert {"time_s", "iterations", "ok", "radius_over_dl"} <= der["rows"][0].keys()
    else:
        assert "not available" in der["note"]
    assert data["peers"] == {"requested": True, "available": False,
                             "note": bench_peers.INSTALL_HINT}


def test_bench_forward_scenes_quick_times_each_scene_against_the_default(tmp_path, capsys):
    assert bench_main(["bench", "forward", "--scenes", "--quick", "--repeats", "2",
                       "--out", str(tmp_path)]) == 0
    assert "| N | L/L_gb |" in capsys.readouterr().out.replace("  ", " ").replace("  ", " ")
    data = json.loads((tmp_path / "forward-scenes.json").read_text())
    assert data["benchmark"] == "forward-scenes" and MACHINE_KEYS <= data["machine"].keys()
    assert [(r["n_nodes"], r["length_over_lgb"]) for r in data["rows"]] == [(101, 1.0),
                                                                              (101, 3.0)]
    for row in data["rows"]:
        assert row["default_ok"] and row["default_time_s"] > 0.0
        assert set(row["scenes"]) == {"tip mass", "pinned", "clamped"}
        # every scene reaches its stable shape here, and a held rod follows a whole path
        assert all(s["ok"] and s["ratio"] > 0.0 for s in row["scenes"].values())
        assert row["scenes"]["pinned"]["continuation_steps"] > 0


@pytest.mark.skipif(bench_peers.load_pyelastica() is None, reason="PyElastica not installed")
def test_pyelastica_peer_runs_a_few_steps():
    from rodbench.studies.forward import _peers

    tip = rodbench.cantilever_elastica(CANTILEVER.q).tip
    peer = _peers(CANTILEVER, 1, 0.001, tip, quick=True)
    assert peer["available"] and peer["n_nodes"] == 61
    pe = peer["pyelastica"]
    assert pe["steps"] == 2000 and not pe["at_rest"] and "--quick" in peer["note"]
    assert pe["tip_over_L"][0] == pytest.approx(1.0, abs=0.01)  # barely started to fall
    assert peer["rodbench_tip_error_over_L"] < 0.02
    assert peer["time_ratio_pyelastica_over_rodbench"] > 0


def test_bench_stability_quick_writes_the_report(tmp_path, capsys):
    assert bench_main(["bench", "stability", "--quick", "--samples", "60", "--seed", "1",
                  "--out", str(tmp_path)]) == 0
    assert "SILENT FAILURES" in capsys.readouterr().out
    assert (tmp_path / "stability.md").exists()
    data = json.loads((tmp_path / "stability.json").read_text())
    assert data["benchmark"] == "stability" and data["samples"] == 60 and data["seed"] == 1
    counts = data["counts"]
    assert counts["ok"] + counts["not_converged"] + counts["unstable"] + counts["silent"] == 60
    assert counts["silent"] == 0 and data["silent_failures"] == []
    assert sum(sum(v.values()) for v in data["by_kind"].values()) == 60
    assert sum(sum(v.values()) for v in data["by_length_over_lgb"].values()) == 60
    for key in ("solve_s", "check_s", "wall_s", "iterations_max", "worst_residual", "worst_eig"):
        assert key in data
    assert all({"index", "n_nodes", "dl_over_lgb", "theta0", "residual", "eig_min_rel"}
               <= r.keys() for r in data["worst_residual"] + data["worst_eig"])
    assert MACHINE_KEYS <= data["machine"].keys()


def _state(n: int, seed: int):
    rng = np.random.default_rng(seed)
    theta = 0.3 + np.concatenate(([0.0], np.cumsum(rng.uniform(-1.0, 1.0, n - 2))))
    return theta, 2.0 * np.tan(0.5 * rng.uniform(-2.0, 2.0, n - 2)), 0.5 * 0.3**3


def test_independent_gradient_is_the_gradient_of_the_energy():
    theta, kappabar, gamma = _state(9, 0)
    grad, _ = stability.numpy_gradient(theta, kappabar, gamma)
    h = 1e-6
    fd = []
    for j in range(1, theta.size):
        step = np.zeros_like(theta)
        step[j] = h
        fd.append((stability.numpy_energy(theta + step, kappabar, gamma)
                   - stability.numpy_energy(theta - step, kappabar, gamma)) / (2 * h))
    np.testing.assert_allclose(grad, fd, rtol=1e-6, atol=1e-7)


def test_dense_and_tridiagonal_hessians_agree(monkeypatch):
    theta, kappabar, gamma = _state(40, 1)
    dense = stability._smallest_eigenvalue(theta, kappabar, gamma)
    monkeypatch.setattr(stability, "DENSE_MAX_NODES", 10)
    band = stability._smallest_eigenvalue(theta, kappabar, gamma)
    assert (dense["hessian"], band["hessian"]) == ("dense", "tridiagonal")
    assert band["eig_min_rel"] == pytest.approx(dense["eig_min_rel"], rel=1e-9)
    assert dense["asymmetry"] < 1e-12 and band["asymmetry"] < 1e-12


def test_independent_check_accepts_solutions_and_refutes_non_equilibria():
    case = stability.RandomRod(np.linspace(-0.5, 0.5, 48), 0.08, 0.2, index=0, kind="smooth")
    eq = rodbench.solve_static(case.natural, case.dl_over_lgb, case.theta0)
    assert eq.ok and not stability.independent_check(case, eq.turning, eq.xy)["refuted"]
    moved = eq.turning.copy()
    moved[10] += 1e-4
    check = stability.independent_check(case, moved, rodbench.turning_to_xy(moved, 0.2))
    assert check["refuted"] and "residual" in check["reasons"][0]
    wrong_xy = stability.independent_check(case, eq.turning, eq.xy + 0.01)
    assert wrong_xy["refuted"]


def test_independent_check_refutes_an_unstable_equilibrium():
    # a straight rod standing up is an equilibrium; it buckles under its weight for L/L_gb > 2.5
    n = 51
    up = stability.RandomRod(np.zeros(n - 2), 5.0 / (n - 1), math.pi / 2, index=0, kind="straight")
    check = stability.independent_check(up, np.zeros(n - 2), rodbench.turning_to_xy(
        np.zeros(n - 2), math.pi / 2))
    assert check["residual"] < 1e-12 and check["eig_min_rel"] < 0 and check["refuted"]


@pytest.mark.slow
def test_bench_branch_quick_writes_the_report(tmp_path, capsys, monkeypatch):
    checkout = Path(rodbench.__file__).resolve().parents[1]
    monkeypatch.chdir(checkout)  # the edge sample's reference answers are under ./reports
    assert bench_main(["bench", "branch", "--quick", "--samples", "4", "--baseline", str(checkout),
                  "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "loading-branch benchmark" in out and "## Edge sample" in out
    data = json.loads((tmp_path / "branch.json").read_text())
    assert data["benchmark"] == "branch" and data["counts"]["rods"] == 4
    assert data["counts"]["disagreements"] == len(data["disagreements"]) == 0
    assert data["counts"]["not_ok"] == 0 and data["counts"]["compared"] >= 1
    for row in data["timings"].values():
        assert row["current"] > 0 and row["baseline"] > 0
    assert data["baseline"].startswith("commit ") and str(checkout) not in data["baseline"]
    edge = data["edge"]
    assert {r["source"] for r in edge["rods"]} == {"reference", "fresh", "long cma-es"}
    assert sum(c["rods"] for c in edge["counts"].values()) == edge["total"]["rods"] == len(
        edge["rods"])
    for r in edge["rods"]:
        assert r["problem"] and r["solver"] and isinstance(r["seed"], int)
        assert r["disagreement"] == (r["refs_agree"] and not r["fold"]
                                     and r["distance"] > data["agree"])


def test_bench_branch_rejects_a_baseline_that_is_no_checkout(tmp_path):
    with pytest.raises(rodbench.InputError, match="not a rodbench checkout"):
        bench_main(["bench", "branch", "--quick", "--samples", "1", "--baseline", str(tmp_path),
               "--out", str(tmp_path)])

def test_objective_bench_reports_its_ratios(tmp_path):
    from rodbench.studies.objective import NODES, run_objective

    data = run_objective(1, quick=True, out=str(tmp_path))
    assert [r["n_nodes"] for r in data["rows"]] == list(NODES)
    for r in data["rows"]:
        assert r["call_ratio"] == pytest.approx(r["objective_call_s"] / r["solve_static_s"])
        assert r["batch_speedup"] == pytest.approx(r["one_by_one_s"] / r["objective_batch_s"])
        assert all(r[k] > 0 for k in r if k.endswith("_s"))
    assert "call overhead" in (tmp_path / "objective.md").read_text()
    assert json.loads((tmp_path / "objective.json").read_text())["rows"][0]["n_nodes"] == 64


def test_bench_spaces_quick_writes_one_run_per_curve_space_and_solver(tmp_path, capsys):
    assert bench_main(["bench", "spaces", "--quick", "--out", str(tmp_path)]) == 0
    assert "arcs" in capsys.readouterr().out
    data = json.loads((tmp_path / "spaces.json").read_text())
    runs = {(r["curve"], r["space"], r["solver"]) for r in data["results"]}
    assert len(runs) == len(data["results"]) == 4 * 2 * 2  # curves x (arcs:2, spline:2) x solvers
    assert all(r["n_evals"] <= data["budget_evals"] and r["error"] >= 0 for r in data["results"])
    assert (tmp_path / "spaces.md").read_text().startswith("# rodbench design-space benchmark")


def test_bench_convergence_shows_second_order_in_every_scene(tmp_path):
    from rodbench.studies.convergence import run_convergence, scenes

    data = run_convergence(quick=True, out=str(tmp_path))
    rows = data["results"]
    assert [row["scene"] for row in rows] == list(scenes())
    for row in rows:
        assert row["ok"] and min(row["orders"]) > 1.8, row
        assert row["errors"][1] < 1e-3  # 41 nodes: within 1e-3 L even unextrapolated
    assert (tmp_path / "convergence.md").is_file() and (tmp_path / "convergence.json").is_file()
