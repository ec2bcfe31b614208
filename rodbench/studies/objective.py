"""``bench objective``: what the counted objective costs on top of the forward solve.

On random smooth natural shapes of the benchmark cantilever at N = 64 and 101, medians over
repeats after a warm-up call:

- one candidate: ``objective(x)`` against a bare ``solve_static(x)`` (the objective adds the
  budget check, the eq. (7) error, the best-so-far record and the trace; aim at most 1.2x);
- one generation of :data:`GENERATION` candidates: ``objective.batch(X)`` (one parallel batch
  solve over all numba threads) against the same candidates one by one through
  ``objective(x)`` and against a bare ``solve_static_batch(X)`` (aim at least 1.7x faster
  than one by one on 2 cores), and the same batch on one numba thread.
"""

from __future__ import annotations

import time

import numba
import numpy as np

from rodbench.benchmark.objective import Objective
from rodbench.benchmark.problem import Problem
from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.inextensible import solve_static, solve_static_batch
from rodbench.studies import (
    CANTILEVER,
    TOTAL_TURNING,
    fmt_time,
    markdown_table,
    per_call_time,
    random_knots,
    spline_turning,
    write_study,
)
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

NODES = (64, 101)
GENERATION = 40
"""Candidates of one generation: the default swarm of ``pso``."""
SEED = 3
UNLIMITED = 10**15
"""Evaluation budget of the timed objectives: never reached."""


def _row(n_nodes: int, repeats: int, min_time: float) -> dict:
    rng = np.random.default_rng(SEED + n_nodes)
    ratio = CANTILEVER.dl_over_lgb(n_nodes)
    shapes = np.array([spline_turning(random_knots(rng), n_nodes, TOTAL_TURNING)
                       for _ in range(GENERATION)])
    target = solve_static(shapes[0], ratio).xy
    objective = Objective(Problem("bench", f"objective-{n_nodes}", 0, target, ratio),
                          budget_evals=UNLIMITED)
    cycle = iter(range(10**12))

    def one(solve) -> None:
        solve(shapes[next(cycle) % GENERATION])

    raw, _ = per_call_time(lambda: one(lambda x: solve_static(x, ratio)), repeats, min_time)
    counted, _ = per_call_time(lambda: one(objective), repeats, min_time)
    one_by_one, _ = per_call_time(lambda: [objective(x) for x in shapes], repeats, min_time)
    batch, _ = per_call_time(lambda: objective.batch(shapes), repeats, min_time)
    raw_batch, _ = per_call_time(lambda: solve_static_batch(shapes, ratio), repeats, min_time)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        batch_one, _ = per_call_time(lambda: objective.batch(shapes), repeats, min_time)
    finally:
        numba.set_num_threads(threads)
    return {
        "n_nodes": n_nodes, "dl_over_lgb": ratio, "generation": GENERATION,
        "solve_static_s": raw, "objective_call_s": counted, "call_ratio": counted / raw,
        "one_by_one_s": one_by_one, "objective_batch_s": batch,
        "solve_static_batch_s": raw_batch, "batch_speedup": one_by_one / batch,
        "batch_ratio": batch / raw_batch, "objective_batch_one_thread_s": batch_one,
        "batch_speedup_one_thread": one_by_one / batch_one,
    }


def run_objective(repeats: int = 7, *, quick: bool = False, out: str | None = None) -> dict:
    """Run the objective benchmark; write ``objective.md`` and ``objective.json`` under ``out``.

    Parameters
    ----------
    repeats : int
        Repeats per timing (the median is reported).
    quick : bool
        Shorter repeats, for tests; not for numbers.
    out : str, optional
        Report folder; no files when None.
    """
    start = time.perf_counter()
    min_time = 0.005 if quick else 0.1
    data = {
        "benchmark": "objective",
        "quick": quick,
        "repeats": repeats,
        "threads": numba.get_num_threads(),
        "machine": describe_machine(),
        "rows": [_row(n, repeats, min_time) for n in NODES],
    }
    data["wall_s"] = time.perf_counter() - start
    data["markdown"] = objective_markdown(data)
    if out is not None:
        report = {k: v for k, v in data.items() if k != "markdown"}
        data["files"] = [str(p) for p in write_study(out, "objective", report, data["markdown"])]
    return data


def objective_markdown(data: dict) -> str:
    """The objective report as Markdown (also what the command prints)."""
    rows = [[
        r["n_nodes"], fmt_time(r["solve_static_s"]), fmt_time(r["objective_call_s"]),
        f"{r['call_ratio']:.2f}x", fmt_time(r["one_by_one_s"]), fmt_time(r["objective_batch_s"]),
        fmt_time(r["solve_static_batch_s"]), f"{r['batch_speedup']:.2f}x",
        f"{r['batch_ratio']:.2f}x", fmt_time(r["objective_batch_one_thread_s"]),
        f"{r['batch_speedup_one_thread']:.2f}x",
    ] for r in data["rows"]]
    lines = [
        "# rodbench objective benchmark" + (" (--quick: not for numbers)" if data["quick"] else ""),
        "",
        "Random smooth natural shapes of the benchmark cantilever (E = 1e9 Pa, L = 0.6 m); "
        f"median of {data['repeats']} repeats after a warm-up call; one generation is "
        f"{data['rows'][0]['generation']} candidates; batches on {data['threads']} numba "
        "threads.",
        "",
        markdown_table(
            ["N", "solve_static", "objective(x)", "call overhead", "generation one by one",
             "objective.batch", "solve_static_batch", "batch speedup", "batch overhead",
             "objective.batch, 1 thread", "speedup, 1 thread"],
            rows),
        "",
        "call overhead = objective(x) / solve_static(x) (aim <= 1.2x); batch speedup = one by "
        "one / objective.batch (aim >= 1.7x on 2 cores); batch overhead = objective.batch / "
        "solve_static_batch. The 1-thread columns time the batch on one numba thread: its gain "
        "is the per-call work saved, apart from any parallel speedup (which a machine busy "
        "with other work, see the load average below, takes away).",
        "",
        machine_markdown(data["machine"]),
    ]
    return "\n".join(lines)


STUDY = Study(
    name="objective",
    help="the counted objective's overhead over the bare forward solve",
    description="Time objective(x) against solve_static and objective.batch (one "
    "generation of 40 candidates) against the same candidates one by one, at N = 64 "
    "and 101.",
    run=run_objective,
    options=(
        Option("--repeats", "repeats per timing; the median is reported (default 7)",
               type=argument_type(1), default=7, metavar="R"),
    ),
)
"""``rodbench bench objective``."""
