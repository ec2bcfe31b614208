"""``bench strands``: many hair-like strands designed at once with ``rodbench.design_many``.

Each strand is a random smooth natural shape (its turning angles a sum of four sine modes of
random amplitude and phase), N = 100 nodes, ``L / L_gb = 1.5``, its clamp tilted 0.3 rad
down, sagged by ``rodbench.forward`` and designed back with the default solver (``auto``).
After a warm-up (the kernels compiled, a few designs run), the strands are designed by
:func:`rodbench.design_many` over every core and, for the time of one strand alone, a sample
of them one after the other in this process. A strand counts as exact when its design reaches
its target (eq. 7 error within the exact tolerance, 1e-9) and holds the stiffness margin.
"""

from __future__ import annotations

import time
from collections import Counter

import numpy as np

import rodbench
from rodbench.machine import describe_machine, machine_markdown, usable_cores
from rodbench.studies import markdown_table, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

N_NODES = 100
"""Nodes of a strand."""
LENGTH_OVER_LGB = 1.5
"""A strand's length over its gravito-bending length."""
CLAMP_TILT = -0.3
"""The clamp's angle, radians (tilted down)."""
MODES = 4
"""Sine modes of a strand's natural turning angles."""
AMPLITUDE = 0.02
"""Standard deviation of a mode's amplitude, radians per edge."""
STRANDS = 1900
"""Strands of the full study."""
QUICK_STRANDS = 40
"""Strands of the smoke test (``--quick``)."""
SERIAL_SAMPLE = 100
"""Strands designed one after the other for the time of one strand alone."""


def strand_target(rng: np.random.Generator) -> np.ndarray:
    """One strand's sagged shape (units of ``dl``): a random smooth natural shape loaded by
    its own weight at ``dl / L_gb = LENGTH_OVER_LGB / (N - 1)``."""
    s = np.linspace(0.0, 1.0, N_NODES - 2)
    amplitude = rng.normal(0.0, AMPLITUDE, MODES)
    phase = rng.uniform(0.0, np.pi, MODES)
    turning = sum(a * np.sin((k + 1) * np.pi * s + p)
                  for k, (a, p) in enumerate(zip(amplitude, phase, strict=True)))
    natural = rodbench.turning_to_xy(turning, theta0=CLAMP_TILT)
    return rodbench.forward(natural, dl_over_lgb=dl_over_lgb()).xy


def dl_over_lgb() -> float:
    """A strand's edge length over its gravito-bending length."""
    return LENGTH_OVER_LGB / (N_NODES - 1)


def _exact(result: object) -> bool:
    return bool(getattr(result, "reached", False) and getattr(result, "holds_margin", False))


def run_strands(strands: int = STRANDS, *, quick: bool = False,
                out: str = "reports/bench") -> dict:
    """Design ``strands`` strands with :func:`rodbench.design_many` and time it.

    Parameters
    ----------
    strands : int
        Strands to design (seeded: the same strands every run).
    quick : bool
        :data:`QUICK_STRANDS` strands, for a smoke test.
    out : str
        Report folder.
    """
    count = QUICK_STRANDS if quick else strands
    rng = np.random.default_rng(0)
    targets = [strand_target(rng) for _ in range(count)]
    ratio = dl_over_lgb()
    for target in targets[:3]:  # warm-up: the kernels compiled, the caches filled
        rodbench.design(target, dl_over_lgb=ratio)
    workers = usable_cores()
    start = time.perf_counter()
    results = rodbench.design_many(targets, dl_over_lgb=ratio)
    wall = time.perf_counter() - start
    sample = targets[:min(SERIAL_SAMPLE, count)]
    start = time.perf_counter()
    rodbench.design_many(sample, dl_over_lgb=ratio, workers=1)
    serial = (time.perf_counter() - start) / len(sample)
    exact = sum(_exact(r) for r in results)
    paths = Counter(getattr(r, "solver", type(r).__name__) for r in results)
    rows = [[count, workers, f"{wall:.2f}", f"{1e3 * wall / count:.2f}", f"{1e3 * serial:.2f}",
             f"{exact} of {count}", ", ".join(f"{k} {v}" for k, v in sorted(paths.items()))]]
    headers = ["strands", "workers", "wall (s)", "per strand (ms)",
               "one strand alone (ms)", "exact", "solvers"]
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench strands benchmark",
        f"Hair-like strands (random smooth natural shapes, N = {N_NODES}, L / L_gb = "
        f"{LENGTH_OVER_LGB}, clamp at {CLAMP_TILT} rad), each sagged by `forward` and designed "
        f"back by `rodbench.design_many` with the default solver over {workers} worker "
        f"processes, after a warm-up; one strand alone: the mean of {len(sample)} designed "
        "one after the other in one process. Exact: reached (eq. 7 error within 1e-9) and "
        "holding the 1% stiffness margin. On a machine shared with other jobs the wall time "
        "varies with their load; the time of one strand alone says what a core gives.",
        markdown_table(headers, rows),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    data = {"strands": count, "workers": workers, "wall_time_s": wall,
            "per_strand_s": wall / count, "serial_per_strand_s": serial, "exact": exact,
            "solvers": dict(paths), "machine": machine}
    files = write_study(out, "strands", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], **data}


STUDY = Study(
    name="strands",
    help="many hair-like strands designed at once (design_many): wall time and exactness",
    description="Sag random smooth hair-like strands (N = 100, L/L_gb 1.5, clamp tilted 0.3 "
    "rad down) and design them back with rodbench.design_many over every core; print the "
    "wall time, the time per strand and how many are exact.",
    run=run_strands,
    options=(
        Option("--strands", "strands to design (default 1900)", type=argument_type(1),
               default=STRANDS, metavar="S"),
    ),
)
"""``rodbench bench strands``."""
