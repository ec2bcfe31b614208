"""Paper Fig. 9: the tendril designed on the seven rods of eq. (21), and where the error floor is.

The tendril (curve IV, instances ``tendril-sweep/E1``..``E7``: E = 5e7..5e9 Pa, dl/L_gb =
0.1162..0.0250) is designed by ``bottom-up`` and ``statics`` on the exact static forward model,
and the designs are re-evaluated with the paper's own forward model, the dynamic DER rod
(:func:`rodbench.model.der.simulate_der`, r/dl = 0.1 for r = 1 mm, dl = 1 cm, stopped once the free
end is slower than the paper's 1e-6 m/s). The paper reports errors of about 5e-5 once
dl/L_gb < 0.0418. To find where that floor comes from, ``bottom-up`` is also run with a
paper-like search (e_tol = 1e-6 and a small ``iter_lim``), on the static model for every rod
and with the DER model in its objective (every sub-rod relaxed dynamically, as in the paper)
for the stiffest rods, :data:`DER_CASES`. Those DER-in-the-loop searches are most of the
figure's time (six runs of 15-40 s on one core, several minutes on a shared machine), so
:func:`make_quick` (``rodbench paper`` without ``--full``) leaves them out and says so; the
committed ``reports/paper`` is made with them (``rodbench paper --full -o reports/paper``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.benchmark.solver import run_solver, solver_registry
from rodbench.model.der import simulate_der
from rodbench.model.geometry import turning_to_xy
from rodbench.model.metrics import error_eq7
from rodbench.paper._plot import FigureResult, save
from rodbench.paper.fig7 import STYLE, Design, design, machine_line, table_header

CASES = tuple(f"tendril-sweep/E{i}" for i in range(1, 8))
DER_CASES = ("tendril-sweep/E5", "tendril-sweep/E6", "tendril-sweep/E7")
"""Rods on which ``bottom-up`` runs with the DER model in its objective (dl/L_gb <= 0.0418);
each such run makes 9000-15000 dynamic sub-rod relaxations, 20-40 s on one core."""
RADIUS_OVER_DL = 0.1
"""r / dl of the paper's rods (1 mm / 1 cm)."""
PAPER_TIP_SPEED = 1e-6
"""The paper's relaxation threshold on the free end's speed, m/s (assumption 4)."""
PAPER_ERROR = 5e-5
"""Error level the paper reports for dl/L_gb < 0.0418 (Fig. 9B)."""
PAPER_THRESHOLD = 0.0418
"""dl/L_gb below which the paper reports good agreement."""
SEED = 0
STATICS_EVALS = 1000
"""Forward solves of ``statics`` on a rod that no natural shape holds the tendril on: its
refinement (:func:`rodbench.inverse.refinement.refine`) restarts until the budget is spent, and
``run_solver``'s default budget (100 000 full-rod solves, about 10 ms each on these soft rods)
would take tens of minutes a rod for an error that changes in the second digit."""


@dataclass(frozen=True)
class Variant:
    """A solver, its search parameters and the forward model of its objective."""

    key: str
    label: str
    solver: str
    params: dict[str, Any]
    model: str


PAPER_SWEEP = {"sweeps": 1, "checkpoints": 0}
"""Bottom-up as the paper runs it: one sweep, no whole-rod checkpoints."""
FINE = Variant("bottom-up", "bottom-up, static model", "bottom-up", PAPER_SWEEP, "static")
STATICS = Variant("statics", "statics (closed form)", "statics", {}, "static")
VARIANTS = (
    FINE,
    STATICS,
    Variant("static-5", "bottom-up, static model, e_tol 1e-6, iter_lim 5", "bottom-up",
            {"e_tol": 1e-6, "iter_lim": 5, **PAPER_SWEEP}, "static"),
    Variant("static-3", "bottom-up, static model, e_tol 1e-6, iter_lim 3", "bottom-up",
            {"e_tol": 1e-6, "iter_lim": 3, **PAPER_SWEEP}, "static"),
    Variant("der-5", "bottom-up, DER model, e_tol 1e-6, iter_lim 5", "bottom-up",
            {"e_tol": 1e-6, "iter_lim": 5, **PAPER_SWEEP}, "der"),
    Variant("der-3", "bottom-up, DER model, e_tol 1e-6, iter_lim 3", "bottom-up",
            {"e_tol": 1e-6, "iter_lim": 3, **PAPER_SWEEP}, "der"),
)
"""Everything run on each rod; ``der`` variants only on :data:`DER_CASES`."""


