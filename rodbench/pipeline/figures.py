"""The figure of a design: target, deformed design and natural shape, and their turning angles.

In the manner of paper Figs. 7 and 8, for one design (``rodbench design --plot`` and
:meth:`rodbench.DesignResult.plot`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

TICKS = 6
"""Most ticks on an axis of the figure."""


class DrawnDesign(Protocol):
    """What the figure draws of a design (a :class:`rodbench.DesignResult` has it all): the
    node count, the three shapes (N, 2) and their turning angles (N-2,), whether the design
    reaches the target and its largest node distance over ``L``, and with a material the made
    rod's numbers (``physical``: the shapes are then in metres), read-only."""

    @property
    def n_nodes(self) -> int: ...

    @property
    def target(self) -> np.ndarray: ...

    @property
    def deformed(self) -> np.ndarray: ...

    @property
    def natural_xy(self) -> np.ndarray: ...

    @property
    def target_turning(self) -> np.ndarray: ...

    @property
    def deformed_turning(self) -> np.ndarray: ...

    @property
    def natural_turning(self) -> np.ndarray: ...

    @property
    def reached(self) -> bool: ...

    @property
    def max_deviation(self) -> float: ...

    @property
    def physical(self) -> dict[str, Any]: ...


def _shapes_title(result: DrawnDesign) -> str:
    """The shapes panel's title: it says when the design misses the target, and by how much."""
    if result.reached:
        return "shapes"
    return f"shapes: the design misses the target by {result.max_deviation:.3g} L"


def _few_short_ticks(ax: Axes, integer: bool = False) -> None:
    """At most :data:`TICKS` ticks an axis (whole numbers along ``x`` where ``integer``),
    their labels short (a power of ten shared on the axis beyond 1e-3 to 1e4, rather than
    written on every label), so that no two overlap."""
    from matplotlib.ticker import MaxNLocator, ScalarFormatter

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=TICKS, steps=[1, 2, 2.5, 5, 10],
                                           integer=integer and axis is ax.xaxis))
        formatter = ScalarFormatter(useOffset=True)
        formatter.set_powerlimits((-3, 4))
        axis.set_major_formatter(formatter)


def _draw_shapes(ax: Axes, result: DrawnDesign) -> None:
    ax.plot(*result.target.T, "o", ms=3, color="black", label="target")
    ax.plot(*result.deformed.T, "-", color="tab:red", label="design, deformed")
    ax.plot(*result.natural_xy.T, "--", color="tab:blue", label="design, natural")
    ax.set_aspect("equal", adjustable="datalim")
    units = "m" if result.physical else "the target's units"
    ax.set(xlabel=f"x, {units}", ylabel=f"y, {units}", title=_shapes_title(result))
    _few_short_ticks(ax)
    ax.legend()


def _draw_angles(ax: Axes, result: DrawnDesign) -> None:
    nodes = np.arange(1, result.n_nodes - 1)
    ax.plot(nodes, result.target_turning, "o", ms=3, color="black", label="target")
    ax.plot(nodes, result.deformed_turning, "-", color="tab:red", label="design, deformed")
    ax.plot(nodes, result.natural_turning, "--", color="tab:blue", label="design, natural")
    ax.set(xlabel="node (0 at the clamp)", ylabel="turning angle, rad", title="turning angles")
    _few_short_ticks(ax, integer=True)
    ax.legend()


def design_figure(result: DrawnDesign, ax: Axes | Sequence[Axes] | None = None) -> Figure:
    """Draw a design; returns the figure drawn on.

    Parameters
    ----------
    result : DesignResult
        The design, or anything with its shapes and turning angles (:class:`DrawnDesign`).
    ax : Axes or pair of Axes, optional
        One Axes gets the shapes, a pair the shapes and the turning angles; without one, a new
        two-panel figure (not registered with pyplot).
    """
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(10, 4.5), layout="constrained")
        shapes, angles = fig.subplots(1, 2)
    elif isinstance(ax, Sequence):
        shapes, angles = ax
    else:
        shapes, angles = ax, None
    _draw_shapes(shapes, result)
    if angles is not None:
        _draw_angles(angles, result)
    return shapes.figure
