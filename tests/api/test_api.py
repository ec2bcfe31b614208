"""The Python API against the command line: the same outputs and the same error sentences.

``rodbench design`` and ``rodbench forward`` are thin wrappers of :func:`rodbench.design` and
:func:`rodbench.forward`. Every bad input of the command-line tests is given to both here: the
function raises an :class:`InputError` whose sentence is exactly what the command prints.
"""

from __future__ import annotations

import importlib
import json

import numpy as np
import pytest
from shared_inputs import FORWARD_BAD, NATURAL, ORIGIN, RATIO, THETA0

import rodbench
from rodbench import InputError, Rod, cli
from rodbench.model.parameters import dl_over_lgb_from_physical

PHYSICAL = {"--youngs-modulus": "youngs_modulus", "--radius": "radius", "--density": "density",
            "--gravity": "gravity"}


def keywords(options: list[str]) -> dict:
    """The keywords of the Python call that the command-line options ask for."""
    values = dict(zip(options[::2], options[1::2], strict=True))
    kwargs: dict = {}
    physical = {PHYSICAL[k]: float(v) for k, v in values.items() if k in PHYSICAL}
    if physical:
        kwargs["rod"] = physical
    for option, value in values.items():
        if option in PHYSICAL:
            continue
        name = option.lstrip("-").replace("-", "_")
        kwargs[name] = value if name == "solver" else float(value)
    for name in ("budget_evals", "seed"):
        if name in kwargs:
            kwargs[name] = int(kwargs[name])
    return kwargs


def python_error(function, source, options: list[str]) -> str:
    """The sentence of the InputError that the Python call raises."""
    with pytest.raises(InputError) as exc:
        function(source, **keywords(options))
    return str(exc.value)


def cli_error(capsys, command: str, source, options: list[str], output) -> str:
    status = cli.main([command, str(source), "-o", str(output), *options])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1
    prefix = f"rodbench {command}: error: "
    assert err.startswith(prefix)
    return err[len(prefix):].rstrip("\n")


@pytest.mark.parametrize("case", sorted(FORWARD_BAD))
def test_forward_bad_inputs_give_the_same_sentence(case, tmp_path, capsys):
    make, options, message = FORWARD_BAD[case]
    source = make(tmp_path)
    sentence = cli_error(capsys, "forward", source, options, tmp_path / "out.csv")
    assert message in sentence
    assert python_error(rodbench.forward, source, options) == sentence


DESIGN_BAD_OPTIONS = [
    ["--dl-over-lgb", "-1"],
    [],
    ["--dl-over-lgb", "0.1", "--youngs-modulus", "1e9"],
    ["--dl-over-lgb", "0.1", "--solver", "nope"],
    ["--dl-over-lgb", "0.1", "--budget-evals", "0"],
    ["--dl-over-lgb", "0.1", "--time-limit", "nan"],
    ["--dl-over-lgb", "0.1", "--seed", "-1"],
    ["--youngs-modulus", "1e9", "--radius", "1e-3"],
    ["--youngs-modulus", "1e9", "--radius", "1e-3", "--density", "0"],
]
"""The bad options of ``tests/commands/test_design.py`` (its ``--plot`` folder case is about a
file the command writes, which the function does not), and two of the material."""


@pytest.mark.parametrize("options", DESIGN_BAD_OPTIONS, ids=" ".join)
def test_design_bad_options_give_the_same_sentence(options, target, tmp_path, capsys):
    sentence = cli_error(capsys, "design", target, options, tmp_path / "n.csv")
    assert python_error(rodbench.design, target, options) == sentence


@pytest.mark.parametrize(
    "content", [None, "a,b\n1,2\n", "x,y\n0,0\n1,0\n", "x,y\n0,0\n1,0\nfoo,1\n",
                "x,y\n0,0\n1,0\n1,0\n"],
)
def test_design_bad_targets_give_the_same_sentence(content, tmp_path, capsys):
    path = tmp_path / "target.csv"
    if content is not None:
        path.write_text(content)
    options = ["--dl-over-lgb", "0.1"]
    sentence = cli_error(capsys, "design", path, options, tmp_path / "n.csv")
    assert python_error(rodbench.design, path, options) == sentence


