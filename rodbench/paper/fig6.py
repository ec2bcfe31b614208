"""Paper Fig. 6: natural vs deformed angle of the 3-node rod, and where no natural angle exists.

The 3-node rod (first edge clamped horizontally, half an edge's mass at the free node) has one
turning angle. For each deformed angle theta the closed form (docs/physics.md, section 4) gives
the one natural angle theta0 that holds it; it holds it stably where

    d2E/dtheta2 = sec^4(theta/2) - gamma W (cos(theta) tan(theta/2) + sin(theta)) > 0,

``gamma = (dl/L_gb)^3 / 2``, ``W = 1/2`` (docs/physics.md, section 4.1), which is the corrected
``K1 = (dl/L_gb)^3 / 8`` of eq. (16) (the paper prints ``8 (dl/L_gb)^3``). Deformed angles
with d2E < 0 have no natural angle: the rod is too soft to hold them. The map is drawn at
dl/L_gb = 1 and 2, the values of the paper's text (its caption says 0.1 and 10).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from rodbench.inverse.closed_form import natural_from_turning
from rodbench.model.parameters import gravity_weight
from rodbench.paper._plot import FigureResult, save

RATIOS = (1.0, 2.0)
FREE_END_WEIGHT = 0.5
PAPER_K1_FACTOR = 64.0
"""The printed ``K1 = 8 (dl/L_gb)^3`` over the corrected ``(dl/L_gb)^3 / 8``."""


def second_derivative(theta: np.ndarray, gamma: float) -> np.ndarray:
    """``d2E/dtheta2`` of the 3-node rod at an equilibrium (docs/physics.md, section 4.1)."""
    return (1.0 / np.cos(0.5 * theta) ** 4
            - gamma * FREE_END_WEIGHT * (np.cos(theta) * np.tan(0.5 * theta) + np.sin(theta)))


def unstable_band(theta: np.ndarray, gamma: float) -> tuple[float, float] | None:
    """Smallest and largest deformed angle of the grid with ``d2E < 0``, or None."""
    bad = theta[second_derivative(theta, gamma) < 0]
    return (float(bad.min()), float(bad.max())) if bad.size else None


@dataclass(frozen=True)
class AngleMap:
    """Natural angle and stability for a grid of deformed angles at one dl/L_gb."""

    dl_over_lgb: float
    deformed: np.ndarray
    natural: np.ndarray
    stable: np.ndarray
    """The LDL^T certificate of :func:`rodbench.inverse.closed_form.natural_from_turning`."""
    curvature_test: np.ndarray
    """``d2E/dtheta2 > 0`` from the formula above (agrees with ``stable``)."""

    @property
    def band(self) -> tuple[float, float] | None:
        """Deformed angles with no natural angle (unstable), as (smallest, largest)."""
        return unstable_band(self.deformed, gravity_weight(self.dl_over_lgb))

    @property
    def straight_deflection(self) -> float:
        """Deformed angle of the rod whose natural angle is 0, on its stable branch."""
        stable = np.flatnonzero(self.stable)
        i = stable[np.argmin(np.abs(self.natural[stable]))]
        return float(self.deformed[i])

    @property
    def fold_naturals(self) -> tuple[float, float] | None:
        """Natural angles at the band's ends: between them a rod has two stable shapes."""
        unstable = np.flatnonzero(~self.stable)
        if not unstable.size:
            return None
        ends = self.natural[[unstable[0], unstable[-1]]]
        return float(ends.min()), float(ends.max())


def compute(ratios=RATIOS, n_points: int = 4001) -> list[AngleMap]:
    deformed = np.linspace(-0.98 * np.pi, 0.98 * np.pi, n_points)
    maps = []
    for ratio in ratios:
        results = [natural_from_turning(np.array([t]), ratio) for t in deformed]
        maps.append(AngleMap(
            ratio, deformed,
            np.array([r.natural[0] for r in results]),
            np.array([r.stable for r in results]),
            second_derivative(deformed, gravity_weight(ratio)) > 0,
        ))
    return maps


