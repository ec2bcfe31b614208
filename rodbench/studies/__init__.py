"""Benchmarks of the forward models: speed (``bench forward``) and robustness (``bench stability``).

This module holds what the benchmarks share: the benchmark cantilever (paper Fig. 2, E = 1e9 Pa),
random natural shapes, timing by medians over repeats, and the Markdown/JSON report writer.
Timings use :func:`time.perf_counter` and are taken after a warm-up call that compiles.
"""

from __future__ import annotations

import math
import os
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from rodbench.jsonable import strict_json
from rodbench.model.parameters import STANDARD_GRAVITY, gravito_bending_length


@dataclass(frozen=True)
class Cantilever:
    """A clamped rod of given length with a circular cross-section (SI units).

    Unlike :class:`rodbench.Rod` (the material alone) it has a length, so that one rod can be
    cut into any number of edges: ``dl / L_gb = (L / L_gb) / (N - 1)``.
    """

    youngs_modulus: float
    length: float
    radius: float
    density: float
    gravity: float = STANDARD_GRAVITY

    @property
    def length_over_lgb(self) -> float:
        """``L / L_gb`` (paper eq. 5): the one number of the continuum statics."""
        lgb = gravito_bending_length(self.youngs_modulus, self.radius, self.density, self.gravity)
        return self.length / lgb

    @property
    def q(self) -> float:
        """Continuum load parameter ``q = (L / L_gb)^3 / 2`` (docs/physics.md, section 5)."""
        return 0.5 * self.length_over_lgb**3

    def dl_over_lgb(self, n_nodes: int) -> float:
        """``dl / L_gb`` of this rod cut into ``n_nodes - 1`` edges."""
        return self.length_over_lgb / (n_nodes - 1)

    def radius_over_dl(self, n_nodes: int) -> float:
        """``r / dl`` of this rod cut into ``n_nodes - 1`` edges (the DER model's extra number)."""
        return self.radius * (n_nodes - 1) / self.length


@dataclass(frozen=True)
class SampledRod:
    """A sampled rod of the studies: natural turning angles, dl/L_gb and clamp angle."""

    natural: np.ndarray
    dl_over_lgb: float
    theta0: float

    @property
    def n_nodes(self) -> int:
        return self.natural.size + 2

    @property
    def length_over_lgb(self) -> float:
        return self.dl_over_lgb * (self.n_nodes - 1)


CANTILEVER = Cantilever(youngs_modulus=1e9, length=0.6, radius=1e-3, density=1000.0)
"""The benchmark rod: paper Fig. 2 at E = 1e9 Pa (L / L_gb = 2.568, q = 8.47)."""

TOTAL_TURNING = 3.0
"""Total absolute natural turning, radians, of the random smooth shapes of ``bench forward``."""


def spline_turning(knots: np.ndarray, n_nodes: int, total_turning: float) -> np.ndarray:
    """Natural turning angles of a smooth curve, sampled at ``n_nodes`` nodes.

    The natural curvature (per unit rod length) is the cubic spline through ``knots`` at equally
    spaced arc lengths on [0, 1], scaled so that the turning angles add up to ``total_turning``
    in absolute value. The angle at node ``i`` is the curvature there times ``1 / (N - 1)``, so
    one set of knots gives the same physical curve at every ``N``.

    Parameters
    ----------
    knots : array_like, shape (K,)
        Curvature values at the knots, K >= 2 (any scale).
    n_nodes : int
        Number of nodes N >= 3.
    total_turning : float
        Sum of the absolute turning angles, radians.

    Returns
    -------
    ndarray, shape (N-2,)
    """
    knots = np.asarray(knots, dtype=float)
    spline = CubicSpline(np.linspace(0.0, 1.0, knots.size), knots)
    s = np.arange(1, n_nodes - 1) / (n_nodes - 1)
    kappa = spline(s)
    norm = np.abs(kappa).sum()
    if norm == 0.0:
        return np.zeros(n_nodes - 2)
    return kappa * (total_turning / norm)


def random_knots(rng: np.random.Generator, n_knots: int = 6) -> np.ndarray:
    """Random curvature knots for :func:`spline_turning`, standard normal."""
    return rng.standard_normal(n_knots)


SOFT_AMPLITUDE = 0.1
"""Amplitude, radians, of the soft rods' natural edge angles ``0.1 sin(2 pi s / L)``."""


def soft_natural(n_nodes: int) -> np.ndarray:
    """Natural turning angles of the soft rows: edge angles ``0.1 sin(2 pi s / L)``."""
    return np.diff(SOFT_AMPLITUDE * np.sin(2.0 * np.pi * np.linspace(0.0, 1.0, n_nodes - 1)))


def alternate_times(first: Callable[[], object], second: Callable[[], object], repeats: int,
               min_time: float) -> tuple[list[float], list[float]]:
    """Per-call CPU times of ``first`` and ``second`` in each of ``repeats`` repeats.

    The two are called in turn within each repeat, and timed by the calling thread's CPU
    clock (:func:`time.thread_time`): on a machine shared with other jobs, the time a call
    waits for a core does not count against it.
    """
    first()
    second()
    start = time.thread_time()
    first()
    second()
    calls = max(1, int(min_time / max(time.thread_time() - start, 1e-6)))
    times_a, times_b = [], []
    for _ in range(repeats):
        total_a = total_b = 0.0
        for _ in range(calls):
            t0 = time.thread_time()
            first()
            t1 = time.thread_time()
            second()
            total_a += t1 - t0
            total_b += time.thread_time() - t1
        times_a.append(total_a / calls)
        times_b.append(total_b / calls)
    return times_a, times_b


def per_call_time(
    fn: Callable[[], object], repeats: int, min_repeat_time: float = 0.05
) -> tuple[float, list[float]]:
    """Median wall time of one call of ``fn``, in seconds.

    ``fn`` is called once to warm up (compile), then timed in ``repeats`` repeats of ``calls``
    calls each, ``calls`` chosen so that a repeat lasts about ``min_repeat_time``.

    Returns
    -------
    median : float
        Median over the repeats of the time per call.
    per_repeat : list of float
        Time per call in each repeat.
    """
    fn()
    start = time.perf_counter()
    fn()
    once = max(time.perf_counter() - start, 1e-9)
    calls = max(1, math.ceil(min_repeat_time / once))
    per_repeat = []
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        per_repeat.append((time.perf_counter() - start) / calls)
    return statistics.median(per_repeat), per_repeat


def markdown_table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A Markdown table (also readable as plain text), with cells formatted by ``str``."""
    cells = [[str(h) for h in headers]] + [[str(c) for c in row] for row in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    lines = ["| " + " | ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) + " |"
             for r in cells]
    lines.insert(1, "|" + "|".join("-" * (w + 1) + ":" for w in widths) + "|")
    return "\n".join(lines)


def fmt_time(seconds: float | None) -> str:
    """A duration with a unit that keeps 3-4 significant digits (ns to s)."""
    if seconds is None or not math.isfinite(seconds):
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.4g} {unit}"
    return f"{seconds / 1e-9:.4g} ns"


def write_study(out: str | os.PathLike[str], name: str, data: dict, markdown: str) -> list[Path]:
    """Write ``name.json`` (``data``, non-finite floats as null) and ``name.md``.

    Returns the two paths.
    """
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"{name}.json", folder / f"{name}.md"]
    paths[0].write_text(strict_json(data, indent=2) + "\n")
    paths[1].write_text(markdown.rstrip() + "\n")
    return paths
