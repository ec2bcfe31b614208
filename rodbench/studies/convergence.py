"""``rodbench bench convergence``: how the rod a person makes converges with the number of nodes.

For each scene (the rod's own weight, a tip mass, a point force, a radius profile, buoyancy, a
far end pinned and one clamped) a continuous rod with a curved natural shape is solved on one
discrete rod clamped at the middle of its first edge (:func:`rodbench.model.physical.
solve_on_grid`) at N = 21 to 321 nodes and read at 41 points. The error of each N is its
largest distance, over L, from the extrapolation of N = 321 and 641 (the reference), and the
observed order is ``log(e_N / e_2N) / log(dl_N / dl_2N)`` (docs/physics.md, section 13).
"""

from __future__ import annotations

import math
import time

import numpy as np

from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.continuum import extrapolate, smooth_curve
from rodbench.model.geometry import turning_to_xy
from rodbench.model.physical import PhysicalRod, solve_on_grid
from rodbench.model.scene import Scene
from rodbench.studies import write_study
from rodbench.studies.study import Study

NODES = (21, 41, 81, 161, 321)
"""The node counts whose error the study reports."""
QUICK_NODES = (21, 41, 81)
REFERENCE = (321, 641)
"""The two rods whose extrapolation is the reference."""
QUICK_REFERENCE = (161, 321)
N_POINTS = 41
"""The points of the shape (the arc lengths the rods are read at)."""
LENGTH_OVER_LGB = 2.0
"""``L / L_gb`` of every case: ``q = rho A g L^3 / EI = 4``."""


def _natural() -> np.ndarray:
    """The natural shape's 41 points: a rod of length 1 curling down, 0.3 rad up at the clamp
    (turning angles ``-0.6 (0.5 + 0.5 s) / 40``)."""
    s = np.linspace(0.0, 1.0, N_POINTS)[1:-1]
    return turning_to_xy(-0.6 * (0.5 + 0.5 * s) / (N_POINTS - 1), 0.3, 1.0 / (N_POINTS - 1))


def scenes() -> dict[str, Scene | None]:
    """The cases, each a scene for the natural shape's 41 points."""
    taper = np.linspace(1.0, 0.6, N_POINTS)
    return {
        "own weight": None,
        "tip mass": Scene(point_masses=((-1, 0.5),)),
        "point force": Scene(point_forces=((20, 0.2, 0.3),)),
        "radius profile": Scene(stiffness=tuple(taper[1:-1] ** 4), weight=tuple(taper**2)),
        "buoyancy": Scene(gravity_scale=0.5),
        "far end pinned": Scene(support="clamped-pinned", far_end=(0.8, -0.1)),
        "far end clamped": Scene(support="clamped-clamped", far_end=(0.8, -0.1, -0.3)),
    }


def convergence(nodes: tuple[int, ...] = NODES,
                reference: tuple[int, int] = REFERENCE) -> list[dict]:
    """One row per scene: the error at each N of ``nodes`` and the observed orders."""
    points = _natural()
    curve = smooth_curve(points)
    rows = []
    for name, scene in scenes().items():
        rod = PhysicalRod(curve, points[0], curve.length / LENGTH_OVER_LGB, scene,
                          curve.length / (N_POINTS - 1), curve.s)
        coarse, _, grid_a = solve_on_grid(rod, reference[0], curve.s)
        fine, _, grid_b = solve_on_grid(rod, reference[1], curve.s)
        truth = extrapolate(coarse, fine, grid_a.dl / grid_b.dl)
        errors, spacing, ok = [], [], True
        for n in nodes:
            xy, eq, grid = solve_on_grid(rod, n, curve.s)
            ok = ok and eq.ok
            errors.append(float(np.max(np.hypot(*(xy - truth).T))) / curve.length)
            spacing.append(grid.dl)
        orders = [math.log(errors[k] / errors[k + 1]) / math.log(spacing[k] / spacing[k + 1])
                  for k in range(len(nodes) - 1)]
        rows.append({"scene": name, "nodes": list(nodes), "errors": errors, "orders": orders,
                     "ok": ok})
    return rows


def convergence_markdown(rows: list[dict]) -> str:
    """The table: one row per scene, the error at each N, then the observed orders."""
    nodes = rows[0]["nodes"]
    head = ("| scene | " + " | ".join(f"N = {n}" for n in nodes) + " | observed order |\n|---|"
            + "---|" * (len(nodes) + 1))
    lines = [f"| {r['scene']} | " + " | ".join(f"{e:.2e}" for e in r["errors"])
             + " | " + ", ".join(f"{o:.2f}" for o in r["orders"]) + " |" for r in rows]
    return "\n".join([head, *lines])


def run_convergence(*, quick: bool = False, out: str = "reports/bench") -> dict:
    """The study: the table, the machine, the wall time (``quick``: N = 21 to 81 against 161
    and 321)."""
    nodes, reference = (QUICK_NODES, QUICK_REFERENCE) if quick else (NODES, REFERENCE)
    start = time.perf_counter()
    rows = convergence(nodes, reference)
    wall = time.perf_counter() - start
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench convergence of the rod a person makes",
        f"Largest distance over L at {N_POINTS} points from the continuous rod (the "
        f"extrapolation of N = {reference[0]} and {reference[1]}), for one discrete rod clamped "
        f"at the middle of its first edge, L / L_gb = {LENGTH_OVER_LGB:g} ({wall:.1f} s).",
        convergence_markdown(rows),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    data = {"results": rows, "reference": list(reference), "wall_time_s": wall,
            "machine": machine}
    files = write_study(out, "convergence", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], "results": rows}


STUDY = Study(
    name="convergence",
    help="the error of the rod a person makes against N, with its observed order, per scene",
    description="Solve a curved continuous rod in seven scenes (own weight, tip mass, point "
    "force, radius profile, buoyancy, far end pinned and clamped) on one discrete rod clamped "
    "at the middle of its first edge at N = 21 to 321, and report its largest distance from "
    "the continuum at 41 points and the observed order.",
    run=run_convergence,
)
"""``rodbench bench convergence``."""
