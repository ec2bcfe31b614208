"""Report figures: speed against error, COCO-style ECDFs, anytime traces.

Each function draws one figure for a subset of the results (one family, or all of them) and
returns it as a :class:`Drawn`: the figure, or ``None`` where it would show nothing, and a
sentence for its caption (why it is left out, or which panel is). :func:`save` writes a figure
as PNG and SVG. Figures are built without pyplot, so no display or backend is involved. Every
axis fits the points drawn on it (:mod:`~rodbench.report.axes`) and every legend sits outside
the axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rodbench.plotting import save_figure
from rodbench.report.axes import log_limits, readable_log_ticks, spread_markers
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
from rodbench.report.units import relabel, time_label

TIME_FLOOR = 1e-6
"""Times below this (seconds) are drawn at it on log axes."""
WORK_FLOOR = 1e-3
"""Work below this (full-rod solves) is drawn at it on log axes."""
MEDIAN_MARKER_PT = 9.5
"""Diameter (points) of the median diamonds of the speed-against-error plot (``s = 90``)."""


@dataclass(frozen=True)
class Drawn:
    """A report figure, or ``None`` where it would be empty, and what its caption adds."""

    figure: Figure | None
    note: str = ""


def colors(labels: Sequence[str]) -> dict[str, tuple]:
    """One colour per label, the same in every figure of a report.

    Up to 10 labels take ``tab10``, up to 20 ``tab20``; beyond, ``tab20b`` and ``tab20c``
    follow, darkest shade of each of their hue groups first, so that up to 60 labels get
    distinct colours (a report of every solver and preset has about 25).
    """
    if len(labels) <= 10:
        table = list(matplotlib.colormaps["tab10"].colors)
    else:
        table = list(matplotlib.colormaps["tab20"].colors)
        for name in ("tab20b", "tab20c"):
            extra = matplotlib.colormaps[name].colors
            table += [extra[4 * group + shade] for shade in range(4) for group in range(5)]
    return {label: table[i % len(table)] for i, label in enumerate(sorted(labels))}


LEGEND_COLUMN_IN = 1.9
"""Width, inches, a legend column adds to a figure (a solver label at font size 8)."""


def outside_legend(fig: Figure, handles: list, labels: list[str], fontsize: float = 8,
                   **options) -> None:
    """A legend right of the axes, in as many columns as its entries need to fit the figure's
    height (about 1.75 font sizes an entry), the figure widened by a column's width for each
    column past the first so that the axes keep theirs."""
    rows = max(int((fig.get_figheight() * 72.0 - 36.0) // (1.75 * fontsize)), 1)
    columns = -(-len(labels) // rows)
    if columns > 1:
        fig.set_figwidth(fig.get_figwidth() + (columns - 1) * LEGEND_COLUMN_IN)
    fig.legend(handles, labels, fontsize=fontsize, loc="outside right upper",
               ncols=max(columns, 1), **options)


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


def _median_points(frame: pd.DataFrame) -> tuple[list[str], np.ndarray]:
    """Labels with a finite median score, and their (median time, median score), floored."""
    labels, points = [], []
    for label in order(frame):
        g = frame[frame["label"] == label]
        time, score = np.nanmedian(g["wall_time_s"]), np.median(g["score"])
        if np.isfinite(score) and np.isfinite(time):
            labels.append(label)
            points.append((max(time, TIME_FLOOR), max(score, ERROR_FLOOR)))
    return labels, np.array(points, dtype=float).reshape(-1, 2)


def speed_vs_error(frame: pd.DataFrame, palette: dict[str, tuple], title: str) -> Drawn:
    """Wall time against eq. (7) error per solved task, each solver's median, Pareto front.

    Both axes span the points drawn (:func:`~rodbench.report.axes.log_limits`); the error
    targets of the tables are drawn where they fall inside. Medians that would hide one
    another are drawn around their place (a black dot) with a thin line to it
    (:func:`~rodbench.report.axes.spread_markers`).
    """
    solved = frame[frame["solved"]]
    if solved.empty:
        return Drawn(None, "No task returned a converged, stable design: nothing to draw.")
    fig = Figure(figsize=(7.5, 4.8), layout="constrained")
    ax = fig.subplots()
    for label in order(frame):
        mine = solved[solved["label"] == label]
        ax.scatter(np.maximum(mine["wall_time_s"], TIME_FLOOR),
                   np.maximum(mine["score"], ERROR_FLOOR),
                   s=12, alpha=0.45, color=palette[label], linewidths=0)
    labels, medians = _median_points(frame)
    times = np.concatenate((np.maximum(solved["wall_time_s"], TIME_FLOOR), medians[:, 0]))
    errors = np.concatenate((np.maximum(solved["score"], ERROR_FLOOR), medians[:, 1]))
    ax.set(xscale="log", yscale="log", xlim=log_limits(times), ylim=log_limits(errors, 0.3),
           xlabel=time_label(), ylabel="error (eq. 7)", title=title)
    markers = [ax.scatter(*m, s=MEDIAN_MARKER_PT**2, marker="D", color=palette[label],
                          edgecolors="black", zorder=3, label=label)
               for label, m in zip(labels, medians, strict=True)]
    front = pareto_front(medians[:, 0], medians[:, 1]) if len(labels) else np.array([], int)
    rings = ax.scatter(*medians[front].T, s=260, facecolors="none", edgecolors="black",
                       linestyle="--", zorder=4, label="Pareto front") if front.size else None
    if front.size:
        ax.step(*medians[front].T, where="post", color="black", linestyle="--", linewidth=1)
    _error_targets(ax)
    for axis in (ax.xaxis, ax.yaxis):
        readable_log_ticks(axis)
    outside_legend(fig, *ax.get_legend_handles_labels())
    fig.draw_without_rendering()
    shown = spread_markers(ax, medians, MEDIAN_MARKER_PT)
    for marker, true, place in zip(markers, medians, shown, strict=True):
        if not np.allclose(true, place):
            ax.plot(*np.column_stack((true, place)), color="0.3", linewidth=0.7, zorder=2)
            ax.scatter(*true, s=10, color="black", zorder=5)
        marker.set_offsets([place])
    if rings is not None:
        rings.set_offsets(shown[front])
    return Drawn(fig)


def _error_targets(ax) -> None:
    """The tables' error targets that fall inside the y axis, as grey lines labelled on the
    right."""
    lo, hi = ax.get_ylim()
    inside = [t for t in TARGETS if lo <= t <= hi]
    for i, target in enumerate(inside):
        ax.axhline(target, color="0.8", linewidth=0.8, zorder=0,
                   label="error targets of the tables" if i == 0 else None)
        ax.annotate(f"{target:.0e}", (1.0, target), xycoords=("axes fraction", "data"),
                    xytext=(2, 0), textcoords="offset points", va="center", fontsize=7,
                    color="0.45")


def _ecdf_steps(lengths: np.ndarray, total: int, x_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Step coordinates of the fraction of ``total`` pairs reached by each run length."""
    finite = np.sort(lengths[np.isfinite(lengths)])
    x = np.concatenate((finite, [x_max]))
    y = np.concatenate((np.arange(1, finite.size + 1), [finite.size])) / total
    return x, y