def plot(maps: list[AngleMap]) -> Figure:
    fig = Figure(figsize=(11, 5), layout="constrained")
    a, b = fig.subplots(1, 2, gridspec_kw={"width_ratios": (1, 2)})
    theta0, theta = 0.0, 0.6
    a.plot([0, 1, 1 + np.cos(theta0 + 1.0)], [0, 0, np.sin(theta0 + 1.0)], "--o", color="0.6",
           label="undeformed, natural angle theta0")
    a.plot([0, 1, 1 + np.cos(theta)], [0, 0, np.sin(theta)], "-o", color="tab:blue",
           label="deformed, angle theta")
    a.plot([0, 1], [0, 0], "k-", lw=4, label="clamped edge e0")
    a.annotate("m g", (1 + np.cos(theta), np.sin(theta)), xytext=(1 + np.cos(theta), 0.2),
               arrowprops={"arrowstyle": "<-"}, ha="center")
    a.set_aspect("equal")
    a.set(title="(A) 3-node rod", xlim=(-0.2, 2.3), ylim=(-0.6, 1.3))
    a.legend(fontsize=7, loc="lower right")
    colours = ("tab:blue", "tab:red")
    for m, c in zip(maps, colours, strict=False):
        stable = np.where(m.stable, m.deformed, np.nan)
        unstable = np.where(~m.stable, m.deformed, np.nan)
        b.plot(m.natural, stable, "-", color=c, lw=2, label=f"dl/L_gb = {m.dl_over_lgb:g}")
        if m.band is not None:
            b.plot(m.natural, unstable, ":", color=c, lw=2,
                   label=f"dl/L_gb = {m.dl_over_lgb:g}, unstable: no natural angle")
            b.axhspan(*m.band, color=c, alpha=0.12,
                      label=f"deformed angles no rod holds at dl/L_gb = {m.dl_over_lgb:g}")
    b.plot([-np.pi, np.pi], [-np.pi, np.pi], color="0.7", lw=0.8, label="theta = theta0")
    b.set(xlabel="natural (undeformed) angle theta0 (rad)", ylabel="deformed angle theta (rad)",
          title="(B) natural vs deformed angle of edge e1", xlim=(-np.pi, np.pi),
          ylim=(-np.pi, np.pi))
    b.grid(alpha=0.3)
    b.legend(fontsize=8, loc="upper left")
    return fig


def summary(maps: list[AngleMap]) -> str:
    lines = []
    for m in maps:
        agree = float(np.mean(m.stable == m.curvature_test))
        if m.band is None:
            lines.append(f"- dl/L_gb = {m.dl_over_lgb:g}: every deformed angle has a stable "
                         f"natural angle; a straight natural rod bends to "
                         f"{m.straight_deflection:.3f} rad (certificate and d2E agree at "
                         f"{agree:.2%} of points).")
        else:
            (lo, hi), (n_lo, n_hi) = m.band, m.fold_naturals
            lines.append(
                f"- dl/L_gb = {m.dl_over_lgb:g}: no natural angle for deformed angles "
                f"{lo:.3f} to {hi:.3f} rad ({np.degrees(lo):.0f} to {np.degrees(hi):.0f} "
                f"degrees); natural angles from {n_lo:.3f} to {n_hi:.3f} rad have two stable "
                f"deformed shapes (certificate and d2E agree at {agree:.2%} of points).")
    deformed = maps[0].deformed
    printed = unstable_band(deformed, PAPER_K1_FACTOR * gravity_weight(maps[0].dl_over_lgb))
    printed_text = ("no unstable band" if printed is None
                    else f"an unstable band from {printed[0]:.3f} to {printed[1]:.3f} rad")
    return f"""## Fig. 6: existence of an inverse solution, 3-node rod

![fig6](fig6.png)

Natural angle from the closed form for each deformed angle, stability from the LDL^T
certificate and from the second derivative of docs/physics.md, section 4.1, with the corrected
K1 = (dl/L_gb)^3 / 8 of eq. 16:

{chr(10).join(lines)}

Paper: at dl/L_gb = 1 "the rod is stiff enough to withstand gravity and theta ~ theta0"; at 2
"when the deformed angle is approximately between 0 and pi/2, there is no corresponding
undeformed angle". Ours agrees: at 1 there is no gap and the map stays near the diagonal (a
straight natural rod droops by {abs(np.degrees(maps[0].straight_deflection)):.0f} degrees), at 2
the gap lies inside (0, pi/2). With the K1 printed in the paper (64 times larger),
dl/L_gb = 1 would already have {printed_text}, contradicting
the paper's own description; the corrected K1 is consistent with it. The caption's values
(0.1 and 10) disagree with the text (1 and 2); we follow the text.
"""


def make(out_dir: Path) -> FigureResult:
    maps = compute()
    files = save(plot(maps), out_dir, "fig6")
    numbers = {f"band_{m.dl_over_lgb:g}": m.band for m in maps}
    return FigureResult("fig6", files, summary(maps), numbers)
