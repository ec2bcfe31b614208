"""Galleries in the manner of paper Figs. 7 and 8: for one instance, the target, each solver's
deformed design and natural shape, and the turning angles.

The designs are the natural turning angles stored with each row; their deformed shapes are
recomputed with the static forward model in the design's scene
(:func:`~rodbench.report.data.design_forward`: the problem's, or that of the row's
parameters where its design space sets the scene), and the targets come from
``problems.jsonl``. A row whose scene cannot be rebuilt (parameters not recorded) is left
out.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rodbench.benchmark.problem import Problem
from rodbench.model.geometry import turning_to_xy
from rodbench.report.data import design_clamp, design_forward, order
from rodbench.report.figures import outside_legend

GALLERY_SIZE = 4
"""Instances drawn."""
GALLERY_FAMILIES = ("paper-special", "random-smooth")
"""Families drawn first (those of paper Figs. 8 and 7), then the others by name."""


def gallery_problems(frame: pd.DataFrame, problems: dict[str, Problem]) -> list[str]:
    """Up to :data:`GALLERY_SIZE` problem ids, one family at a time in turn."""
    with_design = frame[frame["natural"].notna()]
    ids = [p for p in sorted(with_design["problem"].unique()) if p in problems]
    rank = {family: i for i, family in enumerate(GALLERY_FAMILIES)}
    families = sorted({problems[p].family for p in ids},
                      key=lambda f: (rank.get(f, len(rank)), f))
    queues = [[p for p in ids if problems[p].family == f] for f in families]
    chosen: list[str] = []
    while len(chosen) < GALLERY_SIZE and any(queues):
        for queue in queues:
            if queue and len(chosen) < GALLERY_SIZE:
                chosen.append(queue.pop(0))
    return chosen


def representative(rows: pd.DataFrame) -> dict[str, pd.Series]:
    """Per solver, the row of median score among its solved repeats (else any design)."""
    chosen = {}
    for label in order(rows):
        mine = rows[(rows["label"] == label) & rows["natural"].notna()]
        if mine.empty:
            continue
        solved = mine[mine["solved"]].sort_values("score", kind="stable")
        pick = solved.iloc[(len(solved) - 1) // 2] if len(solved) else mine.iloc[0]
        chosen[label] = pick
    return chosen


FEW_ANGLES = 3
"""Up to this many turning angles are drawn as markers side by side, one column per angle,
instead of lines over the nodes (a 3-node rod has one angle: a line of one point is
invisible)."""


def gallery(problem: Problem, rows: pd.DataFrame, palette: dict[str, tuple]) -> Figure:
    """Target and designs (deformed), natural shapes, and turning angles of one instance.

    One legend, outside the panels, names every line: the solvers' colours are the same in
    all three panels.
    """
    fig = Figure(figsize=(15, 4.3), layout="constrained")
    ax_def, ax_nat, ax_turn = fig.subplots(1, 3)
    origin = tuple(problem.target[0])
    theta0 = problem.theta0
    grey = {"color": "0.55", "linewidth": 4, "alpha": 0.6}
    ax_def.plot(*problem.target.T, **grey, label="target")
    angles = {"target (deformed)": (problem.target_turning, {"color": "0.55"})}
    if problem.natural is not None:
        ax_nat.plot(*turning_to_xy(problem.natural, theta0, 1.0, origin).T, "k--",
                    linewidth=1.5, label="true natural")
        angles["true natural"] = (problem.natural, {"color": "black", "linestyle": "--"})
    for label, row in representative(rows).items():
        forward = design_forward(problem, row.get("parameters"))
        if forward is None:
            continue
        natural = np.asarray(json.loads(row["natural"]), dtype=float)
        point, angle = design_clamp(problem, row.get("clamp"))
        deformed = forward(natural, problem.dl_over_lgb, angle).xy + point
        style = {"color": palette[label], "linewidth": 1.2}
        ax_def.plot(*deformed.T, **style, label=f"{label} ({row['error']:.1e})")
        ax_nat.plot(*turning_to_xy(natural, angle, 1.0, tuple(point)).T, **style)
        angles[label] = (natural, {"color": palette[label]})
    _turning_panel(ax_turn, angles, problem.n_nodes)
    for ax, title in ((ax_def, "deformed: target and designs"), (ax_nat, "natural shapes")):
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(title=title, xlabel="x / dl", ylabel="y / dl")
    handles, labels = ax_def.get_legend_handles_labels()
    handles += [h for h in ax_nat.get_lines() if h.get_label() == "true natural"]
    labels += ["true natural"] * (problem.natural is not None)
    outside_legend(fig, handles, labels, fontsize=7, title="solver (error of its design)",
                   title_fontsize=7)
    fig.suptitle(f"{problem.name} (seed {problem.seed}): N = {problem.n_nodes}, "
                 f"dl/L_gb = {problem.dl_over_lgb:.4g}")
    return fig


def _turning_panel(ax, angles: dict[str, tuple[np.ndarray, dict]], n_nodes: int) -> None:
    """Turning angles per node: lines, or for :data:`FEW_ANGLES` angles or fewer, one marker
    per curve side by side at each node, the target's a wide grey bar, each value labelled
    when there is a single angle."""
    nodes = np.arange(1, n_nodes - 1)
    ax.set(title="turning angles", xlabel="node", ylabel="angle (rad)")
    if nodes.size > FEW_ANGLES:
        for name, (values, style) in angles.items():
            if name == "target (deformed)":
                ax.plot(nodes, values, color="0.55", linewidth=4, alpha=0.6)
            else:
                ax.plot(nodes, values, **style, linewidth=1.2, marker=".", markersize=3)
        return
    offsets = np.linspace(-0.3, 0.3, len(angles))
    for offset, (name, (values, style)) in zip(offsets, angles.items(), strict=True):
        if name == "target (deformed)":
            ax.hlines(values, nodes - 0.4, nodes + 0.4, color="0.55", linewidth=4, alpha=0.6)
            if nodes.size == 1:
                ax.annotate(f"target {values[0]:.3f}", (nodes[0] - 0.4, values[0]), fontsize=7,
                            xytext=(0, -10), textcoords="offset points", color="0.35")
            continue
        ax.plot(nodes + offset, values, linestyle="none", marker="o", markersize=6,
                color=style["color"], markeredgecolor="black", markeredgewidth=0.5)
        if nodes.size == 1:
            ax.annotate(f"{values[0]:.3f}", (nodes[0] + offset, values[0]), fontsize=6,
                        xytext=(0, 5), textcoords="offset points", ha="center",
                        rotation=90)
    ax.set_xticks(nodes)
    ax.set_xlim(nodes[0] - 0.5, nodes[-1] + 0.5)
    ax.margins(y=0.2)