PANELS = (("evaluations", 1.0, "evaluations"), ("work", WORK_FLOOR, "work (full-rod solves)"),
          ("seconds", TIME_FLOOR, "wall time (s)"))
"""The x axes of the ECDF and anytime figures: name, floor on a log axis, label."""


def _panel_note(kept: list[str], reason: str) -> str:
    """Caption sentence naming the panels left out of a figure, and why."""
    left_out = [name for name, _, _ in PANELS if name not in kept]
    if not left_out:
        return ""
    return f"The {' and '.join(left_out)} panel{'s' * (len(left_out) > 1)} {reason}."


def ecdf(frame: pd.DataFrame, palette: dict[str, tuple], title: str) -> Drawn:
    """Fraction of (task, target) pairs reached against evaluations, work and seconds.

    Targets are :data:`~rodbench.report.data.ECDF_TARGETS`; a run length is where a task's
    anytime trace first reaches a target. "best of all" takes, per (problem, target), the
    shortest run length of any solver. A panel no pair reached is left out, and the figure
    when no pair was reached at all (targets no rod holds, whose errors stay above the
    loosest target): an empty panel says nothing a caption cannot.
    """
    targets = np.array(ECDF_TARGETS)
    runs = [run_lengths(t, targets) for t in traces(frame)]
    by_kind = {
        "evaluations": np.array([r[0] for r in runs]).reshape(-1, targets.size),
        "work": np.array([r[2] for r in runs]).reshape(-1, targets.size),
        "seconds": np.array([r[1] for r in runs]).reshape(-1, targets.size),
    }
    panels = [(name, np.maximum(by_kind[name], floor), xlabel) for name, floor, xlabel in PANELS
              if np.isfinite(by_kind[name]).any()]
    if not panels:
        return Drawn(None, f"No task reached the loosest target, {targets[0]:.0e}, so every "
                     "ECDF would be zero everywhere; the figure is left out.")
    fig = Figure(figsize=(5 * len(panels), 4.2), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(panels), sharey=True))
    problems = frame["problem"].to_numpy()
    for ax, (_, lengths, xlabel) in zip(axes, panels, strict=True):
        finite = lengths[np.isfinite(lengths)]
        x_min, x_max = finite.min() / 1.5, 2 * finite.max()
        if x_max / x_min < 10.0:
            x_min, x_max = log_limits(finite, 0.2, 1.0)
        for label in order(frame):
            mine = lengths[(frame["label"] == label).to_numpy()]
            ax.step(*_ecdf_steps(mine.ravel(), mine.size, x_max), where="post",
                    color=palette[label], label=label)
        best = np.array([lengths[problems == p].min(axis=0) for p in np.unique(problems)])
        ax.step(*_ecdf_steps(best.ravel(), best.size, x_max), where="post", color="0.4",
                linewidth=3, alpha=0.4, label="best of all")
        ax.set_xlim(x_min, x_max)  # before the log scale: a family with one x has no range
        ax.set(xscale="log", xlabel=relabel(xlabel), ylim=(0, 1.02))
        readable_log_ticks(ax.xaxis)
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("fraction of (task, target) pairs")
    outside_legend(fig, *axes[0].get_legend_handles_labels())
    fig.suptitle(f"{title}: {targets.size} error targets from {targets[0]:.0e} to "
                 f"{targets[-1]:.0e}")
    note = _panel_note([name for name, _, _ in panels], "would be empty (no task recorded "
                       "that count when it reached a target) and is left out")
    return Drawn(fig, note)


