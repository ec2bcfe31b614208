"""Report figures: speed against error, COCO-style ECDFs, anytime traces.

Each function draws one figure for a subset of the results (one family, or all of them) and
returns it; :func:`save` writes it as PNG and SVG. Figures are built without pyplot, so no
display or backend is involved.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rodbench.plotting import save_figure
from rodbench.report.data import (
    ECDF_TARGETS,
    ERROR_FLOOR,
    TARGETS,
    TRACE_ERROR,
    TRACE_EVALS,
    TRACE_SECONDS,
    TRACE_WORK,
    order,
    run_lengths,
    traces,
)

TIME_FLOOR = 1e-6
"""Times below this (seconds) are drawn at it on log axes."""
WORK_FLOOR = 1e-3
"""Work below this (full-rod solves) is drawn at it on log axes."""


def colors(labels: Sequence[str]) -> dict[str, tuple]:
    """One colour per label, the same in every figure of a report."""
    cmap = matplotlib.colormaps["tab10" if len(labels) <= 10 else "tab20"]
    return {label: cmap(i % cmap.N) for i, label in enumerate(sorted(labels))}


def save(fig: Figure, directory: Path, name: str) -> list[Path]:
    """Write ``directory/name.png`` (120 dpi) and ``.svg``; returns the paths."""
    return save_figure(fig, directory, name, dpi=120)


def pareto_front(times: np.ndarray, errors: np.ndarray) -> np.ndarray:
    """Indices of the points no other point beats in both time and error, by time."""
    front, best = [], np.inf
    for i in np.lexsort((errors, times)):
        if errors[i] < best:
            front.append(i)
            best = errors[i]
    return np.array(front, dtype=int)


def speed_vs_error(frame: pd.DataFrame, palette: dict[str, tuple], title: str) -> Figure:
    """Wall time against eq. (7) error per solved task, each solver's median, Pareto front."""
    fig = Figure(figsize=(7, 4.8), layout="constrained")
    ax = fig.subplots()
    labels = order(frame)
    medians = []
    for label in labels:
        g = frame[frame["label"] == label]
        solved = g[g["solved"]]
        ax.scatter(np.maximum(solved["wall_time_s"], TIME_FLOOR),
                   np.maximum(solved["score"], ERROR_FLOOR),
                   s=12, alpha=0.45, color=palette[label], linewidths=0)
        medians.append((np.nanmedian(g["wall_time_s"]), np.median(g["score"])))
        if np.isfinite(medians[-1][1]):
            ax.scatter(max(medians[-1][0], TIME_FLOOR), max(medians[-1][1], ERROR_FLOOR),
                       s=90, marker="D", color=palette[label], edgecolors="black", zorder=3,
                       label=label)
    times, errors = (np.array(v, dtype=float) for v in zip(*medians, strict=True))
    finite = np.flatnonzero(np.isfinite(errors))
    front = finite[pareto_front(times[finite], errors[finite])]
    if front.size:
        x, y = np.maximum(times[front], TIME_FLOOR), np.maximum(errors[front], ERROR_FLOOR)
        ax.step(x, y, where="post", color="black", linestyle="--", linewidth=1)
        ax.scatter(x, y, s=260, facecolors="none", edgecolors="black", linestyle="--",
                   zorder=4, label="Pareto front")
    for i, target in enumerate(TARGETS):
        ax.axhline(target, color="0.8", linewidth=0.8, zorder=0,
                   label="error targets of the tables" if i == 0 else None)
        ax.annotate(f"{target:.0e}", (1.0, target), xycoords=("axes fraction", "data"),
                    xytext=(2, 0), textcoords="offset points", va="center", fontsize=7,
                    color="0.45")
    ax.set(xscale="log", yscale="log", xlabel="wall time (s)", ylabel="error (eq. 7)",
           title=title)
    fig.legend(fontsize=8, loc="outside right upper")
    return fig


