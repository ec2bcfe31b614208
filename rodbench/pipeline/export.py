"""Files to make a design from: the natural shape as SVG and as an STL tube.

``rodbench design --export natural.svg`` (or ``.stl``) writes the design's natural shape, the
rod's coordinates read as metres (the units of physical inputs) and written in millimetres:

- SVG at 1:1 scale (``width`` and ``height`` in mm), the centreline drawn with the rod's
  diameter as stroke, for a printer, a laser cutter or a bending jig;
- binary STL (written with NumPy): a closed tube of the rod's radius along the centreline, a
  ring of :data:`TUBE_SIDES` vertices about each node in the plane normal to the rod there,
  neighbouring rings joined by quads of two triangles and each end closed by a fan of
  triangles about the end node, so that every edge of the mesh is shared by exactly two
  triangles (watertight) and each ring's centroid is its node.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from rodbench.errors import InputError

MM_PER_UNIT = 1000.0
"""Millimetres per unit of the shape: its coordinates are read as metres."""
TUBE_SIDES = 24
"""Vertices of each ring of the STL tube: the polygon's area is 1.1% short of the circle's."""
EXPORT_SUFFIXES = (".svg", ".stl")

STL_TRIANGLE = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])
"""One triangle of a binary STL: normal, three vertices, attribute byte count (50 bytes)."""


def _tangents(xy: np.ndarray) -> np.ndarray:
    """Unit tangent at each node: the first and last edge's at the ends, elsewhere the
    bisector of the two edges meeting there."""
    edges = np.diff(xy, axis=0)
    edges /= np.hypot(*edges.T)[:, None]
    tangents = np.vstack([edges[:1], edges[:-1] + edges[1:], edges[-1:]])
    return tangents / np.hypot(*tangents.T)[:, None]


def tube_mesh(xy: np.ndarray, radius: float,
              sides: int = TUBE_SIDES) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and outward-oriented triangles of a closed tube of ``radius`` along ``xy``.

    Ring ``k`` is ``P_k + r (cos phi_j n_k + sin phi_j e_z)``, ``phi_j = 2 pi j / sides``,
    ``n_k`` the in-plane normal ``(-t_y, t_x)`` of the tangent ``t_k``; ``(n, e_z, t)`` is
    right-handed, so the triangles ``(k j, k j+1, k+1 j+1)`` and ``(k j, k+1 j+1, k+1 j)`` face
    outwards; the end nodes close the tube.

    Returns
    -------
    vertices : ndarray, shape (N sides + 2, 3)
        Ring vertices node by node, then the two end nodes.
    faces : ndarray of int, shape (2 sides N, 3)
        Vertex indices of each triangle, counterclockwise seen from outside.
    """
    n_nodes = xy.shape[0]
    t = _tangents(xy)
    normal = np.column_stack([-t[:, 1], t[:, 0], np.zeros(n_nodes)])
    phi = 2.0 * math.pi * np.arange(sides) / sides
    centres = np.column_stack([xy, np.zeros(n_nodes)])
    rings = (centres[:, None, :] + radius * (np.cos(phi)[None, :, None] * normal[:, None, :]
                                             + np.sin(phi)[None, :, None] * [0.0, 0.0, 1.0]))
    vertices = np.vstack([rings.reshape(-1, 3), centres[0], centres[-1]])
    ring = np.arange(n_nodes - 1)[:, None] * sides
    j = np.arange(sides)[None, :]
    a, b = ring + j, ring + (j + 1) % sides
    c, d = b + sides, a + sides
    side = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                           np.stack([a, c, d], -1).reshape(-1, 3)])
    start, end = n_nodes * sides, n_nodes * sides + 1
    last = (n_nodes - 1) * sides
    jj = np.arange(sides)
    caps = np.concatenate([
        np.column_stack([np.full(sides, start), (jj + 1) % sides, jj]),
        np.column_stack([np.full(sides, end), last + jj, last + (jj + 1) % sides]),
    ])
    return vertices, np.concatenate([side, caps])


def write_stl(path: str | os.PathLike[str], xy: np.ndarray, radius: float,
              sides: int = TUBE_SIDES) -> None:
    """Binary STL of the tube :func:`tube_mesh` (coordinates in mm, float32)."""
    vertices, faces = tube_mesh(np.asarray(xy, dtype=float) * MM_PER_UNIT,
                                radius * MM_PER_UNIT, sides)
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    triangles = np.zeros(len(faces), dtype=STL_TRIANGLE)
    triangles["normal"] = normals
    triangles["vertices"] = corners
    header = b"rodbench natural shape: tube of the rod's radius, mm".ljust(80, b" ")
    with Path(path).open("wb") as handle:
        handle.write(header)
        handle.write(np.uint32(len(faces)).tobytes())
        handle.write(triangles.tobytes())


def read_stl(path: str | os.PathLike[str]) -> np.ndarray:
    """The triangles of a binary STL, shape (T, 3, 3) (float32 as stored)."""
    data = Path(path).read_bytes()
    count = int(np.frombuffer(data, "<u4", 1, 80)[0])
    return np.frombuffer(data, STL_TRIANGLE, count, 84)["vertices"]


def svg_text(xy: np.ndarray, radius: float) -> str:
    """An SVG of the centreline ``xy`` at 1:1 scale in mm, stroked with the rod's diameter;
    ``y`` up as in the shape (the SVG's ``y`` runs down), a margin of one diameter."""
    mm = np.asarray(xy, dtype=float) * MM_PER_UNIT * [1.0, -1.0]
    width = 2.0 * radius * MM_PER_UNIT
    low, high = mm.min(axis=0) - 2 * width, mm.max(axis=0) + 2 * width
    size = high - low
    path = " ".join(f"{'M' if k == 0 else 'L'}{x:.4f},{y:.4f}" for k, (x, y) in enumerate(mm))
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{size[0]:.4f}mm" '
        f'height="{size[1]:.4f}mm" viewBox="{low[0]:.4f} {low[1]:.4f} {size[0]:.4f} '
        f'{size[1]:.4f}">\n'
        f"  <title>rodbench natural shape, 1:1 in mm, rod diameter {width:.4g} mm</title>\n"
        f'  <path d="{path}" fill="none" stroke="black" stroke-width="{width:.4f}" '
        'stroke-linecap="round" stroke-linejoin="round"/>\n'
        "</svg>\n"
    )


def check_export(path: str | os.PathLike[str]) -> None:
    """An export goes to a ``.svg`` or ``.stl`` file in a folder that exists.

    Raises
    ------
    InputError
        For another suffix, or a folder that does not exist.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in EXPORT_SUFFIXES:
        raise InputError(f"--export {path}: write .svg or .stl, not {suffix or 'no suffix'}")
    if not Path(path).resolve().parent.is_dir():
        raise InputError(f"--export {path}: its folder does not exist")


def export_shape(path: str | os.PathLike[str], xy: np.ndarray, radius: float) -> None:
    """Write the natural shape ``xy`` (m) with rod ``radius`` (m) as SVG or STL by the
    file's suffix (:func:`check_export`).

    Raises
    ------
    InputError
        For a bad path (:func:`check_export`) or a file that cannot be written.
    """
    check_export(path)
    try:
        if Path(path).suffix.lower() == ".svg":
            Path(path).write_text(svg_text(xy, radius))
        else:
            write_stl(path, xy, radius)
    except OSError as exc:
        raise InputError(f"--export {path}: cannot write it ({exc.__class__.__name__})") from None
