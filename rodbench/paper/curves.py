"""The four special target curves of the paper (section 4.2, eqs. 17-20, Table 1), each on its rod.

The ``paper-special`` family poses them; ``tendril-sweep`` puts the tendril on all seven rods of
eq. 21, ``hard`` the branch cases on the default rod, and paper Fig. 8 draws their designs.

Each curve is given in metres with the parameters of the paper's Table 1, inscribed with
``N - 1`` equal chords (:func:`rodbench.model.geometry.resample_polyline` on a polyline of 8
arc-length samples per edge) from the clamp at the origin to the curve's end, and scaled so
that the chord is the edge length ``dl`` = 1 cm exactly; the scale (chord / 1 cm, within 1 %
of 1) is what :func:`curve_target` returns beside the nodes (a problem keeps it in
``tags["scale"]``).

The material: the paper's Fig. 8 does not state its dl/L_gb values in the text. For each curve
we take the softest of the paper's rods (E = 1.78e7 Pa, dl/L_gb = 0.1639, and the seven E of
eq. 21) at which the curve is *reachable*: its closed-form natural shape, forward-solved,
returns the curve (a problem's ``tags["reachable"]``). Softer rods either cannot hold the curve
at all (certificate fails) or hold it as a stable equilibrium that loading the natural rod does
not reach; ``hard`` keeps two of those.

The paper leaves the parameter ranges open; our choices and why:

I. Conical sine wave (eq. 17), ``x = A e^(t/w) sin(w t)``, ``y = -lambda t``, ``t`` in
   ``[0, T]`` with ``T = 5.607`` chosen for an arc length of 0.71 m: N = 72 nodes. The paper
   says the curve is "71 L_gb" long. At its dl/L_gb = 0.1639 (E = 1.78e7 Pa) that is 4.33 m
   (434 nodes, amplitude 0.7 m at the free end, nothing like the other curves' 0.3-1 m), and
   the closed-form natural shape of that curve fails the stability certificate (smallest pivot
   -1.1): no rod holds it, while the paper reports a good design. We read it as 71 dl
   (0.71 m). At 0.1639 that curve is a stable equilibrium that the static solver's loading path
   misses (the DER relaxation does reach it); E = 5e7 Pa (dl/L_gb = 0.1162) reaches it.
II. Two joined semicircles (eq. 18), radius R1 = 0.1 m, centres (0, -R1) and (0, -3 R1): the
   first turns clockwise from the origin (heading +x), the second counterclockwise, so the
   turning angles jump from negative to positive as in Fig. 8B1. The paper's ranges
   ``s in [0, 0.32]`` and ``(0.32, 0.64]`` round the half circumference pi R1 = 0.314 m up; we
   use exact semicircles, 2 pi R1 = 0.628 m, N = 64 (scale 0.997). Reachable from
   E = 2.32e8 Pa (dl/L_gb = 0.0696); softer rods hold it but load into another shape.
III. Parabola (eq. 19), ``y = 16 x^2 - 3 x`` from the origin, x in ``[0, 0.1472]`` (arc
   length 0.25 m, N = 26): down through the vertex and up again to slope 1.7. The symmetric
   range back to the clamp height, x in ``[0, 3/16]`` (0.353 m), fails the certificate at the
   paper's dl/L_gb = 0.1639 (pivot -0.25): a rod of the paper's material cannot hold the
   rising end. 0.25 m passes with a margin (the certificate fails from about 0.29 m) and is
   reachable at 0.1639.
IV. Tendril (eq. 20): an arc of 0.35 m about (-c1, -c2) followed by an Archimedean spiral of
   0.65 m, 1 m in all, N = 101 (the lengths of eq. 20: s in [0, 0.35] and (0.35, 1]). The arc
   runs counterclockwise from the origin (clamp pointing up); its radius is |(c1, c2)| =
   0.2495 m so that it passes through the origin (R2 = 0.25 m misses it by 0.5 mm). Eq. 20 as
   printed (``r = h1 + h2 theta`` growing with the counterclockwise angle) does not meet the
   arc's end (7 mm gap, 12 degree kink) and coils outward. We take the tendril's inward coil:
   ``r = h1 + h2 u`` with ``u`` falling from 11.91 (set by the 0.65 m length) to 0 at the free
   end, where the radius is h1 = 6 mm, turning counterclockwise, its centre placed so that
   position and tangent continue the arc: (-0.2415, 0.1325) m, within 1 cm of Table 1's
   (k1, k2) = (-0.249, 0.126). Reachable from E = 1.08e9 Pa (eq. 21's fifth value,
   dl/L_gb = 0.0418), the softest rod for which the paper reports good agreement in Fig. 9;
   ``tendril-sweep`` has all seven.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.integrate import cumulative_trapezoid, quad
from scipy.optimize import brentq

from rodbench.model.geometry import edge_lengths, resample_polyline
from rodbench.paper.rods import PAPER_DL, PAPER_YOUNGS_MODULUS, eq21_youngs_moduli

SAMPLES_PER_EDGE = 8
"""Arc-length samples per edge of the polyline that is resampled to the rod's nodes."""
DENSE = 20001
"""Points of the dense parametric sampling each curve is first built from."""

A, W, LAMBDA = 0.015, 3.0, 0.08  # eq. 17
R1 = 0.1  # eq. 18
PARABOLA_A, PARABOLA_B = 16.0, -3.0  # eq. 19
C1, C2, R2, H1, H2, K1, K2 = 0.249, 0.016, 0.25, 0.006, 0.008, -0.249, 0.126  # eq. 20
TENDRIL_ARC, TENDRIL_SPIRAL = 0.35, 0.65
EQ21 = eq21_youngs_moduli()


