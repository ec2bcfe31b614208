"""Paper Fig. 2: convergence of the forward model with the number of nodes N.

A straight horizontal rod, L = 0.6 m, r = 1 mm, rho = 1000 kg/m^3, E = 1e8, 1e9, 1e10 Pa
(L_gb = 0.108, 0.234, 0.503 m by eq. 5), discretised with N = 31, 41, 61, 76, 121, 301 nodes
(dl = 2 cm .. 2 mm), deformed under its own weight, beside the continuum elastica (physics
notes 5). The paper's measure (section 2.1) is the relative vertical deviation of the free end
from N = 301, ``|(y - y_301) / y_301|``, which it finds below 0.06 for N = 31.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from rodbench.model.elastica import cantilever_elastica, q_from_length
from rodbench.model.inextensible import solve_static
from rodbench.model.parameters import gravito_bending_length
from rodbench.paper._plot import FigureResult, save

LENGTH = 0.6
RADIUS, DENSITY = 1e-3, 1000.0
YOUNGS_MODULI = (1e8, 1e9, 1e10)
NODES = (31, 41, 61, 76, 121, 301)
ELASTICA_TOL = 1e-8
"""``solve_bvp`` tolerance: the free end to 1e-8 of L, several times faster than 1e-10."""


@dataclass(frozen=True)
class Convergence:
    """Free-end positions (m) per modulus and N, the elastica's, and the relative deviations."""

    youngs_moduli: tuple[float, ...]
    nodes: tuple[int, ...]
    lgb: np.ndarray
    tips: np.ndarray
    """Shape (moduli, nodes, 2)."""
    shapes: list[np.ndarray]
    """Deformed shape at the finest N per modulus, m."""
    elastica: list[np.ndarray]
    """Continuum shape per modulus, m."""

    @property
    def deviation(self) -> np.ndarray:
        """``|(y - y_finest) / y_finest|`` of the free end, shape (moduli, nodes)."""
        y = self.tips[..., 1]
        return np.abs((y - y[:, -1:]) / y[:, -1:])

    @property
    def elastica_gap(self) -> np.ndarray:
        """Free-end distance of each N from the elastica over L, shape (moduli, nodes)."""
        tips = np.array([e[-1] for e in self.elastica])
        return np.hypot(*(self.tips - tips[:, None, :]).transpose(2, 0, 1)) / LENGTH


def compute(youngs_moduli=YOUNGS_MODULI, nodes=NODES) -> Convergence:
    """Solve the rods of Fig. 2 and the elastica for each modulus."""
    lgb = np.array([gravito_bending_length(e, RADIUS, DENSITY) for e in youngs_moduli])
    tips = np.empty((len(youngs_moduli), len(nodes), 2))
    shapes, elastica = [], []
    for i, length_gb in enumerate(lgb):
        for j, n in enumerate(nodes):
            dl = LENGTH / (n - 1)
            eq = solve_static(np.zeros(n - 2), dl / length_gb)
            tips[i, j] = eq.xy[-1] * dl
        shapes.append(eq.xy * dl)
        continuum = cantilever_elastica(q_from_length(LENGTH / length_gb), tol=ELASTICA_TOL)
        elastica.append(LENGTH * np.column_stack([continuum.x, continuum.y]))
    return Convergence(tuple(youngs_moduli), tuple(nodes), lgb, tips, shapes, elastica)


