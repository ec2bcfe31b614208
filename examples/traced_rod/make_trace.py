"""Make ``traced.csv``: a dense, irregular, slightly noisy polyline along a sagging rod, in mm.

It stands in for a rod traced from a photo: a rod 0.4 m long (r = 1 mm, rho = 1000 kg/m^3,
E = 2e8 Pa) whose natural shape curls upward sags under gravity; 400 points are picked at
random arc positions along its deformed shape and each is off by 0.1 mm of tracing error
(Gaussian, each coordinate), except the first, the clamp, traced at the fixture.
``python make_trace.py`` rewrites the file exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import rodbench

LENGTH = 0.4
N_NODES = 81
ROD = rodbench.Rod(youngs_modulus=2e8, radius=1e-3, density=1000.0)
N_POINTS = 400
TRACE_ERROR = 1e-4
"""Standard deviation of the tracing error on each coordinate, m."""


def natural_turning(n_nodes: int = N_NODES) -> np.ndarray:
    """The rod's natural turning angles: an upward curl, tighter toward the free end."""
    s = np.linspace(0.0, 1.0, n_nodes)[1:-1]
    return (2.0 * np.pi / 3.0) * (0.4 + 1.2 * s**2) / (n_nodes - 1)


def traced_points(seed: int = 0) -> np.ndarray:
    """Points along the deformed rod at random arc positions, with tracing error, in m."""
    natural = rodbench.turning_to_xy(natural_turning(), dl=LENGTH / (N_NODES - 1))
    deformed = rodbench.forward(natural, rod=ROD).xy
    arc = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(deformed, axis=0).T))))
    rng = np.random.default_rng(seed)
    s = np.concatenate(([0.0], np.sort(rng.uniform(0.0, arc[-1], N_POINTS - 2)), [arc[-1]]))
    points = np.column_stack([np.interp(s, arc, deformed[:, 0]), np.interp(s, arc, deformed[:, 1])])
    points[1:] += rng.normal(0.0, TRACE_ERROR, (N_POINTS - 1, 2))
    return points


if __name__ == "__main__":
    path = Path(__file__).with_name("traced.csv")
    np.savetxt(path, 1000.0 * traced_points(), fmt="%.4f", delimiter=",", header="x,y",
               comments="")
    print(f"wrote {path}")