def der_options(problem: Problem) -> dict[str, float]:
    """``simulate_der`` options of a paper rod: r/dl = 0.1 and the paper's 1e-6 m/s threshold.

    Speeds of the DER model are in units of ``sqrt(EI / (rho A dl^2)) = (r / 2 dl)
    sqrt(E / rho)`` (52 m/s at E = 1.08e9 Pa, 112 m/s at 5e9 Pa).
    """
    p = problem.physical
    speed_unit = p["radius"] / (2.0 * p["dl"]) * math.sqrt(p["youngs_modulus"] / p["density"])
    return {"radius_over_dl": RADIUS_OVER_DL, "tip_speed_tol": PAPER_TIP_SPEED / speed_unit}


def der_error(problem: Problem, natural: np.ndarray) -> float:
    """Eq. (7) error of the DER rest shape of ``natural`` against the target."""
    eq = simulate_der(natural, problem.dl_over_lgb, problem.theta0, **der_options(problem))
    return error_eq7(eq.xy + problem.target[0], problem.target)


@dataclass(frozen=True)
class Run:
    """One design of one rod, evaluated on both forward models."""

    natural: np.ndarray
    static_error: float
    der_error: float
    wall_time_s: float
    n_evals: int


def run_variant(problem: Problem, variant: Variant) -> Run:
    """Run ``variant`` (seed 0) on ``problem``; its error on the static model, and in DER for
    a variant with the DER model in its objective.

    A static-model variant's design is not relaxed in DER (``der_error`` is NaN): the figure
    shows it on the static model only, and a DER relaxation of a soft rod to the paper's
    1e-6 m/s takes minutes.
    """
    if variant.model == "static":
        result = run_solver(variant.solver, problem, params=variant.params, seed=SEED)
        return Run(result.natural, problem.score(result.natural).error, math.nan,
                   result.wall_time_s, result.n_evals)
    solver = solver_registry[variant.solver](**variant.params)
    objective = Objective(problem, model=variant.model, der_options=der_options(problem))
    start = time.perf_counter()
    natural = np.asarray(solver.solve(problem, objective, np.random.default_rng(SEED)))
    wall, n_evals = time.perf_counter() - start, objective.budget.n_evals
    return Run(natural, problem.score(natural).error, der_error(problem, natural), wall, n_evals)


@dataclass(frozen=True)
class SweepRod:
    """One rod of the sweep: the design panels and every variant's run."""

    design: Design
    runs: dict[str, Run]

    @property
    def problem(self) -> Problem:
        return self.design.problem


def compute(cases=CASES, der_cases=DER_CASES, variants=VARIANTS,
            der_all: bool = True) -> list[SweepRod]:
    """Design and evaluate every rod of ``cases``; the DER variants run on ``der_cases``
    only, and with ``der_all=False`` the designs of ``bottom-up`` and ``statics`` are relaxed
    in DER only on the rods with dl/L_gb <= 0.0418 (the others' DER relaxations, of soft rods
    far from the target, take minutes; their ``der_error`` is NaN)."""
    from rodbench.benchmark.suites import get_problem

    out = []
    for name in cases:
        problem = get_problem(name)
        d = design(problem, budgets={"statics": STATICS_EVALS})
        in_der = der_all or problem.dl_over_lgb <= PAPER_THRESHOLD + 1e-4
        runs = {}
        for v in variants:
            if v.model == "der" and name not in der_cases:
                continue
            if v in (FINE, STATICS):
                r = d.results[v.solver]
                runs[v.key] = Run(r.natural, r.score.error,
                                  der_error(problem, r.natural) if in_der else math.nan,
                                  r.wall_time_s, r.n_evals)
            else:
                runs[v.key] = run_variant(problem, v)
        out.append(SweepRod(d, runs))
    return out


def _status(p: Problem) -> str:
    if not p.feasible:
        return "no rod holds it"
    return "held and reached" if p.tags.get("reachable") else "held, not reached"


