"""Paper figures that run solvers (Fig. 7, 8, 9) on small cases, and the DER objective."""

from __future__ import annotations

import numpy as np
import pytest

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.suites import get_problem
from rodbench.paper import fig7, fig8, fig9
from rodbench.paper._plot import save
from rodbench.paper.figures import FIGURES


def _written(tmp_path, stem):
    assert (tmp_path / f"{stem}.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / f"{stem}.svg").stat().st_size > 0


def test_solver_figures_are_registered_after_the_others():
    assert list(FIGURES) == ["fig2", "fig3", "fig6", "fig7", "fig8", "fig9"]


def test_objective_der_model_runs_the_paper_forward_model_and_static_stays_the_default():
    problem = get_problem("paper-special/parabola")
    static = Objective(problem)
    der = Objective(problem, model="der", der_options=fig9.der_options(problem))
    assert static.model.name == "static" and static(problem.natural) < 1e-12
    value = der(problem.natural)
    assert 1e-6 < value < 1e-4  # stretching at r/dl = 0.1 on a soft rod, no penalty
    assert der.budget.n_evals == 1 and der.best_error == value
    tail = problem.n_nodes - 5
    assert der.subrod(problem.natural[tail:], tail) < 1e-4 and der.budget.n_evals == 2
    with pytest.raises(ValueError, match="forward model"):
        Objective(problem, model="elastica")


def test_bottom_up_with_the_der_model_in_its_objective():
    problem = get_problem("paper-special/parabola")
    variant = fig9.Variant("der-2", "bottom-up, DER", "bottom-up", {"e_tol": 1e-6, "iter_lim": 2,
                                                            "sweeps": 1, "checkpoints": 0}, "der")
    run = fig9.run_variant(problem, variant)
    assert run.n_evals == (problem.n_nodes - 2) * 61
    assert 1e-5 < run.der_error < 1e-3 and 1e-5 < run.static_error < 1e-3


def test_fig7_designs_a_random_rod_with_both_solvers(tmp_path):
    (d,) = fig7.compute(cases=("random-smooth/02",))
    for result in d.results.values():
        assert result.score.error < 1e-9 and result.score.natural_error < 1e-9
    assert d.results["bottom-up"].n_evals > 1000 and d.results["statics"].n_evals == 0
    assert 0 < d.deformation < 0.1
    np.testing.assert_allclose(d.deformed["statics"], d.problem.target, atol=1e-6)
    save(fig7.plot([d]), tmp_path, "fig7")
    _written(tmp_path, "fig7")
    text = fig7.summary([d])
    assert text.startswith("## Fig. 7") and "| `random-smooth/02` | 34 |" in text


def test_fig8_reports_the_certificate_of_each_curve(tmp_path):
    (d,) = fig8.compute(cases=("paper-special/parabola",))
    assert d.problem.feasible and d.results["bottom-up"].score.error < 1e-9
    save(fig8.plot([d]), tmp_path, "fig8")
    _written(tmp_path, "fig8")
    text = fig8.summary([d])
    assert "III, parabola (eq. 19) | 26 |" in text and "every curve is held" in text


def test_fig9_static_variants_on_the_stiffest_rod(tmp_path):
    keys = ("bottom-up", "statics", "static-3")
    variants = tuple(v for v in fig9.VARIANTS if v.key in keys)
    (case,) = fig9.compute(cases=("tendril-sweep/E7",), der_cases=(), variants=variants)
    runs = case.runs
    assert set(runs) == set(keys)
    assert runs["bottom-up"].static_error < 1e-9 and runs["statics"].static_error < 1e-9
    assert 1e-7 < runs["bottom-up"].der_error < 1e-5  # the DER model's own offset
    assert 1e-6 < runs["static-3"].static_error < 1e-3  # the paper-like search's floor
    save(fig9.plot([case], variants), tmp_path, "fig9")
    _written(tmp_path, "fig9")
    text = fig9.summary([case])
    assert "| E7 | 5e+09 | 0.0250 | held and reached |" in text
    # without the DER-in-the-loop searches the text says so, and has no column for them
    assert "`rodbench paper --full` adds them" in text and "DER, iter_lim 5" not in text


def test_fig9_statics_on_a_rod_that_holds_no_tendril_spends_its_stated_budget():
    """Its refinement restarts until the budget ends it: the figure's budget, not 100 000."""
    problem = get_problem("tendril-sweep/E1")
    d = fig7.design(problem, solvers=("statics",), budgets={"statics": 40})
    result = d.results["statics"]
    assert not problem.feasible
    assert result.status == "budget" and result.n_evals == 40
    assert result.score.error < 0.5  # the refinement improved on the straight rod