@dataclass(frozen=True)
class Curve:
    """A special curve: its length in m, number of edges, material and dense points."""

    title: str
    length: float
    n_edges: int
    youngs_modulus: float
    dense: Callable[[], np.ndarray]


def _conical_sine() -> np.ndarray:
    """Eq. 17 for ``t`` in ``[0, T]`` with an arc length of 0.71 m."""

    def speed(t: float) -> float:
        dx = A * math.exp(t / W) * (math.sin(W * t) / W + W * math.cos(W * t))
        return math.hypot(dx, LAMBDA)

    t_end = brentq(lambda t: quad(speed, 0.0, t, limit=200)[0] - 0.71, 5.0, 6.0, xtol=1e-13)
    t = np.linspace(0.0, t_end, DENSE)
    return np.column_stack([A * np.exp(t / W) * np.sin(W * t), -LAMBDA * t])


def _semicircles() -> np.ndarray:
    """Eq. 18: clockwise about (0, -R1), then counterclockwise about (0, -3 R1)."""
    a = np.linspace(0.0, math.pi, DENSE // 2 + 1)
    first = np.column_stack([R1 * np.sin(a), -R1 + R1 * np.cos(a)])
    second = np.column_stack([-R1 * np.sin(a), -3.0 * R1 + R1 * np.cos(a)])
    return np.vstack([first, second[1:]])


def _parabola_end() -> float:
    """x at which eq. 19 from the origin is 0.25 m long."""

    def length(x: float) -> float:
        return quad(lambda u: math.hypot(1.0, 2.0 * PARABOLA_A * u + PARABOLA_B), 0.0, x)[0]

    return brentq(lambda x: length(x) - 0.25, 0.1, 3.0 / 16.0, xtol=1e-14)


def _parabola() -> np.ndarray:
    x = np.linspace(0.0, _parabola_end(), DENSE)
    return np.column_stack([x, PARABOLA_A * x**2 + PARABOLA_B * x])


def tendril_spiral_start() -> tuple[float, float, np.ndarray]:
    """Spiral parameter ``u`` and polar angle at the arc-spiral junction, and the centre (m).

    The spiral ``centre + (h1 + h2 u) (cos phi, sin phi)``, ``phi = phi_join + u_join - u``,
    heads at ``phi + pi/2 + atan(h2 / r)``; the junction angle makes that the arc's heading.
    """
    u = np.linspace(0.0, 20.0, 200001)
    length = cumulative_trapezoid(np.hypot(H1 + H2 * u, H2), u, initial=0.0)
    u_join = float(np.interp(TENDRIL_SPIRAL, length, u))
    radius = math.hypot(C1, C2)
    phi_end = math.atan2(C2, C1) + TENDRIL_ARC / radius
    join = np.array([-C1 + radius * math.cos(phi_end), -C2 + radius * math.sin(phi_end)])
    r_join = H1 + H2 * u_join
    phi_join = phi_end - math.atan2(H2, r_join)
    centre = join - r_join * np.array([math.cos(phi_join), math.sin(phi_join)])
    return u_join, phi_join, centre


def _tendril() -> np.ndarray:
    """Eq. 20: counterclockwise arc from the origin, then the inward coil."""
    radius = math.hypot(C1, C2)
    phi = math.atan2(C2, C1) + np.linspace(0.0, TENDRIL_ARC / radius, DENSE // 3)
    arc = np.column_stack([-C1 + radius * np.cos(phi), -C2 + radius * np.sin(phi)])
    u_join, phi_join, centre = tendril_spiral_start()
    u = np.linspace(u_join, 0.0, DENSE)
    angle = phi_join + (u_join - u)
    spiral = centre + (H1 + H2 * u)[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])
    return np.vstack([arc, spiral[1:]])


CURVES = {
    "conical-sine": Curve("I, conical sine wave (eq. 17)", 0.71, 71, EQ21[0], _conical_sine),
    "semicircles": Curve("II, two joined semicircles (eq. 18)", 2 * math.pi * R1, 63, EQ21[2],
                         _semicircles),
    "parabola": Curve("III, parabola (eq. 19)", 0.25, 25, PAPER_YOUNGS_MODULUS, _parabola),
    "tendril": Curve("IV, tendril: arc + Archimedean spiral (eq. 20)",
                     TENDRIL_ARC + TENDRIL_SPIRAL, 100, EQ21[4], _tendril),
}


def inscribe(dense: np.ndarray, n_edges: int) -> tuple[np.ndarray, float]:
    """Inscribe ``n_edges`` equal chords in a densely sampled curve.

    Returns the nodes in units of the chord (node 0 at the curve's start) and the chord in the
    curve's units.
    """
    s = np.concatenate(([0.0], np.cumsum(edge_lengths(dense))))
    grid = np.linspace(0.0, s[-1], SAMPLES_PER_EDGE * n_edges + 1)
    polyline = np.column_stack([np.interp(grid, s, dense[:, 0]), np.interp(grid, s, dense[:, 1])])
    nodes = resample_polyline(polyline, n_edges + 1)
    chord = float(edge_lengths(nodes).mean())
    return (nodes - nodes[0]) / chord, chord


@cache
def _curve_target(name: str) -> tuple[np.ndarray, float]:
    curve = CURVES[name]
    nodes, chord = inscribe(curve.dense(), curve.n_edges)
    nodes.flags.writeable = False
    return nodes, chord / PAPER_DL


def curve_target(name: str) -> tuple[np.ndarray, float]:
    """Target of a special curve in units of dl (a fresh copy) and its scale chord / 1 cm."""
    nodes, scale = _curve_target(name)
    return nodes.copy(), scale
