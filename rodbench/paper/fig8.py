"""Paper Fig. 8: the four special curves designed by the bottom-up method, ``statics`` beside.

The targets are the curves of eqs. (17)-(20) with Table 1 (instances ``paper-special/*``; how each
equation is read, and why each curve is put on the rod it is, is in the docstring of
:mod:`rodbench.paper.curves`): I conical sine wave, II two joined semicircles, III parabola, IV
tendril. There is no true natural shape in the paper; the closed form (docs/physics.md, section 4)
is the unique natural shape that holds each target, so it is drawn as the true natural shape where
the stability certificate holds. The panels are those of Fig. 7 (:func:`fig7.plot_design`).
The certificate is also given at the paper's default rod, dl/L_gb = 0.1639 (E = 1.78e7 Pa).
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from rodbench.inverse.closed_form import natural_from_target
from rodbench.paper._plot import FigureResult, save
from rodbench.paper.curves import CURVES
from rodbench.paper.fig7 import Design, design, machine_line, plot_designs, table_header

CASES = ("paper-special/conical-sine", "paper-special/semicircles", "paper-special/parabola",
         "paper-special/tendril")
PAPER_DL_OVER_LGB = 0.1639
"""dl/L_gb of the paper's default rod (E = 1.78e7 Pa, r = 1 mm, dl = 1 cm)."""
COLUMNS = ("curve", "N", "E (Pa)", "dl/L_gb", "held", "reached", "held at 0.1639",
           "bottom-up e", "natural RMS", "time (s)", "statics e", "time (ms)")


def compute(cases=CASES) -> list[Design]:
    from rodbench.benchmark.suites import get_problem

    return [design(get_problem(name)) for name in cases]


def _title(d: Design) -> str:
    curve = d.problem.tags.get("curve")
    return CURVES[curve].title if curve in CURVES else d.problem.instance


def plot(designs: list[Design]) -> Figure:
    return plot_designs(designs, [_title(d) for d in designs], truth="closed-form")


def _held(d: Design, dl_over_lgb: float) -> str:
    certificate = natural_from_target(d.problem.target, dl_over_lgb)
    return (f"yes ({certificate.smallest_pivot:.2g})" if certificate.stable
            else f"**no** ({certificate.smallest_pivot:.2g})")


def summary(designs: list[Design]) -> str:
    rows = []
    for d in designs:
        p, bu, st = d.problem, d.results["bottom-up"], d.results["statics"]
        reached = "yes" if p.tags.get("reachable") else "no"
        rows.append(
            f"| {_title(d)} | {p.n_nodes} | "
            f"{p.physical.get('youngs_modulus', float('nan')):.3g} | {p.dl_over_lgb:.4f} | "
            f"{_held(d, p.dl_over_lgb)} | {reached} | {_held(d, PAPER_DL_OVER_LGB)} | "
            f"{bu.score.error:.1e} | {bu.score.natural_error:.1e} | {bu.wall_time_s:.2f} | "
            f"{st.score.error:.1e} | {st.wall_time_s * 1e3:.2f} |"
        )
    not_held = [d.problem.name for d in designs if not d.problem.feasible]
    held_text = ("every curve is held by a rod at its dl/L_gb (certificate passes)" if not not_held
                 else f"no rod holds {', '.join(not_held)} at its dl/L_gb")
    soft = [f"curve {_title(d).split(',')[0]}" for d in designs
            if not natural_from_target(d.problem.target, PAPER_DL_OVER_LGB).stable]
    soft_text = (f"at the paper's default rod (0.1639) no rod holds {', '.join(soft)}"
                 if soft else "all four are held at 0.1639 as well")
    bu_errors = [d.results["bottom-up"].score.error for d in designs]
    st_errors = [d.results["statics"].score.error for d in designs]
    return f"""## Fig. 8: the four special curves designed by the bottom-up method, `statics` beside

![fig8](fig8.png)

The curves of eqs. (17)-(20) with Table 1 (`paper-special/*`, read as explained in
`rodbench/paper/curves.py`), each on the softest of the paper's rods at which the loaded rod
reaches it; designed by `bottom-up` (Algorithm 1, N_seed = 30, k_r = 0.5, e_tol = 1e-12,
iter_lim = 30, seed 0) and `statics` (closed form). "Held": the stability certificate of the
closed-form natural shape (smallest LDL^T pivot in brackets), at the instance's dl/L_gb and at
the paper's default 0.1639; "reached": the static solve of that natural shape, loaded from
zero gravity, returns the curve. Errors: eq. (7) of the design's static forward solve; natural
RMS: RMS difference (rad) of bottom-up's natural angles from the closed form.

{table_header(COLUMNS)}
{chr(10).join(rows)}

Times: {machine_line()}.

At the chosen rods {held_text}; {soft_text}. Paper: its text gives no dl/L_gb or errors for
Fig. 8 (they are printed in the figure); it notes "some deviation between the target rod and
the optimal deformed curve ... near the free end" of curve I from the low stiffness, a jump of
the natural turning angles from negative to positive for curve II (our panel B1 shows it at
the junction of the semicircles), and a natural shape "resembling a zigzag wave of increasing
amplitude" for curve I (so does our panel A1). Ours shows no visible deviation anywhere, with
eq. (7) errors from {min(bu_errors):.0e} to {max(bu_errors):.0e} for `bottom-up` and from
{min(st_errors):.0e} to {max(st_errors):.0e} for `statics` (the static solver's tolerance),
because each curve sits on a rod that holds it and the forward model is the exact static one.
The paper's deviation for curve I may come from its much longer reading of the curve (71 L_gb,
which no rod of its material holds: see `rodbench/paper/curves.py`) or from its search
tolerance (Fig. 9).
"""


def make(out_dir: Path) -> FigureResult:
    designs = compute()
    files = save(plot(designs), out_dir, "fig8")
    numbers = {d.problem.name: {"feasible": d.problem.feasible,
                                **{s: {"error": r.score.error, "wall_time_s": r.wall_time_s}
                                   for s, r in d.results.items()}} for d in designs}
    return FigureResult("fig8", files, summary(designs), numbers)
