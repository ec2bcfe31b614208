"""``bench bottom-up``: how long the paper's bottom-up sweep takes to reach the paper's accuracy.

The paper's method (Algorithm 1, one sweep from the free end, ``N_seed = 30``, ``k_r = 0.5``) on
its curves: three random smooth targets of N = 33 to 37 (paper Figs. 3 and 7) and four tendrils
of N = 101 (paper Figs. 8 and 9, the softest, middle and stiffest rods of the sweep and the
tendril of Fig. 8). Each target's time is when the best whole-rod eq. (7) error first reaches
:data:`PAPER_ACCURACY` (the paper's "good agreement", Fig. 9B), from the objective's anytime
trace, beside the CPU time of the whole sweep, its final error and its forward solves.

With ``baseline`` (the root of another checkout with its own environment, ``DIR/.venv``) the
same sweeps run with that checkout's code in the same study: the two alternate, a fresh process
each (:mod:`rodbench.studies.bottom_up_timing`, one Numba thread), and the times are medians
over the repeats, so that load on a shared machine falls on both alike.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from rodbench.errors import InputError
from rodbench.machine import describe_machine, machine_markdown
from rodbench.studies import fmt_time, markdown_table, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

TARGETS = (
    "random-smooth/fig3-n33", "random-smooth/02", "random-smooth/05",
    "paper-special/tendril", "tendril-sweep/E1", "tendril-sweep/E4", "tendril-sweep/E7",
)
"""The paper's curves timed: N = 33, 34, 37 and four tendrils of N = 101."""
QUICK_TARGETS = ("random-smooth/02",)
PAPER_ACCURACY = 5e-5
"""Eq. (7) error the paper reports as good agreement (its Fig. 9B)."""


def _interpreter(root: Path | None) -> tuple[str, str | None]:
    """The Python and working folder of a checkout: this one's, or ``root/.venv``'s."""
    if root is None:
        return sys.executable, None
    python = root / ".venv" / "bin" / "python"
    if not python.exists():
        raise InputError(f"no environment at {python}: create it with 'python -m venv "
                         f"--system-site-packages .venv && .venv/bin/pip install --no-deps -e .' "
                         f"in {root}")
    return str(python), str(root)


def _sweeps_in_process(root: Path | None, targets: tuple[str, ...]) -> dict[str, dict]:
    """One sweep per target by :mod:`rodbench.studies.bottom_up_timing` in a fresh process
    whose ``rodbench`` is that of ``root`` (None: this one)."""
    python, cwd = _interpreter(root)
    script = Path(__file__).with_name("bottom_up_timing.py")
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    done = subprocess.run([python, str(script), repr(PAPER_ACCURACY), *targets], env=env,
                          capture_output=True, text=True, check=False, cwd=cwd)
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1:]
        raise InputError(f"the bottom-up timing run failed: {last}")
    return json.loads(done.stdout)


