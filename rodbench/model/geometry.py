"""Planar rod geometry: turning angles <-> node coordinates, CSV shapes, resampling.

A shape is the clamp angle ``theta0`` (orientation of the first, clamped edge), the turning
angles ``dth_i = theta_i - theta_{i-1}`` at the interior nodes ``i = 1..N-2`` (paper eq. 11)
and the edge length ``dl``. Node 0 is the clamped node (paper assumption 1).
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import numpy as np

from rodbench.errors import InputError
from rodbench.model._geometry_kernels import chord_points

SPACING_RTOL = 1e-6
"""Largest relative spread of edge lengths accepted as equal spacing."""


def wrap_angle(angle: float) -> float:
    """An angle taken modulo ``2 pi`` into ``[-pi, pi]`` (the IEEE remainder: exact, and an
    angle already there is returned as it is)."""
    return math.remainder(float(angle), 2.0 * math.pi)


def edge_angles(turning: np.ndarray, theta0: float = 0.0) -> np.ndarray:
    """Edge orientations ``theta_j = theta0 + sum_{i<=j} dth_i`` (paper eq. 13), shape (N-1,)."""
    turning = np.asarray(turning, dtype=float)
    return theta0 + np.concatenate(([0.0], np.cumsum(turning)))


def turning_to_xy(
    turning: np.ndarray,
    theta0: float = 0.0,
    dl: float = 1.0,
    origin: tuple[float, float] = (0.0, 0.0),
) -> np.ndarray:
    """Node coordinates of the rod with the given turning angles.

    Parameters
    ----------
    turning : array_like, shape (N-2,)
        Turning angles at the interior nodes, radians.
    theta0 : float
        Orientation of the clamped first edge, radians from the x axis.
    dl : float
        Edge length.
    origin : tuple of float
        Position of node 0.

    Returns
    -------
    ndarray, shape (N, 2)
        Node coordinates, node 0 first.
    """
    theta = edge_angles(turning, theta0)
    xy = np.empty((theta.size + 1, 2))
    xy[0] = origin
    xy[1:, 0] = origin[0] + dl * np.cumsum(np.cos(theta))
    xy[1:, 1] = origin[1] + dl * np.cumsum(np.sin(theta))
    return xy


def turning_to_xy_jacobian(turning: np.ndarray, theta0: float = 0.0, dl: float = 1.0) -> np.ndarray:
    """Jacobian of :func:`turning_to_xy` in the origin, ``theta0``, ``dl`` and the turning angles.

    With ``X_k = X_0 + dl sum_{j<k} t_j``, ``t_j = (cos theta_j, sin theta_j)``:
    ``dX_k/dX_0 = I``, ``dX_k/d(dl) = sum_{j<k} t_j``, ``dX_k/dtheta0 = dl sum_{j<k} t_j^perp``
    and ``dX_k/d(dth_i) = dl sum_{i<=j<k} t_j^perp``, with ``t^perp = (-sin theta, cos theta)``.

    Returns
    -------
    ndarray, shape (N, 2, N + 2)
        ``[k, c, p]``: coordinate ``c`` of node ``k`` over parameter ``p`` of
        ``(x_0, y_0, theta0, dl, dth_1..dth_{N-2})``.
    """
    theta = edge_angles(turning, theta0)
    n = theta.size + 1
    jac = np.zeros((n, 2, n + 2))
    jac[:, 0, 0] = jac[:, 1, 1] = 1.0
    tangent = np.column_stack((np.cos(theta), np.sin(theta)))
    normal = dl * np.column_stack((-np.sin(theta), np.cos(theta)))
    jac[1:, :, 3] = np.cumsum(tangent, axis=0)
    lower = np.tril(np.ones((n - 1, n - 1)))  # [k-1, j]: edge j lies before node k
    for c in range(2):
        per_edge = lower * normal[:, c][None, :]
        jac[1:, c, 2] = per_edge.sum(axis=1)
        jac[1:, c, 4:] = np.cumsum(per_edge[:, ::-1], axis=1)[:, ::-1][:, 1:]
    return jac


def edge_lengths(xy: np.ndarray) -> np.ndarray:
    """Lengths of the N-1 edges of a polyline, shape (N-1,)."""
    return np.hypot(*np.diff(np.asarray(xy, dtype=float), axis=0).T)


def clamp_angle(xy: np.ndarray) -> float:
    """Angle of the first edge of a polyline (the clamp angle ``theta0`` of a rod shape)."""
    xy = np.asarray(xy, dtype=float)
    return float(np.arctan2(xy[1, 1] - xy[0, 1], xy[1, 0] - xy[0, 0]))


def xy_to_turning(xy: np.ndarray) -> tuple[float, np.ndarray, float]:
    """Clamp angle, turning angles and mean edge length of a polyline.

    Turning angles are wrapped to ``(-pi, pi]``. The polyline is assumed equally spaced
    (see :func:`check_equal_spacing`); ``dl`` is the mean edge length.

    Returns
    -------
    theta0 : float
    turning : ndarray, shape (N-2,)
    dl : float
    """
    xy = np.asarray(xy, dtype=float)
    d = np.diff(xy, axis=0)
    theta = np.arctan2(d[:, 1], d[:, 0])
    turning = np.diff(theta)
    turning[turning > math.pi] -= 2.0 * math.pi
    turning[turning <= -math.pi] += 2.0 * math.pi
    return float(theta[0]), turning, float(edge_lengths(xy).mean())


def spacing_spread(lengths: np.ndarray) -> float:
    """The relative spread ``(max - min) / mean`` of a polyline's edge ``lengths``."""
    return float((lengths.max() - lengths.min()) / lengths.mean())


