"""A problem drawn as a figure: its target, what else is known of it, and its scene.

``rodbench show`` writes :func:`problem_figure` to a PNG. Matplotlib is imported when a
figure is made, not with the package.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from rodbench.benchmark.problem import Problem
from rodbench.model.geometry import turning_to_xy
from rodbench.model.scene import Scene

if TYPE_CHECKING:
    from matplotlib.figure import Figure

FEASIBILITY = {True: "feasible", False: "infeasible", None: "feasibility unknown"}
"""How a figure's title says :attr:`Problem.feasible <rodbench.benchmark.problem.Problem.
feasible>`."""


def problem_figure(problem: Problem) -> Figure:
    """The target of a problem, with its true natural shape, clean target and measured
    points where known, its clamped edge and its scene, in units of the edge length.

    Parameters
    ----------
    problem : Problem
        For example ``rodbench.benchmark.suites.get_problem("noisy/smooth-1e-3")``.

    Returns
    -------
    matplotlib.figure.Figure
        A figure not attached to pyplot (so nothing is shown or kept alive): save it with
        ``figure.savefig(path)``.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 5.6))
    ax = fig.subplots()
    if problem.natural is not None:
        natural = turning_to_xy(problem.natural, problem.theta0, origin=tuple(problem.target[0]))
        ax.plot(*natural.T, "-", color="0.6", lw=1.2, label="true natural (undeformed)")
    if problem.clean_target is not None:
        ax.plot(*problem.clean_target.T, "-", color="tab:green", lw=1.2, label="clean target")
    if "polyline" in problem.tags:
        ax.plot(*np.asarray(problem.tags["polyline"]).T, "x", color="tab:orange", ms=4,
                label="measured points")
    ax.plot(*problem.target.T, ".-", color="tab:blue", ms=3, lw=0.8, label="target (deformed)")
    ax.plot(*problem.target[:2].T, "-", color="k", lw=3, label="clamped edge")
    draw_scene(ax, problem.scene, problem.target)
    scene = "" if problem.scene is None else f"\n{problem.scene.describe()}"
    ax.set_title(f"{problem.name}@{problem.seed}: N = {problem.n_nodes}, "
                 f"dl/L_gb = {problem.dl_over_lgb:.4g}, {FEASIBILITY[problem.feasible]}{scene}",
                 fontsize=10)
    ax.set_xlabel("x / dl")
    ax.set_ylabel("y / dl")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return fig


def draw_scene(ax: Any, scene: Scene | None, xy: np.ndarray) -> None:
    """Draw a scene's point masses (discs, area by mass), point forces (arrows, a tenth of the
    rod's length per unit of its own weight) and a held far end on the deformed nodes ``xy``
    (docs/physics.md, section 10); nothing for the default scene."""
    if scene is None:
        return
    n = xy.shape[0]
    for i, (node, mass) in enumerate(scene.point_masses):
        ax.plot(*xy[node % n], "o", color="k", ms=4 + 8 * min(mass, 2.0) ** 0.5,
                label="point mass" if i == 0 else None)
    scale = 0.1 * (n - 1)
    for i, (node, fx, fy) in enumerate(scene.point_forces):
        x, y = xy[node % n]
        ax.annotate("", xy=(x + scale * fx, y + scale * fy), xytext=(x, y),
                    arrowprops={"arrowstyle": "->", "color": "tab:red"})
        if i == 0:
            ax.plot([], [], "-", color="tab:red", label="point force")
    if scene.support != "clamped-free":
        ax.plot(*xy[-1], "^" if scene.support == "clamped-pinned" else "s", color="k", ms=8,
                label=scene.support.replace("clamped-", "far end "))
