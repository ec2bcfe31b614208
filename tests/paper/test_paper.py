"""Paper figures that need no solver (Fig. 2, 3, 6) and the ``paper`` command."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from rodbench.cli import _Parser
from rodbench.commands import paper as paper_command
from rodbench.defaults import BLAS_THREADS
from rodbench.errors import InputError
from rodbench.paper import fig2, fig3, fig6
from rodbench.paper._plot import FigureResult
from rodbench.paper.figures import FIGURES, make_figures


def test_fig2_deviation_of_31_nodes_is_just_under_the_papers_bound():
    result = fig2.compute(youngs_moduli=(1e10,), nodes=(31, 61, 301))
    deviation = result.deviation[0]
    assert 0.05 < deviation[0] < 0.06
    assert deviation[0] > deviation[1] > deviation[2] == 0.0
    assert abs(result.lgb[0] - 0.5034) < 1e-4
    assert result.elastica_gap[0, -1] < 1e-3 < result.elastica_gap[0, 0]


def test_fig3_error_is_not_monotonic_in_the_number_of_true_angles():
    (result,) = fig3.compute(cases=("random-smooth/fig3-n33",))
    assert result.errors.size == 32 and result.errors[-1] < 1e-12
    assert result.increases > 0 and result.ok.all()


def test_fig6_gap_matches_the_papers_description_with_the_corrected_k1():
    stiff, soft = fig6.compute(n_points=2001)
    assert stiff.band is None and soft.band is not None
    lo, hi = soft.band
    assert 0.0 < lo < hi < math.pi / 2
    assert abs(lo - 0.3696) < 5e-3 and abs(hi - 1.2612) < 5e-3
    for m in (stiff, soft):
        np.testing.assert_array_equal(m.stable, m.curvature_test)


def test_paper_command_writes_figures_and_keeps_earlier_readme_sections(tmp_path, capsys):
    def run(*argv):
        parser = _Parser(prog="rodbench")
        paper_command.register(parser.add_subparsers(dest="command", parser_class=_Parser))
        args = parser.parse_args(["paper", "--out", str(tmp_path), *argv])
        return args.func(args)

    assert run("--figures", "fig6") == 0
    err = capsys.readouterr().err
    assert f"into {tmp_path}" in err and re.search(r"^fig6: \d+\.\d s, ", err, re.M)
    assert run("--figures", "fig3") == 0
    for name in ("fig3", "fig6"):
        assert (tmp_path / f"{name}.png").read_bytes()[:4] == b"\x89PNG"
        assert (tmp_path / f"{name}.svg").exists()
    readme = (tmp_path / "README.md").read_text()
    assert readme.index("## Fig. 3") < readme.index("## Fig. 6") and "## Fig. 2" not in readme
    assert "wrote" in capsys.readouterr().out
    with pytest.raises(InputError, match="no paper figure fig99"):
        run("--figures", "fig99")
    assert list(FIGURES)[:3] == ["fig2", "fig3", "fig6"]


def test_paper_writes_outside_the_tracked_files_unless_told():
    parser = _Parser(prog="rodbench")
    paper_command.register(parser.add_subparsers(dest="command", parser_class=_Parser))
    args = parser.parse_args(["paper"])
    assert args.output == "results/paper" and not args.full
    assert parser.parse_args(["paper", "-o", "reports/paper", "--full"]).full


def test_figures_are_made_with_one_blas_thread(tmp_path, monkeypatch):
    """The refinements' small dense solves run single-threaded, as in the runner's workers."""
    seen = []

    def probe(out_dir):
        seen.extend(p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas")
        return FigureResult("probe", [], "## probe")

    monkeypatch.setitem(FIGURES, "probe", probe)
    make_figures(tmp_path, ["probe"])
    assert seen and set(seen) == {BLAS_THREADS} == {1}


def test_every_command_runs_with_one_blas_thread(monkeypatch, capsys):
    """``rodbench COMMAND`` limits BLAS as the figures do (a design's Levenberg-Marquardt steps
    are small dense solves too)."""
    from rodbench import cli
    from rodbench.commands import list as list_command

    seen = []

    def probe(args):
        seen.extend(p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas")
        return 0

    real = list_command.register

    def register(subparsers):
        real(subparsers)
        subparsers.choices["list"].set_defaults(func=probe)

    monkeypatch.setattr(list_command, "register", register)
    assert cli.main(["list", "solvers"]) == 0
    assert seen and set(seen) == {BLAS_THREADS}