def check_shape(xy: np.ndarray, *, require_equal_spacing: bool = True) -> np.ndarray:
    """Validate a rod shape and return it as a float array of shape (N, 2).

    Raises
    ------
    InputError
        With one sentence naming the problem: wrong array shape, non-finite values, fewer
        than 3 nodes, repeated nodes, or (when asked) unequal edge lengths.
    """
    xy = np.asarray(xy, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise InputError(f"a shape must be an (N, 2) array of node coordinates, got {xy.shape}")
    if not np.all(np.isfinite(xy)):
        row = int(np.argwhere(~np.isfinite(xy))[0, 0])
        raise InputError(f"node {row} has a NaN or infinite coordinate")
    if xy.shape[0] < 3:
        raise InputError(f"a rod needs at least 3 nodes, got {xy.shape[0]}")
    lengths = edge_lengths(xy)
    scale = float(np.max(np.abs(xy - xy[0]))) or 1.0
    repeated = np.flatnonzero(lengths <= 1e-12 * scale)
    if repeated.size:
        i = int(repeated[0])
        raise InputError(f"nodes {i} and {i + 1} are repeated (zero-length edge)")
    if require_equal_spacing:
        spread = spacing_spread(lengths)
        if spread > SPACING_RTOL:
            raise InputError(
                f"edge lengths differ by {spread:.2g} relative (more than {SPACING_RTOL:g}); "
                "resample it to N equally spaced nodes (resample=N, on the command line "
                "--resample N)"
            )
    return xy


def _chord_points(xy: np.ndarray, arc: np.ndarray, chord: float,
                  n_edges: int) -> tuple[np.ndarray, float]:
    """Step ``n_edges`` chords of length ``chord`` along the polyline ``xy`` with cumulative
    arc length ``arc`` (:func:`rodbench.model._geometry_kernels.chord_points`, one pass).

    Returns
    -------
    points : ndarray, shape (k + 1, 2)
        The nodes reached (fewer than ``n_edges + 1`` when the polyline ran out).
    remaining : float
        Polyline arc length left after the last step, or -1 when it ran out.
    """
    out = np.empty((n_edges + 1, 2))
    count, remaining = chord_points(xy, arc, float(chord), int(n_edges), out)
    return out[:count], float(remaining)


def resample_polyline(xy: np.ndarray, n_nodes: int) -> np.ndarray:
    """Resample a polyline to ``n_nodes`` nodes with equal edge lengths.

    The new nodes lie on the polyline, start at its first point and end at its last; the
    straight-line distance between consecutive nodes is the same for all edges, so the result
    passes :func:`check_shape`. The common edge length is found by bisection between half
    and all of the equal arc-length spacing; the last node then lies within about 1e-15 of
    the polyline's length from its end. Each bisection step is one compiled pass over the
    vertices, so ``M`` vertices cost ``O(M)`` a step, about 50 steps in all (10^5 vertices
    take a fraction of a second).

    Parameters
    ----------
    xy : array_like, shape (M, 2)
        Polyline, any spacing, no repeated nodes.
    n_nodes : int
        Number of nodes wanted, at least 3.

    Returns
    -------
    ndarray, shape (n_nodes, 2)
    """
    try:
        whole = int(n_nodes) == n_nodes and n_nodes >= 3
    except (TypeError, ValueError, OverflowError):
        whole = False
    if not whole:
        raise InputError(f"resample needs an integer of at least 3 nodes, got {n_nodes!r}")
    n_nodes = int(n_nodes)
    xy = check_shape(xy, require_equal_spacing=False)
    n_edges = n_nodes - 1
    arc = np.concatenate(([0.0], np.cumsum(edge_lengths(xy))))
    hi = float(arc[-1]) / n_edges  # a chord never exceeds the arc it spans
    lo = 0.5 * hi
    while _chord_points(xy, arc, lo, n_edges)[1] < 0.0:
        lo *= 0.5
    while hi - lo > 1e-15 * hi:
        mid = 0.5 * (lo + hi)
        if _chord_points(xy, arc, mid, n_edges)[1] >= 0.0:
            lo = mid
        else:
            hi = mid
    return _chord_points(xy, arc, lo, n_edges)[0]


def read_shape_csv(path: str | os.PathLike[str]) -> np.ndarray:
    """Read a shape written as CSV, one row per node, node 0 first: with the header ``x,y`` or
    without one, comma- or whitespace-separated (what ``numpy.savetxt(path, xy,
    delimiter=",")`` and ``numpy.savetxt(path, xy)`` write); lines starting with ``#`` are
    comments.

    Raises
    ------
    InputError
        If the file is missing or unreadable, its first line is neither the header ``x,y`` nor
        a point, or it holds values that are not finite numbers. The shape itself is not
        checked here (see :func:`check_shape`).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, not a CSV file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot be read ({exc.__class__.__name__})") from None
    lines = [(lineno, ln.strip()) for lineno, ln in enumerate(text.splitlines(), start=1)
             if ln.strip() and not ln.lstrip().startswith("#")]
    if lines and [c.strip().lower() for c in _cells(lines[0][1])] == ["x", "y"]:
        lines = lines[1:]
    elif not lines or len(_cells(lines[0][1])) != 2 or not _is_number(_cells(lines[0][1])[0]):
        raise InputError(f"{path}: the first line must be the header 'x,y' or a first point "
                         "'x,y' (two numbers)")
    rows = []
    for lineno, line in lines:
        cells = _cells(line)
        if len(cells) != 2:
            raise InputError(f"{path}, line {lineno}: expected 2 values 'x,y', got {len(cells)}")
        try:
            x, y = float(cells[0]), float(cells[1])
        except ValueError:
            raise InputError(f"{path}, line {lineno}: '{line}' is not two numbers") from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise InputError(f"{path}, line {lineno}: NaN or infinite value")
        rows.append((x, y))
    return np.array(rows, dtype=float).reshape(-1, 2)


def _cells(line: str) -> list[str]:
    """A CSV line's values: comma-separated where it has a comma, else whitespace-separated."""
    return [c.strip() for c in line.split(",")] if "," in line else line.split()


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _created_mode() -> int:
    """The mode ``open`` gives a new file under the process's umask (``mkstemp`` gives 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_shape_csv(path: str | os.PathLike[str], xy: np.ndarray) -> None:
    """Write a shape as CSV (header ``x,y``), atomically: a failed write leaves no partial file."""
    path = Path(path)
    xy = np.asarray(xy, dtype=float)
    directory = path.parent if str(path.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=directory)
    except OSError as exc:
        raise InputError(f"{path}: cannot write here ({exc.strerror})") from None
    try:
        os.fchmod(fd, _created_mode())
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write("x,y\n")
            for x, y in xy:
                fh.write(f"{x:.17g},{y:.17g}\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
