"""The ``design`` command: its options, outputs and error handling."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shared_inputs import DL, NATURAL, ORIGIN, RATIO, THETA0

import rodbench
from rodbench import cli
from rodbench.model.geometry import read_shape_csv, turning_to_xy, write_shape_csv
from rodbench.model.parameters import dl_over_lgb_from_physical


def test_design_recovers_the_natural_shape(tmp_path, target, run_cli):
    out_csv = tmp_path / "natural.csv"
    status, out, err = run_cli("design", target, "-o", out_csv, "--dl-over-lgb", RATIO, "--json")
    assert status == 0 and err == ""
    summary = json.loads(out)
    assert set(summary) == {"solver", "status", "n_nodes", "dl_over_lgb", "error",
                            "max_deviation", "length", "stable_target", "reached",
                            "reach_distance", "reach_distance_units", "tolerance",
                            "closed_form", "verdict", "margin", "holds_margin", "margin_held",
                            "margin_error", "max_strain", "n_evals", "wall_time_s", "message",
                            "noise", "noise_estimated", "clamp_point", "clamp_angle",
                            "clamp_fitted", "node_to_node", "alpha", "natural_self_contact",
                            "deformed_self_contact", "self_contact"}
    assert summary["holds_margin"] is True and summary["n_nodes"] == NATURAL.size + 2
    assert summary["solver"] == "gauss-newton"
    assert summary["stable_target"] is True and summary["reached"] is True
    assert summary["verdict"] == "" and summary["max_strain"] is None  # no radius known
    assert summary["length"] == pytest.approx((NATURAL.size + 1) * DL, rel=1e-12)
    assert summary["noise"] == 0.0 and summary["node_to_node"] is True
    assert np.allclose(summary["clamp_point"], ORIGIN, rtol=0, atol=1e-13)
    assert abs(summary["clamp_angle"] - THETA0) < 1e-13
    assert summary["error"] < 1e-13 and summary["max_deviation"] < 1e-12
    expected = turning_to_xy(NATURAL, THETA0, DL, ORIGIN)
    assert np.allclose(read_shape_csv(out_csv), expected, rtol=0, atol=1e-12)


def test_physical_inputs_and_other_solvers(tmp_path, target, run_cli):
    youngs = 1e9
    status, out, _ = run_cli("design", target, "-o", tmp_path / "n.csv", "--youngs-modulus", youngs,
                             "--radius", 1e-3, "--density", 1000, "--solver", "statics")
    assert status == 0
    # the rod a person makes: dl is the smooth curve's length over N - 1, a little over DL
    made = rodbench.design(target, rod=rodbench.Rod(youngs, 1e-3, 1000.0), solver="statics")
    ratio = dl_over_lgb_from_physical(youngs, 1e-3, 1000.0, DL)
    assert 1.0 < made.dl_over_lgb / ratio < 1.01 and made.reached
    assert f"dl/L_gb = {made.dl_over_lgb:.4g}" in out and "solver statics" in out
    status, out, _ = run_cli("design", target, "-o", tmp_path / "b.csv", "--dl-over-lgb", RATIO,
                             "--solver", "bottom-up", "--budget-evals", 50, "--json")
    summary = json.loads(out)
    assert summary["n_evals"] <= 50 and status == (0 if summary["reached"] else 5)


def test_infeasible_target_says_so_and_still_writes(tmp_path, run_cli):
    path = tmp_path / "curl.csv"
    write_shape_csv(path, DL * turning_to_xy(np.full(6, 0.25)))
    out_csv = tmp_path / "natural.csv"
    status, out, err = run_cli("design", path, "-o", out_csv, "--dl-over-lgb", 0.6, "--json",
                               "--budget-evals", 1000)
    assert status == 5  # a miss: the design is still written and its summary printed
    summary = json.loads(out)
    assert summary["stable_target"] is False and 0 < summary["error"] < 0.3
    assert summary["n_evals"] == 1000  # further starts spend the budget
    first = err.split("\n")[0]
    assert first.endswith(".") and "no rod can hold" in first
    assert read_shape_csv(out_csv).shape == (8, 2)


def test_resample_and_plot(tmp_path, target, run_cli):
    rng = np.random.default_rng(0)
    irregular = read_shape_csv(target)[::2] + rng.normal(0.0, 1e-4, (10, 2))
    irregular[0] = ORIGIN
    path = tmp_path / "measured.csv"
    write_shape_csv(path, irregular)
    plot = tmp_path / "design.png"
    status, _, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--dl-over-lgb", RATIO,
                             "--resample", 15, "--plot", plot)
    assert status == 0, err
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert read_shape_csv(tmp_path / "n.csv").shape == (15, 2)
    status, out, err = run_cli("design", path, "-o", tmp_path / "m.csv", "--dl-over-lgb", RATIO,
                               "--n-nodes", 19, "--json")
    assert status == 0, err
    assert json.loads(out)["node_to_node"] is False
    assert read_shape_csv(tmp_path / "m.csv").shape == (19, 2)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--dl-over-lgb", "-1"], "dl_over_lgb must be positive"),
        ([], "give dl_over_lgb"),
        (["--dl-over-lgb", "0.1", "--youngs-modulus", "1e9"], "not both"),
        (["--dl-over-lgb", "0.1", "--solver", "nope"], "no solver named 'nope'"),
        (["--dl-over-lgb", "0.1", "--budget-evals", "0"], "budget_evals"),
        (["--dl-over-lgb", "0.1", "--time-limit", "nan"], "time_limit"),
        (["--dl-over-lgb", "0.1", "--plot", "no/such/folder/p.png"], "folder does not exist"),
        (["--dl-over-lgb", "0.1", "--margin", "1.5"], "margin must be"),
        (["--dl-over-lgb", "0.1", "--clamp-point", "1"], "clamp_point must be two numbers"),
        (["--dl-over-lgb", "0.1", "--noise", "-1"], "noise must be"),
        (["--dl-over-lgb", "0.1", "--n-nodes", "2"], "n_nodes must be"),
    ],
)
def test_bad_options(tmp_path, target, run_cli, options, message):
    out_csv = tmp_path / "natural.csv"
    status, out, err = run_cli("design", target, "-o", out_csv, *options)
    assert status == 2 and out == ""
    assert err.startswith("rodbench design: error: ") and message in err
    assert err.count("\n") == 1
    assert not out_csv.exists()


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (None, "no such file"),
        ("a,b\n1,2\n", "header"),
        ("x,y\n0,0\n1,0\n", "at least 3 nodes"),
        ("x,y\n0,0\n1,0\nfoo,1\n", "not two numbers"),
    ],
)
def test_bad_target_files(tmp_path, run_cli, content, message):
    path = tmp_path / "target.csv"
    if content is not None:
        path.write_text(content)
    status, _, err = run_cli("design", path, "-o", tmp_path / "n.csv", "--dl-over-lgb", 0.1)
    assert status == 2 and message in err and err.count("\n") == 1


def test_missing_output_option_is_a_usage_error(target, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["design", str(target), "--dl-over-lgb", "0.1"])
    assert exc.value.code == 2


@pytest.mark.parametrize("command", ["design", "forward"])
@pytest.mark.parametrize("output", [["-o", "same.csv"], ["-o", "n.csv", "--plot", "./same.csv"],
                                    ["-o", "n.csv", "--export", "../w/same.csv"],
                                    ["-o", "link.csv"]])
def test_an_output_that_is_an_input_is_refused_and_the_input_kept(command, output, tmp_path,
                                                                   run_cli, monkeypatch):
    work = tmp_path / "w"
    work.mkdir()
    monkeypatch.chdir(work)
    write_shape_csv("same.csv", turning_to_xy(NATURAL, THETA0, DL, ORIGIN))
    (work / "link.csv").symlink_to("same.csv")
    kept = (work / "same.csv").read_bytes()
    if command == "forward" and output[2:3] != []:
        output = ["-o", output[3]]  # forward writes one file
    status, out, err = run_cli(command, "same.csv", *output, "--dl-over-lgb", RATIO)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert "the command reads: writing it would overwrite that file" in err
    assert (work / "same.csv").read_bytes() == kept and not (work / "n.csv").exists()


def test_a_radius_profile_of_another_length_is_refused_saying_how_to_fit_it(tmp_path, run_cli):
    target = tmp_path / "t.csv"
    write_shape_csv(target, turning_to_xy(NATURAL, THETA0, DL, ORIGIN))  # 41 nodes
    profile = tmp_path / "p.csv"
    profile.write_text("radius\n" + "\n".join(["1.0"] * 30) + "\n")
    args = ["design", target, "-o", tmp_path / "n.csv", "--dl-over-lgb", RATIO,
            "--radius-profile", profile]
    status, _, err = run_cli(*args)
    assert status == 2 and not (tmp_path / "n.csv").exists()
    assert f"the radius profile has 30 radii; the rod has {NATURAL.size + 2} nodes" in err
    assert "or the rod 30 nodes (--resample; design: --n-nodes)" in err
    status, out, _ = run_cli(*args, "--n-nodes", 30, "--json")
    assert status in (0, 5) and json.loads(out)["n_nodes"] == 30  # asked for: the profile's
