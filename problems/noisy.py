"""``noisy``: measured targets, with position noise or as polylines that must be resampled.

A measured shape is a polyline, not an equally spaced rod. Each instance measures a clean target (a
random smooth rod, N = 60, dl/L_gb = 0.1, or the paper's tendril at dl/L_gb = 0.0418, N = 101) and
turns the measurement into an equally spaced target with
:func:`rodbench.model.geometry.resample_polyline`, the clamp (nodes 0 and 1) being known exactly.
The true natural shape and the clean target are kept, so a design is scored against them and not
only against the noisy points (``Score.natural_error``, ``Score.clean_error``).

- ``<shape>-1e-4``, ``<shape>-1e-3``, ``<shape>-3e-3``: Gaussian noise of standard deviation
  1e-4, 1e-3 and 3e-3 of the rod length L = N - 1 on each coordinate of nodes 2..N-1 (the range
  of Tong et al., IJNME 2025, docs/physics.md, section 4.2).
- ``<shape>-all-1e-4``, ``<shape>-all-1e-3``, ``<shape>-all-3e-3``: the same noise on every
  point, the clamp included, as a real measurement has it. The target is the noisy points
  resampled to equal spacing with node 0 (the first noisy point) at the origin; its clamp is
  not known (``Problem.clamp_known`` false), so a solver may answer the clamp it fits.
- ``smooth-dense``: 4 points per edge on a cubic spline through the clean nodes, between them.
- ``smooth-sparse``: every second clean node (resampling cuts the corners).
- ``smooth-irregular``: 2N points at random arc lengths on that spline.

The resampled target's edges all have one length, which noise makes slightly more than dl (a
noisy polyline is longer than the rod: about 1 + (sigma / dl)^2 per edge); it is kept in
``tags["spacing"]`` rather than scaled away, which would shrink the whole shape. The measured
polyline is in ``tags["polyline"]``, in the target's frame, the noise in ``tags["noise"]``
(fraction of L).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicSpline

from rodbench.benchmark.family import ProblemFamily, register_family
from rodbench.benchmark.problem import Problem
from rodbench.model.geometry import edge_lengths, resample_polyline
from rodbench.paper.rods import eq21_youngs_moduli
from rodbench.problems._common import (
    certified_problem,
    clamp_resample,
    forward_target,
    random_natural,
    rng_for,
    special_problem,
)

FAMILY = "noisy"
NOISE_LEVELS = ("1e-4", "1e-3", "3e-3")
SMOOTH_NODES, SMOOTH_DL_OVER_LGB = 60, 0.1
TENDRIL = "E5"
"""The tendril-sweep instance measured by ``tendril-*`` (dl/L_gb = 0.0418)."""
TENDRIL_YOUNGS_MODULUS = float(eq21_youngs_moduli()[int(TENDRIL[1:]) - 1])
"""Young's modulus of that instance, eq. 21's fifth value, Pa."""


def _smooth(seed: int) -> tuple[np.ndarray, np.ndarray, float, dict]:
    natural = random_natural(rng_for(FAMILY, "smooth", seed), SMOOTH_NODES)
    return natural, forward_target(natural, SMOOTH_DL_OVER_LGB), SMOOTH_DL_OVER_LGB, {}


def _tendril(seed: int) -> tuple[np.ndarray, np.ndarray, float, dict]:
    problem = special_problem("tendril-sweep", TENDRIL, seed, "tendril", TENDRIL_YOUNGS_MODULUS,
                              "Fig. 9, eq. 21")
    return problem.natural, problem.target, problem.dl_over_lgb, problem.physical


def _noise(level: str, first: int = 2) -> Callable[[np.ndarray, np.random.Generator], np.ndarray]:
    """Gaussian noise of ``level`` L on each coordinate of nodes ``first..N-1``."""
    def measure(clean: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        points = clean.copy()
        sigma = float(level) * (len(clean) - 1)
        points[first:] += rng.normal(0.0, sigma, (len(clean) - first, 2))
        return points

    return measure


def _spline(clean: np.ndarray) -> CubicSpline:
    return CubicSpline(np.arange(len(clean)), clean)


def _dense(clean: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    s = 1.0 + (np.arange(4 * (len(clean) - 2)) + 0.5) / 4.0
    return np.vstack([clean[:2], _spline(clean)(s), clean[-1:]])


def _sparse(clean: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    keep = np.unique(np.r_[0, np.arange(1, len(clean), 2), len(clean) - 1])
    return clean[keep]


def _irregular(clean: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    inner = np.sort(rng.uniform(1.0, len(clean) - 1.0, 2 * len(clean)))
    s = np.r_[1.0, inner, len(clean) - 1.0]
    return np.vstack([clean[:1], _spline(clean)(s)])


SHAPES = {"smooth": _smooth, "tendril": _tendril}
MEASUREMENTS: dict[str, tuple[str, Callable, float, str]] = {
    **{f"{shape}-{level}": (shape, _noise(level), float(level), f"Gaussian noise of {level} L")
       for shape in SHAPES for level in NOISE_LEVELS},
    **{f"{shape}-all-{level}": (shape, _noise(level, 0), float(level),
                                f"Gaussian noise of {level} L on every point, the clamp included")
       for shape in SHAPES for level in NOISE_LEVELS},
    "smooth-dense": ("smooth", _dense, 0.0, "dense polyline, 4 points per edge"),
    "smooth-sparse": ("smooth", _sparse, 0.0, "sparse polyline, every second node"),
    "smooth-irregular": ("smooth", _irregular, 0.0, "polyline at random arc lengths"),
}
"""Instance -> (clean shape, measurement, noise as a fraction of L, description)."""


@register_family
class Noisy(ProblemFamily):
    """``noisy``: measured targets, with position noise or as polylines that must be resampled."""

    name = FAMILY
    description = 'measured targets, with position noise or as polylines that must be resampled.'

    def instances(self) -> list[str]:
        return list(MEASUREMENTS)

    def build(self, instance: str, seed: int) -> Problem:
        """The measured instance ``instance`` of the clean shape drawn with ``seed``."""
        shape, measure, level, description = MEASUREMENTS[instance]
        natural, clean, dl_over_lgb, params = SHAPES[shape](seed)
        polyline = measure(clean, rng_for(FAMILY, instance, seed))
        clamp_known = "-all-" not in instance
        if clamp_known:
            target = clamp_resample(polyline, len(clean))
            polyline = polyline + (target[1] - polyline[1])  # clamp_resample keeps point 1
        else:
            target = resample_polyline(polyline, len(clean)) - polyline[0]
            clean, polyline = clean - polyline[0], polyline - polyline[0]
        return certified_problem(
            FAMILY, instance, seed, target, dl_over_lgb,
            natural=natural, clean_target=clean, physical=params,
            description=f"{shape} rod measured as a {description}",
            tags={"noise": level, "polyline": polyline,
                  "spacing": float(edge_lengths(target).mean())},
            clamp_known=clamp_known,
        )