def test_design_gives_what_the_command_writes(target, tmp_path, capsys):
    out = tmp_path / "natural.csv"
    options = ["--youngs-modulus", "1e9", "--radius", "1e-3", "--density", "1000"]
    assert cli.main(["design", str(target), "-o", str(out), *options, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    result = rodbench.design(target, rod=Rod(1e9, 1e-3, 1000.0))
    np.testing.assert_array_equal(rodbench.read_shape_csv(out), result.natural_xy)
    expected = {k: v for k, v in result.to_dict().items() if k != "wall_time_s"}
    assert {k: v for k, v in summary.items() if k != "wall_time_s"} == expected
    from_array = rodbench.design(rodbench.read_shape_csv(target), rod=Rod(1e9, 1e-3, 1000.0))
    np.testing.assert_array_equal(from_array.natural_xy, result.natural_xy)
    truth = rodbench.turning_to_xy(NATURAL, THETA0, 0.01, ORIGIN)
    # with a material the points are samples of the smooth curve through them, a little longer
    # than the polyline: dl is that curve's length over N - 1
    ratio = dl_over_lgb_from_physical(1e9, 1e-3, 1000.0, 0.01)
    assert 1.0 < result.dl_over_lgb / ratio < 1.01
    assert result.reached and result.max_deviation < 1e-4 <= result.tolerance
    assert 0.0 < summary["discretisation_error"] < 1e-4
    assert result.stable_target and result.holds_margin
    exact = rodbench.design(target, dl_over_lgb=RATIO)
    assert np.abs(exact.natural_xy - truth).max() < 1e-12


@pytest.mark.slow
def test_forward_gives_what_the_command_writes(tmp_path, capsys):
    natural = rodbench.turning_to_xy(np.linspace(0.0, 0.3, 28), theta0=0.4, dl=0.01,
                                     origin=(2, 3))
    path = tmp_path / "natural.csv"
    rodbench.write_shape_csv(path, natural)
    for model in ("static", "der"):
        out = tmp_path / f"{model}.csv"
        assert cli.main(["forward", str(path), "-o", str(out), "--dl-over-lgb", "0.2",
                         "--model", model]) == 0
        result = rodbench.forward(path, dl_over_lgb=0.2, model=model)
        np.testing.assert_array_equal(rodbench.read_shape_csv(out), result.xy)
        assert result.ok and f"tip moved {result.tip_displacement:.4g}" in capsys.readouterr().out
    result = rodbench.forward(natural, dl_over_lgb=0.2)
    np.testing.assert_allclose(result.xy[:2], natural[:2], atol=1e-12)  # clamp kept
    eq = rodbench.solve_static(np.linspace(0.0, 0.3, 28), 0.2, 0.4)
    np.testing.assert_allclose(result.xy, natural[0] + 0.01 * eq.xy, atol=1e-12)


def test_rod_is_the_ratio_of_its_material():
    rod = Rod(1e8, 1e-3, 1000.0)
    assert rod.dl_over_lgb(0.01) == dl_over_lgb_from_physical(1e8, 1e-3, 1000.0, 0.01)
    assert rod.gravito_bending_length == pytest.approx(0.1084, abs=1e-4)  # paper Fig. 2
    assert Rod(1e8, 1e-3, 1000.0, gravity=9.8 / 8).dl_over_lgb(0.01) == pytest.approx(
        rod.dl_over_lgb(0.01) / 2, rel=1e-12)  # L_gb ~ g^(-1/3)
    with pytest.raises(InputError, match="radius must be positive and finite"):
        Rod(1e8, -1e-3, 1000.0)
    with pytest.raises(InputError, match=r"rod must be a rodbench\.Rod"):
        rodbench.forward([[0, 0], [1, 0], [2, 0]], rod=0.1)
    with pytest.raises(InputError, match="a rod has no modulus"):
        rodbench.forward([[0, 0], [1, 0], [2, 0]], rod={"modulus": 1e9})
    fields = {"youngs_modulus": 1e8, "radius": 1e-3, "density": 1000.0}
    straight = [[0, 0], [0.01, 0], [0.02, 0], [0.03, 0]]
    np.testing.assert_array_equal(rodbench.forward(straight, rod=fields).xy,
                                  rodbench.forward(straight, rod=rod).xy)


def test_noise_and_margin_options(tmp_path):
    upright = np.column_stack([np.zeros(12), np.arange(12.0)])  # a straight column, dl = 1
    lo, hi = 0.05, 1.0  # bisect for the ratio at which the column buckles
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        bent = np.abs(rodbench.solve_static(np.zeros(10), mid, np.pi / 2).turning).max() > 1e-9
        lo, hi = (lo, mid) if bent else (mid, hi)
    critical = lo
    below = critical * (1 - 2e-3)
    held = rodbench.design(upright, dl_over_lgb=below, solver="statics", margin=0.0)
    assert held.stable_target and held.holds_margin and held.margin == 0.0
    assert held.margin_error == held.error < 1e-15
    lost = rodbench.design(upright, dl_over_lgb=below, solver="statics", margin=0.05)
    assert lost.error == held.error and lost.margin_error > 0.1  # 5% softer: it buckles
    assert not lost.holds_margin
    kept = rodbench.design(upright, dl_over_lgb=0.5 * critical, solver="statics", margin=0.05)
    assert kept.holds_margin and kept.margin_error < 1e-12  # the straight column stays up
    assert rodbench.design(upright, dl_over_lgb=0.5 * critical).margin == 0.01  # the default
    with pytest.raises(InputError, match="noise must be"):
        rodbench.design(upright, dl_over_lgb=0.1, noise=-0.01)
    with pytest.raises(InputError, match="margin must be"):
        rodbench.design(upright, dl_over_lgb=0.1, margin=1.5)
    rng = np.random.default_rng(1)
    clean = rodbench.forward(rodbench.turning_to_xy(np.full(39, 0.02)), dl_over_lgb=0.1)
    noisy = rodbench.turning_to_xy(clean.equilibrium.turning + rng.normal(0.0, 0.02, 39))
    exact = rodbench.design(noisy, dl_over_lgb=0.1, noise=0.0)
    smooth = rodbench.design(noisy, dl_over_lgb=0.1, noise=0.05)
    assert exact.error < 1e-10 and smooth.error < 1e-10  # each designs the rod it fitted
    assert np.abs(exact.target - noisy).max() < 1e-12 < 1e-3 < np.abs(smooth.target - noisy).max()
    assert smooth.measurement["alpha"] > 0 == exact.measurement["alpha"]
    roughness = [np.abs(np.diff(r.natural_turning, 2)).mean() for r in (exact, smooth)]
    assert roughness[1] < 0.2 * roughness[0]


def test_design_plot_draws_both_panels(target):
    from matplotlib.figure import Figure

    result = rodbench.design(target, dl_over_lgb=RATIO)
    fig = result.plot()
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    lines = fig.axes[0].get_lines()
    np.testing.assert_array_equal(lines[0].get_xydata(), result.target)
    np.testing.assert_array_equal(lines[2].get_xydata(), result.natural_xy)
    ax = Figure().subplots()
    assert result.plot(ax) is ax.figure and len(ax.get_lines()) == 3


def _overlapping_tick_labels(fig) -> list[tuple[str, str]]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer, pairs = canvas.get_renderer(), []
    for axis in [a for ax in fig.axes for a in (ax.xaxis, ax.yaxis)]:
        labels = [t for t in axis.get_ticklabels() if t.get_visible() and t.get_text()]
        boxes = [t.get_window_extent(renderer) for t in labels]
        pairs += [(labels[i].get_text(), labels[j].get_text()) for i in range(len(boxes))
                  for j in range(i + 1, len(boxes)) if boxes[i].overlaps(boxes[j])]
    return pairs


@pytest.mark.parametrize(("scale", "shift", "turn"), [(1.0, 0.0, 0.0), (1e-3, 0.0, 0.0),
                                                      (1e3, 123456.0, 0.0), (1.0, 0.0, -1.5)])
def test_the_design_plot_has_no_overlapping_tick_labels_and_says_its_units(scale, shift, turn):
    sagged = rodbench.forward(rodbench.turning_to_xy(np.full(39, 0.03), dl=0.025),
                              dl_over_lgb=0.02).xy
    c, s = np.cos(turn), np.sin(turn)
    result = rodbench.design(sagged @ np.array([[c, s], [-s, c]]) * scale + shift,
                             dl_over_lgb=0.02)
    fig = result.plot()
    assert _overlapping_tick_labels(fig) == []
    shapes, angles = fig.axes
    assert (shapes.get_xlabel(), shapes.get_ylabel()) == ("x, the target's units",
                                                          "y, the target's units")
    assert angles.get_ylabel() == "turning angle, rad"
    made = rodbench.design(sagged * 0.2, rod=rodbench.Rod(1e8, 1e-3, 1000.0))
    assert made.plot().axes[0].get_xlabel() == "x, m"  # a material: SI units


def test_an_unconverged_solve_is_the_same_error_and_never_ok(tmp_path, capsys, monkeypatch):
    module = importlib.import_module("rodbench.pipeline.deformed")

    def no_convergence(turning, ratio, theta0):
        return rodbench.solve_static(turning, ratio, theta0, max_iter=0)

    monkeypatch.setattr(module, "solve_static", no_convergence)
    path = tmp_path / "straight.csv"
    path.write_text("x,y\n0,0\n1,0\n2,0\n3,0\n4,0\n")
    assert cli.main(["forward", str(path), "-o", str(tmp_path / "o.csv"),
                     "--dl-over-lgb", "0.5"]) == 3
    sentence = capsys.readouterr().err.removeprefix("rodbench forward: error: ").rstrip("\n")
    with pytest.raises(rodbench.SolveError) as exc:
        rodbench.forward(path, dl_over_lgb=0.5)
    assert str(exc.value) == sentence and "did not converge" in sentence
    flagged = rodbench.forward(path, dl_over_lgb=0.5, check=False)
    assert not flagged.ok and not flagged.converged and flagged.message == sentence


def test_the_old_margin_name_still_answers_with_a_warning():
    natural = rodbench.turning_to_xy(0.2 * np.sin(np.linspace(0.0, 2.0, 10)), theta0=0.2,
                                     dl=0.01)
    result = rodbench.design(rodbench.forward(natural, dl_over_lgb=0.1).xy, dl_over_lgb=0.1)
    with pytest.warns(DeprecationWarning, match="holds_margin"):
        assert result.margin_held is result.holds_margin is True
    assert result.to_dict()["margin_held"] is result.to_dict()["holds_margin"] is True
