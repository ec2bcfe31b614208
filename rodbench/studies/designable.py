"""``bench designable``: the upper end of the designable range against a brute-force scan.

For each target (three forward-solved random rods, a coil of the ``self-contact`` family and the
paper's four curves, docs/physics.md, section 11) the designable range's upper end ``x_high``
(the scan and bisection of :func:`rodbench.pipeline.designability.intervals`, as
:func:`rodbench.designable` runs it) is set beside a
brute-force scan of :func:`~rodbench.pipeline.designability.evaluate` on ``points`` values of
``dl/L_gb`` log-spaced over :data:`BOUNDS`: the brute-force boundary is the first scanned value
above the lowest designable run that is not designable, so ``x_high`` over it lies in
``[1 - step, 1]`` (``step`` the scan's relative spacing) where the two agree. The scan also
gives the first value at which the closed form's stability certificate fails (the stability
boundary): the range ends there or earlier, where the loaded rod reaches another branch or
the design touches itself.
"""

from __future__ import annotations

import math
import time

import numpy as np

from rodbench.benchmark.family import get_family
from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.inextensible import solve_static
from rodbench.paper.curves import CURVES, curve_target
from rodbench.pipeline.designability import evaluate, intervals
from rodbench.studies import markdown_table, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

BOUNDS = (0.01, 0.5)
"""dl/L_gb range of both searches."""
RADIUS_OVER_DL = 0.1
"""Rod radius, units of dl, of the self-contact check."""
POINTS = 2001
"""dl/L_gb values of the brute-force scan (0.2% apart over :data:`BOUNDS`; 10 s in all)."""
QUICK_POINTS = 41
"""Values of the smoke test's scan, on :data:`QUICK_TARGETS` only."""
QUICK_TARGETS = ("random-15", "parabola")


def targets() -> dict[str, np.ndarray]:
    """The study's targets in units of dl: three forward-solved random rods (seed 7), the
    ``self-contact`` family's ``coil-61`` and the paper's four curves."""
    rng = np.random.default_rng(7)
    found = {}
    for n in (15, 24, 33):
        natural = np.interp(np.linspace(0, 1, n - 2), np.linspace(0, 1, 5),
                            rng.uniform(-.4, .4, 5))
        found[f"random-{n}"] = solve_static(natural, 0.05, rng.uniform(-1, 1)).xy
    found["coil-61"] = get_family("self-contact").make("coil-61").target
    for name in CURVES:
        found[name] = curve_target(name)[0]
    return found


def boundary(target: np.ndarray, points: int) -> dict:
    """The designable range's upper end and the brute-force boundaries of one target.

    Returns
    -------
    dict
        ``high`` (the upper end of the lowest interval of
        :func:`~rodbench.pipeline.designability.intervals`, None where nothing is designable),
        ``brute`` (the first scanned value above the lowest designable run that is not
        designable; None where the run reaches the scan's end), ``stability`` (the first
        scanned value whose closed form is not certified stable; None where none is),
        ``ratio`` (``high / brute``), ``step`` (the scan's relative spacing) and the wall
        times of both.
    """
    start = time.perf_counter()
    found = intervals(lambda x: evaluate(target, x, RADIUS_OVER_DL).designable, BOUNDS)
    search_s = time.perf_counter() - start
    grid = np.geomspace(*BOUNDS, points)
    start = time.perf_counter()
    scanned = [evaluate(target, float(x), RADIUS_OVER_DL) for x in grid]
    scan_s = time.perf_counter() - start
    flags = np.array([p.designable for p in scanned])
    brute = None
    if flags.any():
        first = int(np.argmax(flags))
        after = np.flatnonzero(~flags[first:])
        brute = float(grid[first + after[0]]) if after.size else None
    unstable = np.flatnonzero([not p.stable for p in scanned])
    high = found[0][1] if found else None
    return {"high": high, "brute": brute,
            "stability": float(grid[unstable[0]]) if unstable.size else None,
            "ratio": None if high is None or brute is None else high / brute,
            "step": float(grid[1] / grid[0] - 1.0), "search_s": search_s, "scan_s": scan_s}


def _value(x: float | None, digits: int = 4) -> str:
    return "-" if x is None else f"{x:.{digits}g}"


def run_designable(points: int = POINTS, *, quick: bool = False,
                   out: str = "reports/bench") -> dict:
    """The table of designable's upper ends against the brute-force scan (:func:`boundary`).

    Parameters
    ----------
    points : int
        Values of the brute-force scan.
    quick : bool
        :data:`QUICK_POINTS` values on :data:`QUICK_TARGETS`, for a smoke test.
    out : str
        Report folder.
    """
    chosen = targets()
    if quick:
        chosen = {name: chosen[name] for name in QUICK_TARGETS}
        points = QUICK_POINTS
    start = time.perf_counter()
    records = {name: boundary(target, points) for name, target in chosen.items()}
    wall = time.perf_counter() - start
    rows = [[name, str(len(target)), _value(r["high"]), _value(r["brute"]),
             _value(r["ratio"]), _value(r["stability"]),
             _value(None if r["high"] is None or r["stability"] is None
                    else r["high"] / r["stability"])]
            for (name, r), target in zip(records.items(), chosen.values(), strict=True)]
    ratios = [r["ratio"] for r in records.values() if r["ratio"] is not None]
    step = next(iter(records.values()))["step"]
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench designable-range benchmark",
        f"The upper end of `designable`'s range (scan and bisection to a relative 1e-3) against "
        f"a brute-force scan of {points} values of dl/L_gb over [{BOUNDS[0]:g}, {BOUNDS[1]:g}] "
        f"({100 * step:.2g}% apart), rod radius {RADIUS_OVER_DL:g} dl: the brute-force "
        f"boundary is the first scanned value above the lowest designable run that is not "
        f"designable, the stability boundary the first whose closed form is not certified "
        f"stable. Upper end over the brute-force boundary: "
        f"{min(ratios, default=math.nan):.4f} to {max(ratios, default=math.nan):.4f}. "
        f"{len(records)} targets in {wall:.0f} s.",
        markdown_table(["target", "N", "designable up to", "brute-force boundary", "ratio",
                        "stability boundary", "ratio to it"], rows),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    data = {"points": points, "bounds": list(BOUNDS), "results": records, "wall_time_s": wall,
            "machine": machine}
    files = write_study(out, "designable", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], "results": records}


STUDY = Study(
    name="designable",
    help="designable's upper end against a brute-force scan of dl/L_gb",
    description="Compare the upper end of the designable range (scan and bisection) with a "
    "brute-force scan of dl/L_gb on random rods, a coil and the paper's curves, and with the "
    "closed form's stability boundary.",
    run=run_designable,
    options=(
        Option("--points", f"values of the brute-force scan (default {POINTS})",
               type=argument_type(3), default=POINTS, metavar="P"),
    ),
)
"""``rodbench bench designable``."""