def _on_grid(trace: np.ndarray, column: int, grid: np.ndarray) -> np.ndarray:
    """Best error so far at each grid point: infinite before the first trace point, and the
    last value carried to the end of the axis after the task ended."""
    if trace.shape[0] == 0:
        return np.full(grid.size, np.inf)
    index = np.searchsorted(trace[:, column], grid, side="right") - 1
    values = trace[np.maximum(index, 0), TRACE_ERROR]
    return np.where(index >= 0, values, np.inf)


def anytime(frame: pd.DataFrame, palette: dict[str, tuple], title: str) -> Drawn:
    """Median (line) and interquartile spread (band) of the best error so far, per solver,
    against evaluations, work and seconds.

    Every task counts at every point of the axis (COCO's convention): before its first trace
    point its best error is infinite, after its end its final best is carried on. Quantiles
    are order statistics (no interpolation), so each curve is monotone by construction; a
    curve starts where its median becomes finite. A panel whose count no trace records is
    left out, and the figure when no median becomes finite anywhere.
    """
    all_traces = traces(frame)
    columns = {"evaluations": TRACE_EVALS, "work": TRACE_WORK, "seconds": TRACE_SECONDS}
    curves = {name: _anytime_curves(frame, all_traces, columns[name], floor)
              for name, floor, _ in PANELS}
    panels = [(name, xlabel) for name, _, xlabel in PANELS if curves[name]]
    if not panels:
        return Drawn(None, "No task recorded an anytime trace with a finite error: the "
                     "figure is left out.")
    fig = Figure(figsize=(5 * len(panels), 4.2), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(panels), sharey=True))
    for ax, (name, xlabel) in zip(axes, panels, strict=True):
        for label, (x, q25, q50, q75) in curves[name].items():
            ax.plot(x, q50, color=palette[label], label=label)
            ax.fill_between(x, q25, q75, color=palette[label], alpha=0.2, linewidth=0)
        ax.set(xscale="log", yscale="log", xlabel=relabel(xlabel))
        ax.grid(True, which="major", alpha=0.3)
    values = np.concatenate([np.concatenate(c[1:]) for cs in curves.values()
                             for c in cs.values()])
    axes[0].set_ylim(log_limits(values, 0.1, 1.0))
    for ax in axes:
        readable_log_ticks(ax.xaxis)
    readable_log_ticks(axes[0].yaxis)
    axes[0].set_ylabel("best error so far")
    outside_legend(fig, *axes[0].get_legend_handles_labels())
    fig.suptitle(f"{title}: median and interquartile range")
    note = _panel_note([name for name, _ in panels], "would be empty (the traces of these "
                       "tasks do not record that count) and is left out")
    return Drawn(fig, note)


def _anytime_curves(
    frame: pd.DataFrame, all_traces: list[np.ndarray], column: int, floor: float
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """Per solver with a finite median somewhere: x, first quartile, median and third
    quartile of the best error so far on a log grid of ``column`` (floored at ``floor``, the
    quartiles at :data:`~rodbench.report.data.ERROR_FLOOR`; an infinite third quartile is
    NaN, a gap in the band)."""
    xs = np.concatenate([t[:, column] for t in all_traces if t.size] or [np.ones(1)])
    xs = xs[np.isfinite(xs)]
    if xs.size == 0:
        return {}
    grid = np.geomspace(max(xs.min(), floor), max(xs.max(), floor) * 1.01, 80)
    curves = {}
    for label in order(frame):
        mine = [t for t, lb in zip(all_traces, frame["label"], strict=True) if lb == label]
        values = np.array([_on_grid(t, column, grid) for t in mine])
        q25, q50, q75 = np.quantile(values, [0.25, 0.5, 0.75], axis=0, method="inverted_cdf")
        shown = np.isfinite(q50)
        if shown.any():
            top = np.where(np.isfinite(q75), q75, np.nan)[shown]
            curves[label] = (grid[shown], np.maximum(q25[shown], ERROR_FLOOR),
                             np.maximum(q50[shown], ERROR_FLOOR), np.maximum(top, ERROR_FLOOR))
    return curves
