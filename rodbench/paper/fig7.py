"""Paper Fig. 7: four random smooth rods designed by the bottom-up method, ``statics`` beside.

The paper (section 4.1) draws random smooth natural rods, forward-solves them to their deformed
shapes and designs the natural shape back from the deformed one with its bottom-up method (Algorithm
1), for curves of different N and dl/L_gb. Here the four drawn instances of the paper suite
(``random-smooth/00``..``03``, N = 30..100, dl/L_gb = 0.02..0.2) are designed by ``bottom-up`` (the
paper's method, default search) and by ``statics`` (the closed form of docs/physics.md, section 4),
each through :func:`rodbench.benchmark.solver.run_solver` and scored by the problem: eq. (7) error
of the static forward solve of the design against the target, and the RMS error of the natural
turning angles against the true ones.

The helpers :class:`Design`, :func:`design`, :func:`plot_design` and :func:`machine_line` are
shared with Figs. 8 and 9.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import SolveResult, run_solver
from rodbench.machine import describe_machine
from rodbench.model.geometry import turning_to_xy
from rodbench.model.inextensible import solve_static
from rodbench.paper._plot import FigureResult, save

CASES = ("random-smooth/00", "random-smooth/01", "random-smooth/02", "random-smooth/03")
SOLVERS = ("bottom-up", "statics")
STYLE = {
    "bottom-up": {"color": "tab:red", "ls": "--", "lw": 1.4},
    "statics": {"color": "k", "ls": ":", "lw": 1.4},
}
"""Line style of each solver's design in the panels."""
MARKERS = {
    "bottom-up": {"marker": "o", "mfc": "none", "ms": 4.5},
    "statics": {"marker": ".", "ms": 3},
}
"""Markers on each solver's deformed design, so that coinciding curves stay visible."""
COLUMNS = ("instance", "N", "dl/L_gb", "L/L_gb", "deformation", "bottom-up e", "natural RMS",
           "time (s)", "forward solves", "statics e", "natural RMS", "time (ms)")


@dataclass(frozen=True)
class Design:
    """One problem designed by several solvers."""

    problem: Problem
    results: dict[str, SolveResult]
    deformed: dict[str, np.ndarray]
    """Static forward solve of each solver's design, shape (N, 2), in the target's frame."""

    @property
    def deformation(self) -> float:
        """Largest node distance between the true natural shape and the target, over L."""
        p = self.problem
        if p.natural is None:
            return float("nan")
        natural = turning_to_xy(p.natural, p.theta0) + p.target[0]
        return float(np.hypot(*(natural - p.target).T).max() / (p.n_nodes - 1))


PAPER_PARAMS = {"bottom-up": {"sweeps": 1, "checkpoints": 0}}
"""The paper's method is one sweep from the free end."""


def design(problem: Problem, solvers=SOLVERS, params=None,
           budgets: Mapping[str, int] | None = None) -> Design:
    """Run each solver (seed 0, ``params[solver]`` overrides, default :data:`PAPER_PARAMS`);
    ``budgets[solver]`` is its budget in forward solves (``run_solver``'s ``budget_evals``; a
    solver not named gets ``run_solver``'s default)."""
    params = PAPER_PARAMS if params is None else params
    budgets = budgets or {}
    results = {s: run_solver(s, problem, params=params.get(s), budget_evals=budgets.get(s))
               for s in solvers}
    deformed = {
        s: solve_static(r.natural, problem.dl_over_lgb, problem.theta0).xy + problem.target[0]
        for s, r in results.items()
    }
    return Design(problem, results, deformed)


def machine_line() -> str:
    """CPU model and usable cores, for the times quoted in a figure's text."""
    m = describe_machine()
    return (f"{m['cpu_model']}, {m['usable_cores']} usable cores (shared machine, 1-minute "
            f"load {m['load_average_1min']}), numba {m['numba']} with "
            f"{m['numba_threads']} threads")