def _ecdf_steps(lengths: np.ndarray, total: int, x_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Step coordinates of the fraction of ``total`` pairs reached by each run length."""
    finite = np.sort(lengths[np.isfinite(lengths)])
    x = np.concatenate((finite, [x_max]))
    y = np.concatenate((np.arange(1, finite.size + 1), [finite.size])) / total
    return x, y


def ecdf(frame: pd.DataFrame, palette: dict[str, tuple], title: str) -> Figure:
    """Fraction of (task, target) pairs reached against evaluations, work and seconds.

    Targets are :data:`~rodbench.report.data.ECDF_TARGETS`; a run length is where a task's
    anytime trace first reaches a target. "best of all" takes, per (problem, target), the
    shortest run length of any solver.
    """
    targets = np.array(ECDF_TARGETS)
    runs = [run_lengths(t, targets) for t in traces(frame)]
    evals = np.array([r[0] for r in runs]).reshape(-1, targets.size)
    secs = np.array([r[1] for r in runs]).reshape(-1, targets.size)
    work = np.array([r[2] for r in runs]).reshape(-1, targets.size)
    fig = Figure(figsize=(15, 4.2), layout="constrained")
    axes = fig.subplots(1, 3, sharey=True)
    for ax, lengths, floor, xlabel in ((axes[0], evals, 1.0, "evaluations"),
                                       (axes[1], work, WORK_FLOOR, "work (full-rod solves)"),
                                       (axes[2], secs, TIME_FLOOR, "seconds")):
        lengths = np.maximum(lengths, floor)
        finite = lengths[np.isfinite(lengths)]
        x_max = 2 * finite.max() if finite.size else 10 * floor
        for label in order(frame):
            mine = lengths[(frame["label"] == label).to_numpy()]
            ax.step(*_ecdf_steps(mine.ravel(), mine.size, x_max), where="post",
                    color=palette[label], label=label)
        problems = frame["problem"].to_numpy()
        best = np.array([lengths[problems == p].min(axis=0) for p in np.unique(problems)])
        ax.step(*_ecdf_steps(best.ravel(), best.size, x_max), where="post", color="0.4",
                linewidth=3, alpha=0.4, label="best of all")
        x_min = finite.min() / 1.5 if finite.size else floor
        ax.set_xlim(x_min, x_max)  # before the log scale: a family no one reached has one x
        ax.set(xscale="log", xlabel=xlabel, ylim=(0, 1.02))
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("fraction of (task, target) pairs")
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="outside right upper")
    fig.suptitle(f"{title}: {targets.size} error targets from {targets[0]:.0e} to "
                 f"{targets[-1]:.0e}")
    return fig


def _on_grid(trace: np.ndarray, column: int, grid: np.ndarray) -> np.ndarray:
    """Best error so far at each grid point: infinite before the first trace point, and the
    last value carried to the end of the axis after the task ended."""
    if trace.shape[0] == 0:
        return np.full(grid.size, np.inf)
    index = np.searchsorted(trace[:, column], grid, side="right") - 1
    values = trace[np.maximum(index, 0), TRACE_ERROR]
    return np.where(index >= 0, values, np.inf)


def anytime(frame: pd.DataFrame, palette: dict[str, tuple], title: str) -> Figure:
    """Median (line) and interquartile spread (band) of the best error so far, per solver,
    against evaluations, work and seconds.

    Every task counts at every point of the axis (COCO's convention): before its first trace
    point its best error is infinite, after its end its final best is carried on. Quantiles
    are order statistics (no interpolation), so each curve is monotone by construction; a
    curve starts where its median becomes finite.
    """
    all_traces = traces(frame)
    fig = Figure(figsize=(15, 4.2), layout="constrained")
    axes = fig.subplots(1, 3, sharey=True)
    for ax, column, floor, xlabel in ((axes[0], TRACE_EVALS, 1.0, "evaluations"),
                                      (axes[1], TRACE_WORK, WORK_FLOOR, "work (full-rod solves)"),
                                      (axes[2], TRACE_SECONDS, TIME_FLOOR, "seconds")):
        xs = np.concatenate([t[:, column] for t in all_traces if t.size] or [np.ones(1)])
        xs = xs[np.isfinite(xs)] if np.isfinite(xs).any() else np.ones(1)
        grid = np.geomspace(max(xs.min(), floor), max(xs.max(), floor) * 1.01, 80)
        for label in order(frame):
            mine = [t for t, lb in zip(all_traces, frame["label"], strict=True) if lb == label]
            values = np.array([_on_grid(t, column, grid) for t in mine])
            q25, q50, q75 = np.quantile(values, [0.25, 0.5, 0.75], axis=0,
                                        method="inverted_cdf")
            shown = np.isfinite(q50)
            if not shown.any():
                continue
            x, top = grid[shown], np.where(np.isfinite(q75), q75, np.nan)[shown]
            ax.plot(x, np.maximum(q50[shown], ERROR_FLOOR), color=palette[label], label=label)
            ax.fill_between(x, np.maximum(q25[shown], ERROR_FLOOR), np.maximum(top, ERROR_FLOOR),
                            color=palette[label], alpha=0.2, linewidth=0)
        ax.set(xscale="log", yscale="log", xlabel=xlabel)
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("best error so far")
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="outside right upper")
    fig.suptitle(f"{title}: median and interquartile range")
    return fig