LINES = {
    "bottom-up": {"color": "tab:red", "marker": "o", "ls": "-"},
    "statics": {"color": "k", "marker": "x", "ls": "-"},
    "static-5": {"color": "tab:orange", "marker": "^", "ls": "-"},
    "static-3": {"color": "tab:brown", "marker": "v", "ls": "-"},
    "der-5": {"color": "tab:purple", "marker": "D", "ls": "-"},
    "der-3": {"color": "tab:green", "marker": "P", "ls": "-"},
}


def plot(cases: list[SweepRod], variants=VARIANTS) -> Figure:
    fig = Figure(figsize=(17, 13), layout="constrained")
    grid = fig.add_gridspec(3, 4, height_ratios=(1, 1, 1.25))
    for k, c in enumerate(cases):
        ax = fig.add_subplot(grid[k // 4, k % 4])
        p = c.problem
        ax.plot(*p.target.T, "-", color="tab:blue", lw=4, alpha=0.35, label="target (deformed)")
        for s, r in c.design.results.items():
            style = STYLE[s]
            ax.plot(*(turning_to_xy(r.natural, p.theta0) + p.target[0]).T, color=style["color"],
                    ls=style["ls"], lw=1.0, label=f"{s} undeformed")
            ax.plot(*c.design.deformed[s].T, color=style["color"], lw=0.9, label=f"{s} deformed")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(title=f"(A{k + 1}) dl/L_gb = {p.dl_over_lgb:.4f}: {_status(p)}",
               xlabel="x / dl", ylabel="y / dl")
        ax.title.set_fontsize(9)
    key = fig.add_subplot(grid[1, 3])
    key.legend(*fig.axes[0].get_legend_handles_labels(), loc="center", fontsize=9,
               title="panels A1-A7")
    key.axis("off")
    b = fig.add_subplot(grid[2, :])
    ratio = np.array([c.problem.dl_over_lgb for c in cases])
    infeasible = [c.problem.dl_over_lgb for c in cases if not c.problem.feasible]
    if infeasible:
        b.axvspan(min(infeasible) * 0.97, max(infeasible) * 1.03, color="0.85",
                  label="no rod holds the tendril (certificate)")
    for v in variants:
        keyed = [(c.problem.dl_over_lgb, c.runs[v.key]) for c in cases if v.key in c.runs]
        if not keyed:
            continue
        x = [k for k, _ in keyed]
        measure = "der_error" if v.model == "der" else "static_error"
        where = "evaluated in DER" if v.model == "der" else "evaluated on the static model"
        b.loglog(x, [getattr(r, measure) for _, r in keyed], ms=7, mfc="none", lw=1.3,
                 **LINES[v.key], label=f"{v.label}, {where}")
        if v in (FINE, STATICS):
            b.loglog(x, [r.der_error for _, r in keyed], ms=5, lw=1.0, alpha=0.8,
                     color=LINES[v.key]["color"], marker=LINES[v.key]["marker"], ls="--",
                     label=f"{v.label} design, re-evaluated in DER")
    b.axhline(PAPER_ERROR, color="tab:blue", ls=":", lw=1.5, label="paper: about 5e-5")
    b.axvline(PAPER_THRESHOLD, color="tab:blue", ls="-.", lw=1.2,
              label="paper: good once dl/L_gb < 0.0418")
    b.set_xticks(ratio, [f"{r:.4f}" for r in ratio], minor=False)
    b.minorticks_off()
    b.set(xlabel="dl/L_gb", ylabel="e (eq. 7)", title="(B) error against dl/L_gb",
          ylim=(_floor(cases), 3.0))
    b.grid(alpha=0.3, which="major")
    b.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    return fig


def _floor(cases: list[SweepRod]) -> float:
    """Bottom of panel B: the decade below the one of its smallest positive error."""
    errors = [e for c in cases for r in c.runs.values() for e in (r.static_error, r.der_error)
              if math.isfinite(e) and e > 0]
    return 10.0 ** math.floor(math.log10(min(errors, default=1e-14)) - 1.0)


def _e(c: SweepRod, key: str, measure: str = "static_error") -> str:
    value = getattr(c.runs[key], measure) if key in c.runs else math.nan
    return f"{value:.1e}" if math.isfinite(value) else "-"


def _der_cell(c: SweepRod, key: str) -> str:
    if key not in c.runs:
        return "-"
    r = c.runs[key]
    return f"{r.der_error:.1e} / {r.static_error:.1e} / {r.wall_time_s:.0f} s"


def _range(cases: list[SweepRod], key: str, measure: str) -> str:
    values = [getattr(c.runs[key], measure) for c in cases if key in c.runs]
    return f"{min(values):.0e} to {max(values):.0e}" if values else "-"


def _ratio(cases: list[SweepRod], key: str) -> str:
    values = [c.runs[key].der_error for c in cases if key in c.runs]
    return f"{PAPER_ERROR / max(values):.0f}" if values else "-"


def summary(cases: list[SweepRod]) -> str:
    exact_cols = ("i", "E (Pa)", "dl/L_gb", "certificate", "bottom-up e", "time (s)",
                  "statics e", "time (s)", "statics solves", "bottom-up in DER",
                  "statics in DER")
    exact = "\n".join(
        f"| {c.problem.instance} | {c.problem.physical['youngs_modulus']:.3g} | "
        f"{c.problem.dl_over_lgb:.4f} | {_status(c.problem)} | {_e(c, 'bottom-up')} | "
        f"{c.runs['bottom-up'].wall_time_s:.1f} | {_e(c, 'statics')} | "
        f"{c.runs['statics'].wall_time_s:.2g} | {c.runs['statics'].n_evals} | "
        f"{_e(c, 'bottom-up', 'der_error')} | "
        f"{_e(c, 'statics', 'der_error')} |"
        for c in cases
    )
    der_search = any("der-5" in c.runs for c in cases)
    paper_cols = ("i", "dl/L_gb", "static, iter_lim 5", "static, iter_lim 3",
                  *(("DER, iter_lim 5: e DER / e static / time", "DER, iter_lim 3: same")
                    if der_search else ()))
    paper = "\n".join(
        f"| {c.problem.instance} | {c.problem.dl_over_lgb:.4f} | {_e(c, 'static-5')} | "
        f"{_e(c, 'static-3')} |"
        + (f" {_der_cell(c, 'der-5')} | {_der_cell(c, 'der-3')} |" if der_search else "")
        for c in cases
    )
    good = [c for c in cases if c.problem.dl_over_lgb <= PAPER_THRESHOLD + 1e-4]
    held = [c for c in cases if c.problem.feasible]
    not_held = [c for c in cases if not c.problem.feasible]
    unreached = [c for c in held if not c.problem.tags.get("reachable")]
    der = [c for c in good if "der-5" in c.runs]
    unreached_text = "".join(
        f" At {c.problem.dl_over_lgb:.4f} the certificate holds but the loaded rod does not "
        f"reach the tendril: the exact natural shape falls to another equilibrium (statics "
        f"{c.runs['statics'].static_error:.2f}, bottom-up {c.runs['bottom-up'].static_error:.2f})."
        for c in unreached
    )
    not_held_text = (
        f"for the {len(not_held)} softest rods (dl/L_gb >= "
        f"{min(c.problem.dl_over_lgb for c in not_held):.4f}) the certificate fails: no rod "
        f"holds the tendril, and the designs end at errors of "
        f"{_range(not_held, 'bottom-up', 'static_error')} (bottom-up) and "
        f"{_range(not_held, 'statics', 'static_error')} (statics, with its closest-design "
        "refinement)." if not_held else "every rod here holds the tendril."
    )
    paper_text = (
        "on the static model (its error), and with the DER model in its objective, every "
        "sub-rod relaxed dynamically as in the paper (error of the design in DER / on the "
        "static model / wall time), on the rods with dl/L_gb <= 0.0418:" if der_search else
        "on the static model (its error). This run leaves out the same search with the DER "
        "model in its objective, and the DER relaxations of the designs for the rods above "
        "dl/L_gb = 0.0418 (\"-\" in the table above; minutes each); `rodbench paper --full` "
        "adds them:")
    floor_text = (
        f"with the DER model in the loop and e_tol = 1e-6, iter_lim = 5, `bottom-up` ends at "
        f"{_range(der, 'der-5', 'der_error')} in DER ({_range(der, 'static-5', 'static_error')}"
        " for the same search on the static model): the dynamic forward solve with the "
        "paper's threshold adds about the DER model's own offset and stays "
        f"{_ratio(der, 'der-5')} times or more below 5e-5. With iter_lim = 3 the errors are "
        f"{_range(der, 'der-3', 'der_error')} in DER and "
        f"{_range(good, 'static-3', 'static_error')} on the static model,"
        if der_search else
        f"with e_tol = 1e-6 and iter_lim = 5 `bottom-up` on the static model ends at "
        f"{_range(good, 'static-5', 'static_error')}; with iter_lim = 3 at "
        f"{_range(good, 'static-3', 'static_error')},")
    return f"""## Fig. 9: the tendril on the rods of eq. (21), and the origin of the 5e-5 floor

![fig9](fig9.png)

The tendril (`tendril-sweep/E1`..`E7`, N = 101, E = 5e7..5e9 Pa by eq. 21, r = 1 mm,
rho = 1000 kg/m^3, dl = 1 cm). Certificate: whether some natural shape holds the tendril as a
stable equilibrium (closed form + LDL^T), and whether the loaded rod reaches it. Errors are
eq. (7); "in DER": the design's rest shape in the paper's dynamic DER model (extensible,
r/dl = 0.1, relaxed until the free end is slower than the paper's 1e-6 m/s).

Exact static forward model (`bottom-up`: N_seed = 30, k_r = 0.5, e_tol = 1e-12,
iter_lim = 30, seed 0; `statics`: the closed form where a rod holds the tendril, else its
refinement with a budget of {STATICS_EVALS} forward solves):

{table_header(exact_cols)}
{exact}

`bottom-up` with a paper-like search, e_tol = 1e-6 (it ends some one-angle searches early;
iter_lim ends the rest): {paper_text}

{table_header(paper_cols)}
{paper}

Times: {machine_line()}.

Paper: "a good agreement is found when dl/L_gb is less than 0.0418 as their indicated errors
is about 5e-5", and the design "may fail if an elastic rod of large dl/L_gb is used". Ours:
{not_held_text}{unreached_text} Where the paper reports good agreement (dl/L_gb <= 0.0418),
`bottom-up` on the exact static model reaches {_range(good, "bottom-up", "static_error")}
and `statics` {_range(good, "statics", "static_error")}, far below 5e-5: each one-angle
search has an exact answer. Re-evaluated in DER the same designs are off by
{_range(good, "bottom-up", "der_error")}, the DER model's own difference from the
inextensible static one (stretching at r/dl = 0.1 and the stopped relaxation), still far
below 5e-5.

Where the 5e-5 comes from: {floor_text}
the paper's level: its floor is the stopping rule of its search (the range shrinks by about
14 per iteration from pi, so 3 iterations leave angle errors of about 1e-4 rad that add up
over 100 steps), not the method or the rod. A DER objective must accept a
relaxation that stopped by the speed rule: short sub-rods of stiff rods come to rest within
about 1e-7 dl of the target without meeting `simulate_der`'s force check (residual at most
1e-3 of their tiny weight), and penalising them steers the search to wrong free-end angles
(`Objective(model="der")` accepts them).
"""


def make(out_dir: Path, der_cases=DER_CASES, der_all: bool = True) -> FigureResult:
    """Fig. 9 with every variant; ``der_cases=()`` leaves out the DER-in-the-loop searches,
    ``der_all=False`` the DER relaxations of the rods above dl/L_gb = 0.0418."""
    cases = compute(der_cases=der_cases, der_all=der_all)
    files = save(plot(cases), out_dir, "fig9")
    numbers = {c.problem.name: {"dl_over_lgb": c.problem.dl_over_lgb,
                                "feasible": c.problem.feasible,
                                "reachable": c.problem.tags.get("reachable"),
                                **{k: {"static_error": r.static_error, "der_error": r.der_error,
                                       "wall_time_s": r.wall_time_s, "n_evals": r.n_evals}
                                   for k, r in c.runs.items()}} for c in cases}
    return FigureResult("fig9", files, summary(cases), numbers)


def make_quick(out_dir: Path) -> FigureResult:
    """Fig. 9 without the searches with the DER model in the loop (:data:`DER_CASES`) and
    without the DER relaxations of the designs for the soft rods (dl/L_gb > 0.0418)."""
    return make(out_dir, der_cases=(), der_all=False)
