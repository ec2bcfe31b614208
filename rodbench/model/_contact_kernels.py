"""Numba kernels of the self-contact check (docs/physics.md, section 11).

Every edge is a segment; two segments are in contact when their distance is below the
rod's diameter and the rod between them is longer than the arc a bend can close without
contact. A uniform grid of cells of side ``h = longest edge + diameter`` holds the edges by
their midpoints: two segments within a diameter of each other have midpoints within ``h``, so
each edge is tested only against the edges of its own and the eight neighbouring cells,
``O(N)`` for a rod of ``N`` nodes whose edges do not pile up in a few cells.
"""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _clamp01(value):
    return min(1.0, max(0.0, value))


@njit(cache=True)
def segment_distance(p0x, p0y, p1x, p1y, q0x, q0y, q1x, q1y):
    """Distance between segments ``[P0, P1]`` and ``[Q0, Q1]`` and its closest parameters.

    Minimises ``|P0 + s d1 - Q0 - t d2|`` over ``s, t`` in ``[0, 1]`` (``d1 = P1 - P0``,
    ``d2 = Q1 - Q0``): the unconstrained ``s = (b f - c e) / (a e - b^2)`` with ``a = d1.d1``,
    ``b = d1.d2``, ``c = d1.r``, ``e = d2.d2``, ``f = d2.r``, ``r = P0 - Q0``, clamped, then
    ``t = (b s + f) / e`` clamped and ``s`` recomputed from it. Returns ``(distance, s, t)``.
    """
    d1x, d1y = p1x - p0x, p1y - p0y
    d2x, d2y = q1x - q0x, q1y - q0y
    rx, ry = p0x - q0x, p0y - q0y
    a = d1x * d1x + d1y * d1y
    e = d2x * d2x + d2y * d2y
    b = d1x * d2x + d1y * d2y
    c = d1x * rx + d1y * ry
    f = d2x * rx + d2y * ry
    denom = a * e - b * b
    s = _clamp01((b * f - c * e) / denom) if denom > 1e-14 * a * e else 0.0
    t = (b * s + f) / e if e > 0.0 else 0.0
    if t < 0.0 or t > 1.0:
        t = _clamp01(t)
        s = _clamp01((b * t - c) / a) if a > 0.0 else 0.0
    dx = rx + s * d1x - t * d2x
    dy = ry + s * d1y - t * d2y
    return math.sqrt(dx * dx + dy * dy), s, t


@njit(cache=True)
def _cell_keys(xy, h):
    """Cell of each edge's midpoint in a grid of side ``h``: ``(keys, columns, rows)``."""
    n_edges = xy.shape[0] - 1
    mx = 0.5 * (xy[:-1, 0] + xy[1:, 0])
    my = 0.5 * (xy[:-1, 1] + xy[1:, 1])
    ix = np.floor((mx - mx.min()) / h).astype(np.int64)
    iy = np.floor((my - my.min()) / h).astype(np.int64)
    rows = iy.max() + 3
    keys = np.empty(n_edges, dtype=np.int64)
    for k in range(n_edges):
        keys[k] = (ix[k] + 1) * rows + iy[k] + 1
    return keys, ix, iy, rows


@njit(cache=True)
def self_contacts(xy, arc, diameter, min_gap, out_pairs, out_distance):
    """Edge pairs of the polyline ``xy`` in contact: distance below ``diameter``, rod between
    them longer than ``min_gap``.

    Edge ``i`` runs from node ``i`` to node ``i + 1``; for ``i < j`` the rod between the two
    edges is ``arc[j] - arc[i + 1]`` long (``arc``: cumulative arc length at the nodes). Pairs
    are written to ``out_pairs`` (rows ``(i, j)``, ``i < j``, ordered by ``i`` then ``j``) with
    their segment distance in ``out_distance`` up to the arrays' length.

    Returns
    -------
    int
        The number of pairs in contact (more than written when the arrays are too short).
    """
    n_edges = xy.shape[0] - 1
    longest = 0.0
    for k in range(n_edges):
        longest = max(longest, math.hypot(xy[k + 1, 0] - xy[k, 0], xy[k + 1, 1] - xy[k, 1]))
    keys, ix, iy, rows = _cell_keys(xy, longest + diameter)
    order = np.argsort(keys, kind="mergesort")
    sorted_keys = keys[order]
    count = 0
    found = np.empty(n_edges, dtype=np.int64)
    for i in range(n_edges):
        n_found = 0
        for cx in range(ix[i], ix[i] + 3):
            for cy in range(iy[i], iy[i] + 3):
                key = cx * rows + cy
                start = np.searchsorted(sorted_keys, key)
                for slot in range(start, n_edges):
                    if sorted_keys[slot] != key:
                        break
                    j = order[slot]
                    if j > i and arc[j] - arc[i + 1] > min_gap:
                        found[n_found] = j
                        n_found += 1
        found[:n_found].sort()
        for m in range(n_found):
            j = found[m]
            d, _, _ = segment_distance(xy[i, 0], xy[i, 1], xy[i + 1, 0], xy[i + 1, 1],
                                       xy[j, 0], xy[j, 1], xy[j + 1, 0], xy[j + 1, 1])
            if d < diameter:
                if count < out_pairs.shape[0]:
                    out_pairs[count, 0] = i
                    out_pairs[count, 1] = j
                    out_distance[count] = d
                count += 1
    return count


@njit(cache=True)
def _root(parent, k):
    while parent[k] != k:
        parent[k] = parent[parent[k]]
        k = parent[k]
    return k


@njit(cache=True)
def contact_places(pairs, distance, n_edges):
    """The closest pair of each place: pairs ``(i, j)`` and ``(i', j')`` with
    ``|i - i'| <= 1`` and ``|j - j'| <= 1`` are one place (union-find over the pairs, found by
    binary search on the key ``i n_edges + j``, sorted since the pairs are).

    Returns the indices into ``pairs`` of each place's closest pair, in the pairs' order.
    """
    count = pairs.shape[0]
    keys = pairs[:, 0] * n_edges + pairs[:, 1]
    parent = np.arange(count)
    for k in range(count):
        for di, dj in ((1, -1), (1, 0), (1, 1), (0, 1)):
            key = keys[k] + di * n_edges + dj
            slot = np.searchsorted(keys, key)
            if slot < count and keys[slot] == key:
                a, b = _root(parent, slot), _root(parent, k)
                parent[a] = b
    best = np.full(count, -1)
    for k in range(count):
        r = _root(parent, k)
        if best[r] < 0 or distance[k] < distance[best[r]]:
            best[r] = k
    chosen = np.sort(best[best >= 0])
    return chosen
