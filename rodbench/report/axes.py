"""Axes that fit their data: log limits around the points drawn, plain tick labels on narrow
log ranges, and markers that would hide one another moved apart."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

NARROW_DECADES = 2.0
"""A log axis spanning fewer decades than this gets ticks at 1, 2 and 5 times the powers of
ten, labelled plainly (``0.05``, ``0.1``, ``0.2``)."""
VERY_NARROW_DECADES = 0.6
"""A log axis spanning fewer decades than this gets ticks at every digit times a power of ten."""


def log_limits(values: np.ndarray, pad_decades: float = 0.2,
               min_decades: float = 1.0) -> tuple[float, float]:
    """Limits of a log axis around the finite positive ``values``.

    ``lo = min / 10^pad`` and ``hi = max * 10^pad``, widened about their geometric mean to at
    least ``min_decades`` decades, so that points at one value sit in the middle of a readable
    axis instead of at the edge of one that spans many empty decades.
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return 0.1, 10.0
    lo, hi = math.log10(v.min()) - pad_decades, math.log10(v.max()) + pad_decades
    if hi - lo < min_decades:
        middle = 0.5 * (lo + hi)
        lo, hi = middle - 0.5 * min_decades, middle + 0.5 * min_decades
    return 10.0**lo, 10.0**hi


def _plain(value: float, _position: float) -> str:
    return f"{value:g}"


def readable_log_ticks(axis: Axis) -> None:
    """Tick labels that cannot collide on a narrow log axis.

    Matplotlib labels the minor ticks of a log axis spanning less than about a decade as
    ``3×10⁰ 4×10⁰ ...``, which run into each other. Below :data:`NARROW_DECADES` decades the
    ticks go to 1, 2 and 5 times the powers of ten (every digit below
    :data:`VERY_NARROW_DECADES`), labelled plainly, and the minor ticks lose their labels.
    Wider axes keep matplotlib's labels at the powers of ten.
    """
    lo, hi = sorted(axis.get_view_interval())
    if not (lo > 0 and math.isfinite(hi)):
        return
    decades = math.log10(hi / lo)
    if decades >= NARROW_DECADES:
        return
    subs = (1.0, 2.0, 5.0) if decades >= VERY_NARROW_DECADES else tuple(range(1, 10))
    axis.set_major_locator(LogLocator(base=10.0, subs=subs))
    axis.set_major_formatter(FuncFormatter(_plain))
    axis.set_minor_formatter(NullFormatter())


SPREAD_ROUNDS = 10
"""Rounds of :func:`spread_markers`: a spread group that lands on other markers joins them."""


def _groups(points: np.ndarray, distance: float) -> list[list[int]]:
    """Indices of ``points`` (display coordinates) joined when closer than ``distance``,
    directly or through a chain of such points (single linkage)."""
    parent = list(range(len(points)))

    def root(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for i in range(len(points)):
        for j in range(i):
            if np.hypot(*(points[i] - points[j])) < distance:
                parent[root(i)] = root(j)
    groups: dict[int, list[int]] = {}
    for i in range(len(points)):
        groups.setdefault(root(i), []).append(i)
    return list(groups.values())


def spread_markers(ax: Axes, points: np.ndarray, diameter_pt: float) -> np.ndarray:
    """Data coordinates at which markers of ``diameter_pt`` points drawn at ``points`` (data
    coordinates, shape (k, 2)) hide none of one another.

    Markers closer than a diameter form a group; a group of ``m > 1`` goes on a circle about
    its centre of radius ``max(1.3 d, 1.3 m d / 2 pi)`` (``d`` the diameter), evenly spaced in
    the order of the directions of their own points from the centre, the circle kept inside
    the axes. A group that lands on other markers is spread again with them, for up to
    :data:`SPREAD_ROUNDS` rounds. A lone marker stays where it is. Call it once the figure's
    layout is final (``fig.draw_without_rendering()``): it works in display coordinates.
    """
    points = np.asarray(points, dtype=float)
    if len(points) < 2:
        return points.copy()
    to_display = ax.transData
    shown = to_display.transform(points)
    d = diameter_pt * ax.figure.dpi / 72.0
    box = ax.get_window_extent()
    for _ in range(SPREAD_ROUNDS):
        groups = [g for g in _groups(shown, d) if len(g) > 1]
        if not groups:
            break
        for group in groups:
            shown[group] = _on_circle(shown[group], d, box)
    return to_display.inverted().transform(shown)


def _on_circle(members: np.ndarray, d: float, box) -> np.ndarray:
    """``members`` (display coordinates) evenly spaced on a circle about their centre, in the
    order of their directions from it, the circle kept inside ``box``."""
    centre = members.mean(axis=0)
    radius = max(1.3 * d, 1.3 * len(members) * d / (2.0 * math.pi))
    margin = radius + d
    centre = np.clip(centre, [box.x0 + margin, box.y0 + margin],
                     [max(box.x1 - margin, box.x0 + margin),
                      max(box.y1 - margin, box.y0 + margin)])
    directions = np.arctan2(*(members - members.mean(axis=0)).T[::-1])
    by_direction = np.argsort(directions, kind="stable")
    placed = np.empty_like(members)
    for k, index in enumerate(by_direction):
        angle = directions[by_direction[0]] + 2.0 * math.pi * k / len(members)
        placed[index] = centre + radius * np.array([math.cos(angle), math.sin(angle)])
    return placed
