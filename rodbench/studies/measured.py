"""``bench measured``: designs from noisy measured shapes against the clean shape.

The ``noisy`` family's instances with noise on every point, the clamp included
(``tendril-all-<level>``: the paper's tendril, N = 101; ``smooth-all-<level>``: a random smooth
rod per seed, N = 60), seeds 0 to ``draws - 1``. Each measured polyline is fitted as the
measurement it is (:func:`rodbench.inverse.measured.fit_measured`, node to node, the
regularisation weight by generalised cross-validation) with the clamp fitted (only the node
count given, as ``rodbench design`` fits points) or stated (the clean shape's clamp point and
angle); the fitted shape's closed-form natural shape (docs/physics.md, section 4) is solved
forward at its clamp, and that design is scored by its eq. (7) error against the clean shape
over the noisy points' own eq. (7) error (docs/physics.md, sections 6 and 8).
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from rodbench.benchmark.suites import make_problem
from rodbench.inverse.closed_form import natural_from_turning
from rodbench.inverse.measured import fit_measured
from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.geometry import clamp_angle
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import error_eq7
from rodbench.studies import markdown_table, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

LEVELS = ("1e-4", "1e-3", "3e-3")
"""Noise levels, standard deviation per coordinate as a fraction of the rod length L."""
SHAPES = ("tendril", "smooth")
"""Clean shapes of the ``noisy`` family: the paper's tendril and random smooth rods."""
CLAMPS = ("fitted", "stated")
"""The clamp fitted with the rest, or stated (the clean shape's clamp point and angle)."""
DRAWS = 8
"""Seeds per noise level and shape."""
QUICK_DRAWS = 1
"""Seeds per cell of the smoke test (``--quick``), at :data:`QUICK_LEVELS` only."""
QUICK_LEVELS = ("1e-3",)
"""Noise levels of the smoke test."""


def design_ratio(shape: str, level: str, seed: int, clamp: str) -> dict:
    """One draw: the design's eq. (7) error from the clean shape over the noisy points'.

    Parameters
    ----------
    shape : {"tendril", "smooth"}
        Clean shape (:data:`SHAPES`).
    level : str
        Noise level, a fraction of L (:data:`LEVELS`).
    seed : int
        The draw (the instance's seed).
    clamp : {"fitted", "stated"}
        Whether the clamp is fitted or stated (:data:`CLAMPS`).

    Returns
    -------
    dict
        ``ratio`` (design error over the points' error; ``None`` where no stable design came
        out), ``design_error`` and ``noise_error`` (eq. 7, over L), the fit's ``alpha``, its
        estimated ``noise`` over L, the true ``noise_level`` and the fit's ``wall_time_s``.
    """
    problem = make_problem("noisy", f"{shape}-all-{level}", seed)
    points = np.asarray(problem.tags["polyline"], dtype=float)
    clean = problem.clean_target
    stated = {}
    if clamp == "stated":
        stated = {"clamp_point": tuple(clean[0]), "clamp_angle": float(clamp_angle(clean))}
    start = time.perf_counter()
    fit = fit_measured(points, n_nodes=problem.n_nodes, **stated)
    wall = time.perf_counter() - start
    inverse = natural_from_turning(fit.turning, problem.dl_over_lgb, fit.clamp_angle)
    eq = solve_static(inverse.natural, problem.dl_over_lgb, fit.clamp_angle)
    noise_error = error_eq7(points, clean)
    design_error = error_eq7(fit.clamp_point + fit.dl * eq.xy, clean) if eq.ok else None
    return {
        "shape": shape, "level": level, "seed": seed, "clamp": clamp,
        "ratio": None if design_error is None else design_error / noise_error,
        "design_error": design_error, "noise_error": noise_error, "alpha": fit.alpha,
        "noise": fit.noise / (problem.n_nodes - 1), "noise_level": float(level),
        "wall_time_s": wall,
    }


def _cell(records: list[dict]) -> str:
    """``median (largest)`` of the ratios of one cell; a failed design counts as the largest."""
    ratios = [r["ratio"] for r in records]
    if any(r is None for r in ratios):
        return f"{statistics.median(r for r in ratios if r is not None):.2f} (no design)"
    return f"{statistics.median(ratios):.2f} ({max(ratios):.2f})"


def run_measured(draws: int = DRAWS, *, quick: bool = False, out: str = "reports/bench") -> dict:
    """The design-over-noise table of measured shapes (:func:`design_ratio` for every draw).

    Parameters
    ----------
    draws : int
        Seeds per noise level and shape.
    quick : bool
        :data:`QUICK_DRAWS` draws at :data:`QUICK_LEVELS`, for a smoke test.
    out : str
        Report folder.
    """
    levels = QUICK_LEVELS if quick else LEVELS
    draws = QUICK_DRAWS if quick else draws
    start = time.perf_counter()
    records = [design_ratio(shape, level, seed, clamp)
               for level in levels for shape in SHAPES for clamp in CLAMPS
               for seed in range(draws)]
    wall = time.perf_counter() - start
    rows = []
    for level in levels:
        row = [level]
        for shape in SHAPES:
            for clamp in CLAMPS:
                row.append(_cell([r for r in records if (r["level"], r["shape"], r["clamp"])
                                  == (level, shape, clamp)]))
        rows.append(row)
    headers = ["noise (of L)"] + [f"{shape}, clamp {clamp}" for shape in SHAPES
                                  for clamp in CLAMPS]
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench measured-shape benchmark",
        f"Noise on every point (clamp included), node to node: the eq. (7) error of the design "
        f"against the clean shape over that of the noisy points, median (largest) of {draws} "
        f"draws (the paper's tendril, N = 101; random smooth rods, N = 60; the `noisy` "
        f"family's `-all-` instances, seeds 0 to {draws - 1}). Regularisation weight by "
        f"generalised cross-validation; the clamp fitted, or stated as the clean shape's. "
        f"{len(records)} fits in {wall:.0f} s.",
        markdown_table(headers, rows),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    data = {"draws": draws, "levels": list(levels), "results": records, "wall_time_s": wall,
            "machine": machine}
    files = write_study(out, "measured", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], "results": records}


STUDY = Study(
    name="measured",
    help="designs from noisy measured shapes against the clean shape",
    description="Fit the noisy family's measured tendrils and random smooth rods (noise "
    "of 1e-4, 1e-3 and 3e-3 L on every point), clamp fitted or stated, and report the "
    "design's eq. (7) error from the clean shape over the noisy points' own.",
    run=run_measured,
    options=(
        Option("--draws", "seeds per noise level and shape (default 8)",
               type=argument_type(1), default=8, metavar="D"),
    ),
)
"""``rodbench bench measured``."""