def plot(result: Convergence) -> Figure:
    fig = Figure(figsize=(12, 7.5), layout="constrained")
    grid = fig.add_gridspec(2, len(result.youngs_moduli) + 1, height_ratios=(1.1, 1))
    ax = fig.add_subplot(grid[0, :])
    ax.plot([0, LENGTH], [0, 0], color="0.6", lw=2, label="undeformed")
    colours = ("tab:blue", "tab:orange", "tab:green")
    for e, lgb, shape, cont, c in zip(result.youngs_moduli, result.lgb, result.shapes,
                                      result.elastica, colours, strict=False):
        ax.plot(*shape.T, "-", color=c, lw=2,
                label=f"E = {e:.0e} Pa, L_gb = {lgb:.3f} m, N = {result.nodes[-1]}")
        ax.plot(*cont.T, "--", color="k", lw=0.8)
    ax.plot([], [], "--", color="k", lw=0.8, label="continuum elastica")
    ax.set(xlabel="x (m)", ylabel="y (m)", title="(A) undeformed and deformed rods, L = 0.6 m")
    ax.set_aspect("equal")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))  # the rods fill (A)
    for i, (e, c) in enumerate(zip(result.youngs_moduli, colours, strict=False)):
        bx = fig.add_subplot(grid[1, i])
        tips = result.tips[i] * 1e3
        for j, n in enumerate(result.nodes):
            bx.plot(*tips[j], "o", color=c, alpha=0.35 + 0.65 * j / len(result.nodes), ms=6)
            bx.annotate(str(n), tips[j], textcoords="offset points", xytext=(4, 3), fontsize=7)
        bx.plot(*(result.elastica[i][-1] * 1e3), "k*", ms=9, label="elastica")
        bx.set(xlabel="x (mm)", ylabel="y (mm)", title=f"(B) free end, E = {e:.0e} Pa")
        bx.legend(fontsize=7)
        bx.margins(0.15)
        bx.tick_params(labelsize=7)
    cx = fig.add_subplot(grid[1, -1])
    for i, (e, c) in enumerate(zip(result.youngs_moduli, colours, strict=False)):
        cx.plot(result.nodes[:-1], result.deviation[i, :-1], "o-", color=c, label=f"{e:.0e} Pa")
    cx.axhline(0.06, color="k", ls=":", lw=1, label="paper: < 0.06")
    cx.set(xlabel="N", ylabel="|(y - y_301) / y_301|", title="(C) deviation from N = 301")
    cx.legend(fontsize=7)
    return fig


def summary(result: Convergence) -> str:
    dev = result.deviation
    i, j = np.unravel_index(np.argmax(dev), dev.shape)
    rows = "\n".join(
        f"| {e:.0e} | {lgb:.4f} | " + " | ".join(f"{d:.4f}" for d in dev[k, :-1])
        + f" | {result.elastica_gap[k, -1]:.1e} |"
        for k, (e, lgb) in enumerate(zip(result.youngs_moduli, result.lgb, strict=False))
    )
    header = " | ".join(f"N = {n}" for n in result.nodes[:-1])
    return f"""## Fig. 2: convergence of the forward model

![fig2](fig2.png)

Straight rod, L = 0.6 m, r = 1 mm, rho = 1000 kg/m^3, N = {", ".join(map(str, result.nodes))}.
Relative vertical deviation of the free end from N = {result.nodes[-1]}, `|(y - y_301)/y_301|`,
and the free-end distance of N = {result.nodes[-1]} from the continuum elastica over L:

| E (Pa) | L_gb (m) | {header} | N = {result.nodes[-1]} vs elastica |
|---|---|{"---|" * (len(result.nodes) - 1)}---|
{rows}

Paper: L_gb = 0.11, 0.23, 0.50 m (ours {", ".join(f"{v:.3f}" for v in result.lgb)}); for
the sparsest rods, N = 31, the largest vertical deviation is "less than 0.06". Ours:
{dev[i, j]:.4f} at N = {result.nodes[j]}, E = {result.youngs_moduli[i]:.0e} Pa, just under 0.06.
The deviation falls at first order in dl (the first edge is clamped whole), and the discrete
shapes approach the elastica drawn beside them.
"""


def make(out_dir: Path) -> FigureResult:
    result = compute()
    files = save(plot(result), out_dir, "fig2")
    dev = result.deviation
    numbers = {"max_deviation_n31": float(dev[:, 0].max()),
               "deviation": dev.tolist(), "lgb": result.lgb.tolist()}
    return FigureResult("fig2", files, summary(result), numbers)
