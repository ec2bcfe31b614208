"""How the eq. (7) error of a design in ``arcs:K`` and ``spline:K`` falls with K on the
paper's four special curves (the ``paper-special`` family, at their rods' dl/L_gb), for the
gradient solver ``space-lm`` and one heuristic (docs/physics.md, section 12).

Each (curve, space, solver) run has the same evaluation budget of full-rod solves and seed 0.
``rodbench bench spaces`` runs it (:func:`run_spaces`) and writes ``spaces.md`` and
``spaces.json``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from rodbench.benchmark.family import get_family
from rodbench.benchmark.solver import run_solver
from rodbench.benchmark.space import parse_space
from rodbench.machine import describe_machine, machine_markdown
from rodbench.studies import write_study
from rodbench.studies.study import Study

KS = (1, 2, 4, 8)
"""Numbers of arcs and of spline points in the sweep (``spline:1`` does not exist: 2)."""
SOLVERS = ("space-lm", "cma-es")
BUDGET_EVALS = 1000
QUICK_KS = (2,)
"""K of :func:`run_spaces`' smoke test."""
QUICK_BUDGET_EVALS = 20


def space_sweep(ks: Sequence[int] = KS, solvers: Sequence[str] = SOLVERS,
                budget_evals: int = BUDGET_EVALS) -> list[dict[str, object]]:
    """One row per (curve, space, solver): the eq. (7) error of its design."""
    family = get_family("paper-special")
    rows = []
    for curve in family.instances():
        problem = family.make(curve)
        for kind in ("arcs", "spline"):
            counts = ks if kind == "arcs" else sorted({max(k, 2) for k in ks})
            for k in counts:
                space = parse_space(f"{kind}:{k}", problem.n_nodes)
                for solver in solvers:
                    result = run_solver(solver, problem, space=space, budget_evals=budget_evals)
                    rows.append({"curve": curve, "space": space.name, "solver": solver,
                                 "error": result.score.error, "n_evals": result.n_evals,
                                 "seconds": result.wall_time_s})
    return rows


def sweep_markdown(rows: list[dict[str, object]]) -> str:
    """The sweep as a table: one row per curve and space kind, one column per (solver, K)."""
    keys = sorted({(r["solver"], int(str(r["space"]).split(":")[1])) for r in rows},
                  key=lambda sk: (SOLVERS.index(sk[0]) if sk[0] in SOLVERS else 99, sk[1]))
    header = "| curve | space | " + " | ".join(f"{s} K={k}" for s, k in keys) + " |"
    lines = [header, "|" + "---|" * (len(keys) + 2)]
    cells: dict[tuple, float] = {}
    for r in rows:
        kind, k = str(r["space"]).split(":")
        cells[(r["curve"], kind, r["solver"], int(k))] = float(r["error"])
    for curve in dict.fromkeys(r["curve"] for r in rows):
        for kind in ("arcs", "spline"):
            values = [cells.get((curve, kind, s, k)) for s, k in keys]
            lines.append(f"| {curve} | {kind} | " + " | ".join(
                "" if v is None else f"{v:.2g}" for v in values) + " |")
    return "\n".join(lines)


def run_spaces(*, quick: bool = False, out: str = "reports/bench") -> dict:
    """The sweep (:func:`space_sweep`) as a study: its table, the machine, the wall time.

    Parameters
    ----------
    quick : bool
        K = 2 only, :data:`QUICK_BUDGET_EVALS` solves a run, for a smoke test.
    out : str
        Report folder.
    """
    budget = QUICK_BUDGET_EVALS if quick else BUDGET_EVALS
    start = time.perf_counter()
    rows = space_sweep(QUICK_KS if quick else KS, budget_evals=budget)
    wall = time.perf_counter() - start
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench design-space benchmark",
        f"Eq. (7) error of the design in arcs:K and spline:K on the paper's four curves, "
        f"{budget} full-rod solves a run, seed 0 ({len(rows)} runs in {wall:.0f} s).",
        sweep_markdown(rows),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    data = {"budget_evals": budget, "results": rows, "wall_time_s": wall, "machine": machine}
    files = write_study(out, "spaces", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], "results": rows}


STUDY = Study(
    name="spaces",
    help="how the design's error falls with K in arcs:K and spline:K",
    description="Design the paper's four curves in arcs:K and spline:K (K = 1, 2, 4, 8) "
    "with space-lm and cma-es, 1000 full-rod solves a run, and report the eq. (7) error.",
    run=run_spaces,
)
"""``rodbench bench spaces``."""