def plot_design(
    a1: Axes, a2: Axes, d: Design, label: str, title: str, truth: str = "true"
) -> None:
    """Turning angles (``a1``) and curves (``a2``) of one design (paper Fig. 7 and 8 panels),
    without legends (:func:`plot_designs` draws one per row, outside the panels).

    ``truth`` names the problem's known natural shape in the labels.
    """
    p = d.problem
    nodes = np.arange(1, p.n_nodes - 1)
    if p.natural is not None:
        a1.plot(nodes, p.natural, "-", color="0.6", lw=3, label=f"{truth} natural")
    for s, r in d.results.items():
        a1.plot(nodes, r.natural, **STYLE[s], label=s)
    a1.plot(nodes, p.target_turning, "-", color="tab:blue", lw=0.8, alpha=0.6,
            label="target (deformed)")
    a1.set(xlabel="node i", ylabel="turning angle (rad)")
    a1.set_title(f"({label}1) {title}", fontsize=10)
    if p.natural is not None:
        a2.plot(*(turning_to_xy(p.natural, p.theta0) + p.target[0]).T, "-", color="0.6", lw=3,
                label=f"{truth} undeformed")
    a2.plot(*p.target.T, "-", color="tab:blue", lw=4, alpha=0.35, label="true deformed (target)")
    for s, r in d.results.items():
        style = STYLE[s]
        a2.plot(*(turning_to_xy(r.natural, p.theta0) + p.target[0]).T, color=style["color"],
                ls=style["ls"], lw=1.0, label=f"{s} undeformed")
        a2.plot(*d.deformed[s].T, color=style["color"], ls="-", lw=0.9, **MARKERS[s],
                markevery=max(1, p.n_nodes // 25), label=f"{s} deformed")
    a2.set_aspect("equal", adjustable="datalim")
    a2.set(title=f"({label}2) curves, N = {p.n_nodes}, dl/L_gb = {p.dl_over_lgb:.4f}",
           xlabel="x / dl", ylabel="y / dl")
    a2.title.set_fontsize(10)


def plot_designs(designs: list[Design], titles: list[str], truth: str = "true") -> Figure:
    """Two rows of panels, one column per design, each row with its legend below it (the
    curves fill their panels, so a legend inside would cover them)."""
    fig = Figure(figsize=(4.6 * len(designs), 10), layout="constrained")
    rows = fig.subfigures(2, 1)
    top = rows[0].subplots(1, len(designs), squeeze=False)[0]
    bottom = rows[1].subplots(1, len(designs), squeeze=False)[0]
    for k, (d, title) in enumerate(zip(designs, titles, strict=True)):
        plot_design(top[k], bottom[k], d, "ABCD"[k], title, truth)
    for row, axes in zip(rows, (top, bottom), strict=True):
        handles, labels = axes[0].get_legend_handles_labels()
        row.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=9)
    return fig


def compute(cases=CASES) -> list[Design]:
    from rodbench.benchmark.suites import get_problem

    return [design(get_problem(name)) for name in cases]


def plot(designs: list[Design]) -> Figure:
    return plot_designs(designs, [d.problem.name for d in designs])


def table_header(columns) -> str:
    """The first two lines of a Markdown table."""
    return "| " + " | ".join(columns) + " |\n|" + "---|" * len(columns)


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.1e}"


def summary(designs: list[Design]) -> str:
    rows = []
    for d in designs:
        p, bu, st = d.problem, d.results["bottom-up"], d.results["statics"]
        rows.append(
            f"| `{p.name}` | {p.n_nodes} | {p.dl_over_lgb:.4f} | "
            f"{(p.n_nodes - 1) * p.dl_over_lgb:.2f} | {d.deformation:.3f} | "
            f"{bu.score.error:.1e} | {_number(bu.score.natural_error)} | {bu.wall_time_s:.2f} | "
            f"{bu.n_evals} | {st.score.error:.1e} | {_number(st.score.natural_error)} | "
            f"{st.wall_time_s * 1e3:.2f} |"
        )
    bu_errors = [d.results["bottom-up"].score.error for d in designs]
    st_errors = [d.results["statics"].score.error for d in designs]
    order = sorted(designs, key=lambda d: d.problem.dl_over_lgb)
    return f"""## Fig. 7: random smooth rods designed by the bottom-up method, `statics` beside

![fig7](fig7.png)

Four random smooth natural rods of the paper suite (our own draws over the paper's ranges,
N = 30..100, dl/L_gb = 0.02..0.2), forward-solved to the targets with the static model and
designed back by `bottom-up` (Algorithm 1, N_seed = 30, k_r = 0.5, e_tol = 1e-12,
iter_lim = 30, seed 0) and by `statics` (closed form, no forward solve). Deformation: largest
node distance between the true natural shape and the target over L. Errors: eq. (7) of the
design's static forward solve against the target; natural RMS: RMS error of the natural
turning angles (rad) against the true ones. Forward solves: sub-rod and full-rod solves of
the counted objective.

{table_header(COLUMNS)}
{chr(10).join(rows)}

Times: {machine_line()}.

Paper: "excellent agreement between the optimal and true turning angles", the optimal rods'
deformed shapes "agree with the true deformed shape", and "a smaller value of dl/L_gb ...
results in less deformation"; it gives no error values for Fig. 7. Ours agrees.
`bottom-up` recovers the natural angles to {max(_rms(d, "bottom-up") for d in designs):.0e} rad
or better, with eq. (7) errors from {min(bu_errors):.0e} to {max(bu_errors):.0e} (the exact
static forward model lets each one-angle search converge). `statics` gets
{min(st_errors):.0e} to {max(st_errors):.0e} in well under a millisecond, thousands of times
faster; both are at the level of the static solver's own tolerance, which made the targets.
The deformation grows with dl/L_gb, from {order[0].deformation:.3f} of L at
dl/L_gb = {order[0].problem.dl_over_lgb:.4f} to {order[-1].deformation:.3f} at
{order[-1].problem.dl_over_lgb:.4f} (with the rod length L/L_gb, which here grows along with
it). The curves are our draws, not the paper's, so only this behaviour compares.
"""


def _rms(d: Design, solver: str) -> float:
    value = d.results[solver].score.natural_error
    return float("nan") if value is None else value


def make(out_dir: Path) -> FigureResult:
    designs = compute()
    files = save(plot(designs), out_dir, "fig7")
    numbers = {d.problem.name: {s: {"error": r.score.error, "natural_error": r.score.natural_error,
                                    "wall_time_s": r.wall_time_s, "n_evals": r.n_evals}
                                for s, r in d.results.items()} for d in designs}
    return FigureResult("fig7", files, summary(designs), numbers)
