"""``bench solvers``: wall time and error of the fast solvers on the paper's tendril.

The tendril of paper Fig. 9 (curve IV, N = 101) at dl/L_gb = 0.0418, the stiffness from which the
paper reports errors of about 5e-5, and the same tendril measured with noise of 1e-3 L (scored
against the clean target). Each solver runs through :func:`rodbench.benchmark.solver.run_solver`
(the counted objective, scored by the problem) on one thread; times are medians over repeats.
"""

from __future__ import annotations

import statistics

import numba

from rodbench.benchmark.solver import run_solver
from rodbench.benchmark.suites import get_problem
from rodbench.machine import describe_machine, machine_markdown
from rodbench.studies import fmt_time, markdown_table, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

PROBLEMS = ("tendril-sweep/E5", "noisy/tendril-1e-3")
SOLVERS = ("statics", "gauss-newton", "bottom-up")
PAPER_PARAMS = {"bottom-up": {"sweeps": 1, "checkpoints": 0}}
"""Bottom-up as the paper runs it: one sweep from the free end."""
FAST_REPEATS = 11
"""Repeats of the solvers that take milliseconds; bottom-up (seconds) gets ``repeats``."""


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.2e}"


def run_solvers(repeats: int, *, quick: bool = False, out: str = "reports/bench") -> dict:
    """Time each solver of :data:`SOLVERS` on each problem of :data:`PROBLEMS`.

    Parameters
    ----------
    repeats : int
        Repeats of the slow solver (bottom-up); the fast ones get :data:`FAST_REPEATS`.
    quick : bool
        One repeat of each, for a smoke test.
    out : str
        Report folder.
    """
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        rows, records = [], []
        for name in PROBLEMS:
            problem = get_problem(name)
            for solver in SOLVERS:
                params = PAPER_PARAMS.get(solver)
                run_solver(solver, problem, params=params)  # warm-up: compile
                n = 1 if quick else (repeats if solver == "bottom-up" else FAST_REPEATS)
                results = [run_solver(solver, problem, params=params, seed=i) for i in range(n)]
                wall = statistics.median(r.wall_time_s for r in results)
                best = results[0]
                record = {
                    "problem": name, "solver": solver, "n_nodes": problem.n_nodes,
                    "dl_over_lgb": problem.dl_over_lgb, "repeats": n, "wall_time_s": wall,
                    "error": best.score.error, "max_deviation": best.score.max_deviation,
                    "clean_error": best.score.clean_error, "n_evals": best.n_evals,
                    "status": best.status,
                }
                records.append(record)
                rows.append([name, solver, fmt_time(wall), _fmt(best.score.error),
                             _fmt(best.score.clean_error), best.n_evals, n])
    finally:
        numba.set_num_threads(threads)
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench solver benchmark",
        "The tendril (paper Fig. 9, N = 101) at dl/L_gb = 0.0418, clean and with measurement "
        "noise of 1e-3 L; one thread, wall time as the median over repeats (the run's own "
        "timer, problem scoring excluded). `error` is eq. (7) against the target given to the "
        "solver, `clean error` against the clean target (noisy instance only); `evals` counts "
        "forward solves (bottom-up's are sub-rod solves).",
        markdown_table(["problem", "solver", "wall time", "error", "clean error", "evals",
                        "repeats"], rows),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    files = write_study(out, "solvers", {"results": records, "machine": machine}, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], "results": records}


STUDY = Study(
    name="solvers",
    help="time statics, gauss-newton and bottom-up on the paper's tendril",
    description="Wall time and error of the fast solvers on the tendril of paper Fig. 9 "
    "(N = 101, dl/L_gb = 0.0418), clean and with noise of 1e-3 L, on one thread.",
    run=run_solvers,
    options=(
        Option("--repeats", "repeats of bottom-up (the fast solvers get 11); median reported",
               type=argument_type(1), default=3, metavar="R"),
    ),
)
"""``rodbench bench solvers``."""
