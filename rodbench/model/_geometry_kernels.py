"""Numba kernel of :func:`rodbench.model.geometry.resample_polyline`: equal chords along a
polyline in one pass over its vertices, ``O(M + N)`` for ``M`` vertices and ``N`` nodes."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def chord_points(xy, arc, chord, n_edges, out):
    """Step ``n_edges`` chords of length ``chord`` along the polyline ``xy``, nodes into ``out``.

    From the current node ``P`` on segment ``[A, A + D]`` the next node is the first point
    ``A + t D`` further along at distance ``chord`` from ``P``: every vertex passed before it
    lies within ``chord`` of ``P``, so it is the larger root of
    ``|D|^2 t^2 + 2 (A - P).D t + |A - P|^2 - chord^2 = 0`` on the first segment where that
    root is at most 1. The segment index only moves forward, so a pass visits each vertex once.

    Parameters
    ----------
    xy : ndarray, shape (M, 2)
        Polyline, no zero-length segment.
    arc : ndarray, shape (M,)
        Cumulative arc length at each vertex (``arc[0] = 0``).
    chord : float
        Straight-line distance between consecutive nodes.
    n_edges : int
        Chords to step.
    out : ndarray, shape (n_edges + 1, 2)
        Receives the nodes, ``out[0] = xy[0]``.

    Returns
    -------
    count : int
        Nodes written (``n_edges + 1`` unless the polyline ran out first).
    remaining : float
        Arc length of the polyline left after the last node, or -1 when it ran out.
    """
    m = xy.shape[0]
    px, py = xy[0, 0], xy[0, 1]
    out[0, 0], out[0, 1] = px, py
    seg = 0
    c2 = chord * chord
    for k in range(n_edges):
        found = False
        while seg < m - 1:
            ax, ay = xy[seg, 0], xy[seg, 1]
            dx, dy = xy[seg + 1, 0] - ax, xy[seg + 1, 1] - ay
            fx, fy = ax - px, ay - py
            qa = dx * dx + dy * dy
            qb = 2.0 * (fx * dx + fy * dy)
            qc = fx * fx + fy * fy - c2
            t = (-qb + math.sqrt(max(qb * qb - 4.0 * qa * qc, 0.0))) / (2.0 * qa)
            if t <= 1.0:
                px, py = ax + t * dx, ay + t * dy
                out[k + 1, 0], out[k + 1, 1] = px, py
                found = True
                break
            seg += 1
        if not found:
            return k + 1, -1.0
    rest = math.hypot(xy[seg + 1, 0] - px, xy[seg + 1, 1] - py) + arc[m - 1] - arc[seg + 1]
    return n_edges + 1, rest

