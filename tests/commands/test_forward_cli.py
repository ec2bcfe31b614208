"""The ``forward`` command: round trips and one clear sentence for every bad input."""

from __future__ import annotations

import importlib
import subprocess
import sys

import numpy as np
import pytest
from shared_inputs import FORWARD_BAD, write_text

import rodbench
from rodbench.cli import main


@pytest.fixture
def natural_csv(tmp_path):
    xy = rodbench.turning_to_xy(np.linspace(0.0, 0.3, 28), theta0=0.4, dl=0.01, origin=(2, 3))
    path = tmp_path / "natural.csv"
    rodbench.write_shape_csv(path, xy)
    return path, xy


def test_forward_writes_the_static_shape_in_the_input_frame(natural_csv, tmp_path):
    path, xy = natural_csv
    out = tmp_path / "deformed.csv"
    assert main([*map(str, ("forward", path, "-o", out)), "--dl-over-lgb", "0.2"]) == 0
    deformed = rodbench.read_shape_csv(out)
    _, turning, dl = rodbench.xy_to_turning(xy)
    eq = rodbench.solve_static(turning, 0.2, 0.4)
    np.testing.assert_allclose(deformed, xy[0] + dl * eq.xy, atol=1e-12)
    np.testing.assert_allclose(deformed[:2], xy[:2], atol=1e-12)  # same node 0 and first edge


def test_physical_inputs_give_the_continuous_rod_and_a_ratio_the_discrete_one(natural_csv,
                                                                           tmp_path):
    path, _ = natural_csv
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    ratio = rodbench.dl_over_lgb_from_physical(1e8, 1e-3, 1000, 0.01)
    main(["forward", str(path), "-o", str(a), "--dl-over-lgb", repr(ratio)])
    main(["forward", str(path), "-o", str(b), "--youngs-modulus", "1e8", "--radius", "1e-3",
          "--density", "1000"])
    discrete = rodbench.forward(path, dl_over_lgb=ratio)
    made = rodbench.forward(path, rod=rodbench.Rod(1e8, 1e-3, 1000.0))
    np.testing.assert_allclose(rodbench.read_shape_csv(a), discrete.xy, atol=1e-12)
    np.testing.assert_allclose(rodbench.read_shape_csv(b), made.xy, atol=1e-12)
    assert discrete.discretisation_error is None and made.discretisation_error < 1e-4
    length = made.natural_shape.length
    assert 0.0 < np.abs(made.xy - discrete.xy).max() < 0.1 * length  # first order apart


def test_forward_round_trips_through_the_closed_form_inverse(tmp_path):
    from rodbench.inverse.closed_form import natural_from_target

    target = rodbench.solve_static(np.full(30, 0.05), 0.15).xy
    natural = rodbench.turning_to_xy(natural_from_target(target, 0.15).natural)
    rodbench.write_shape_csv(tmp_path / "n.csv", natural)
    main(["forward", str(tmp_path / "n.csv"), "-o", str(tmp_path / "d.csv"),
          "--dl-over-lgb", "0.15"])
    np.testing.assert_allclose(rodbench.read_shape_csv(tmp_path / "d.csv"), target, atol=1e-9)


def test_resample_option_accepts_irregular_input(tmp_path):
    s = np.sort(np.random.default_rng(0).uniform(0, 1, 40))
    rodbench.write_shape_csv(tmp_path / "irregular.csv", np.column_stack([s, 0.1 * s**2]))
    args = ["forward", str(tmp_path / "irregular.csv"), "-o", str(tmp_path / "d.csv"),
            "--dl-over-lgb", "0.1"]
    assert main(args) == 2
    assert main([*args, "--resample", "25"]) == 0
    assert rodbench.read_shape_csv(tmp_path / "d.csv").shape == (25, 2)


@pytest.mark.parametrize("case", sorted(FORWARD_BAD))
def test_bad_input_gives_one_sentence_and_nonzero_exit(case, tmp_path, capsys):
    make, extra, message = FORWARD_BAD[case]
    out = tmp_path / "out.csv"
    out.write_text("keep me")
    status = main(["forward", make(tmp_path), "-o", str(out), *extra])
    err = capsys.readouterr().err.strip()
    assert status != 0
    assert message in err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert out.read_text() == "keep me"  # nothing already written is lost


def test_unconverged_solve_says_what_was_tried(tmp_path, capsys, monkeypatch):
    forward = importlib.import_module("rodbench.pipeline.deformed")

    def no_convergence(turning, ratio, theta0):
        return rodbench.solve_static(turning, ratio, theta0, max_iter=0)

    monkeypatch.setattr(forward, "solve_static", no_convergence)
    path = write_text(tmp_path, "x,y\n0,0\n1,0\n2,0\n3,0\n4,0\n")
    status = main(["forward", path, "-o", str(tmp_path / "o.csv"), "--dl-over-lgb", "0.5"])
    err = capsys.readouterr().err
    assert status == 3
    assert "did not converge" in err and "continuation" in err
    assert not (tmp_path / "o.csv").exists()


def test_module_entry_point_runs_without_traceback(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "rodbench", "forward", str(tmp_path / "missing.csv"), "-o",
         str(tmp_path / "o.csv"), "--dl-over-lgb", "0.1"],
        capture_output=True, text=True, check=False,
    )
    assert result.returncode == 2
    missing = tmp_path / "missing.csv"
    assert result.stderr.strip() == f"rodbench forward: error: {missing}: no such file"