def _commit(root: Path | None) -> str:
    """The checkout's commit, abbreviated, or ``?``."""
    where = root if root is not None else Path(__file__).resolve().parents[2]
    done = subprocess.run(["git", "-C", str(where), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True, check=False)
    return done.stdout.strip() or "?"


def _median(runs: list[dict], target: str, key: str) -> float | None:
    values = [run[target][key] for run in runs if run[target][key] is not None]
    return statistics.median(values) if values else None


def _summary(runs: list[dict], targets: tuple[str, ...]) -> dict[str, dict]:
    """Per target: medians of the times and forward solves, the largest final error."""
    out = {}
    for target in targets:
        first = runs[0][target]
        out[target] = {
            "n_nodes": first["n_nodes"], "dl_over_lgb": first["dl_over_lgb"],
            "cpu_s": _median(runs, target, "cpu_s"), "wall_s": _median(runs, target, "wall_s"),
            "wall_to_accuracy_s": _median(runs, target, "wall_to_accuracy_s"),
            "reached": sum(run[target]["wall_to_accuracy_s"] is not None for run in runs),
            "error": max(run[target]["error"] for run in runs),
            "n_evals": _median(runs, target, "n_evals"),
            "runs": [run[target] for run in runs],
        }
    return out


def run_bottom_up(repeats: int = 3, *, baseline: str | None = None, quick: bool = False,
                  out: str | None = None) -> dict:
    """Time the paper's bottom-up sweep on :data:`TARGETS`, beside ``baseline``'s if given.

    Parameters
    ----------
    repeats : int
        Sweeps per target and checkout (medians are reported).
    baseline : str, optional
        Root of another checkout with its own environment in ``.venv``.
    quick : bool
        One small target, one repeat: a smoke test, not numbers.
    out : str, optional
        Report folder; no files when None.

    Returns
    -------
    dict
        The report (as written to ``bottom-up.json``), with ``markdown`` holding the text.
    """
    start = time.perf_counter()
    targets = QUICK_TARGETS if quick else TARGETS
    repeats = 1 if quick else repeats
    root = Path(baseline).resolve() if baseline is not None else None
    runs: dict[str, list[dict]] = {"current": [], "baseline": []}
    for _ in range(repeats):
        runs["current"].append(_sweeps_in_process(None, targets))
        if root is not None:
            runs["baseline"].append(_sweeps_in_process(root, targets))
    data = {
        "benchmark": "bottom-up", "quick": quick, "repeats": repeats,
        "paper_accuracy": PAPER_ACCURACY, "machine": describe_machine(),
        "current": {"commit": _commit(None), "targets": _summary(runs["current"], targets)},
        "baseline": (None if root is None else
                     {"commit": _commit(root), "targets": _summary(runs["baseline"], targets)}),
    }
    data["wall_s"] = time.perf_counter() - start
    data["markdown"] = bottom_up_markdown(data)
    if out is not None:
        report = {k: v for k, v in data.items() if k != "markdown"}
        data["files"] = [str(p) for p in write_study(out, "bottom-up", report, data["markdown"])]
    return data


def _time(value: float | None) -> str:
    return "not reached" if value is None else fmt_time(value)


def _ratio(a: float | None, b: float | None) -> str:
    return "-" if a is None or b is None or b == 0.0 else f"{a / b:.2f}"


def bottom_up_markdown(data: dict) -> str:
    """The report as Markdown (also what the command prints)."""
    current, baseline = data["current"], data["baseline"]
    header = ["target", "N", "dl/L_gb", f"to {data['paper_accuracy']:g}: current",
              "sweep CPU", "eq. (7) error", "forward solves"]
    if baseline is not None:
        header += [f"to {data['paper_accuracy']:g}: baseline", "sweep CPU", "eq. (7) error",
                   "forward solves", "current / baseline (to accuracy)",
                   "current / baseline (CPU)"]
    rows = []
    for name, c in current["targets"].items():
        row = [name, c["n_nodes"], f"{c['dl_over_lgb']:.4g}", _time(c["wall_to_accuracy_s"]),
               fmt_time(c["cpu_s"]), f"{c['error']:.2g}", f"{c['n_evals']:.0f}"]
        if baseline is not None:
            b = baseline["targets"][name]
            row += [_time(b["wall_to_accuracy_s"]), fmt_time(b["cpu_s"]), f"{b['error']:.2g}",
                    f"{b['n_evals']:.0f}", _ratio(c["wall_to_accuracy_s"], b["wall_to_accuracy_s"]),
                    _ratio(c["cpu_s"], b["cpu_s"])]
        rows.append(row)
    against = ("" if baseline is None else
               f" beside the baseline commit {baseline['commit']}, the two alternating in fresh "
               "processes")
    lines = [
        "# rodbench bottom-up benchmark" + (" (--quick: not for numbers)" if data["quick"] else ""),
        "",
        f"The paper's bottom-up sweep (Algorithm 1, one sweep from the free end, N_seed = 30, "
        f"k_r = 0.5, one Numba thread) with the current code {current['commit']}{against}. "
        f"'to {data['paper_accuracy']:g}': wall time at which the best whole-rod eq. (7) error "
        "first reached the paper's accuracy (anytime trace); 'sweep CPU': process CPU time of "
        "the whole sweep (time waiting for a core on a shared machine does not count); both "
        f"medians over {data['repeats']} repeats; the error is the largest over the repeats.",
        "",
        markdown_table(header, rows),
        "",
        "## Machine",
        "",
        machine_markdown(data["machine"]),
        "",
        f"Benchmark wall time: {data['wall_s']:.1f} s.",
    ]
    return "\n".join(lines)


STUDY = Study(
    name="bottom-up",
    help="time the paper's bottom-up sweep to the paper's accuracy (beside a baseline)",
    description="Run the paper's bottom-up sweep on its curves (N = 33 to 37 and the "
    "N = 101 tendrils) and report when eq. (7) first reaches 5e-5 and the sweep's CPU "
    "time, beside another checkout's (with its own .venv) with --baseline.",
    run=run_bottom_up,
    options=(
        Option("--repeats", "sweeps per target and checkout; medians reported (default 3)",
               type=argument_type(1), default=3, metavar="R"),
        Option("--baseline", "root of another rodbench checkout, with its environment in "
               "DIR/.venv", metavar="DIR"),
    ),
)
"""``rodbench bench bottom-up``."""
