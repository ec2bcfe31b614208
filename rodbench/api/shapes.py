"""A user's rod shape in its own units and frame, and the turning angles the models work in.

The models take a shape as its clamp angle ``theta0`` and turning angles (paper eq. 11), with
lengths in units of the edge length ``dl`` and node 0 at the origin. :func:`load_shape` reads a
shape from a CSV file or an array, resamples and checks it, and keeps its frame (node 0, ``dl``)
so that answers go back to the user's units and frame.
"""

from __future__ import annotations

import math
import os
from typing import Union

import numpy as np
from numpy.typing import ArrayLike

from rodbench.errors import InputError
from rodbench.inverse.measured import MeasuredFit
from rodbench.model.continuum import SmoothCurve, smooth_curve
from rodbench.model.geometry import check_shape, read_shape_csv, resample_polyline, xy_to_turning
from rodbench.pipeline.frame import Shape

SAMPLE_SPREAD = 1e-2
"""Largest relative spread of a target's chords for which, with a material, its points are
taken as exact samples of the smooth curve through them (a measured shape, noisier, is fitted
first)."""

ShapeSource = Union[str, os.PathLike, ArrayLike]  # noqa: UP007 (ArrayLike is not a class)
"""A shape: a CSV path (header ``x,y``, node 0 first) or an (N, 2) array of node coordinates."""


def load_shape(source: ShapeSource, resample: int | None = None) -> Shape:
    """Read (from a CSV path), optionally resample, and check a rod shape.

    Parameters
    ----------
    source : path or array_like, shape (N, 2)
        A CSV file with header ``x,y``, or node coordinates; node 0 is the clamped one.
    resample : int, optional
        First resample the polyline to this many equally spaced nodes; without it the nodes
        must already be equally spaced.

    Raises
    ------
    InputError
        One sentence, prefixed with the file name for a file: unreadable file, bad values,
        fewer than 3 nodes, repeated or unequally spaced nodes, or a rod that folds back on
        itself (a turning angle of pi).

    Examples
    --------
    >>> shape = load_shape([[1.0, 2.0], [1.0, 2.5], [1.5, 2.5]])
    >>> round(shape.theta0, 4), shape.turning.round(4).tolist(), shape.dl
    (1.5708, [-1.5708], 0.5)
    >>> shape.in_dl.tolist()
    [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
    """
    xy = load_points(source)
    if resample is not None:
        xy = resample_polyline(xy, resample)
    where = _where(source)
    try:
        xy = check_shape(xy)
    except InputError as exc:
        raise InputError(f"{where}{exc}") from None
    theta0, turning, dl = xy_to_turning(xy)
    _check_unfolded(turning, source)
    return Shape(xy=xy, origin=xy[0].copy(), theta0=theta0, turning=turning, dl=dl,
                 name=_name(source))


def _check_unfolded(turning: np.ndarray, source: ShapeSource) -> None:
    """Refuse a polyline that folds back on itself (a turning angle of pi), in one sentence."""
    if np.any(np.abs(turning) >= math.pi - 1e-9):
        i = int(np.argmax(np.abs(turning))) + 1
        raise InputError(f"{_where(source)}the rod folds back on itself at node {i} "
                         "(turning angle pi)")


def _where(source: ShapeSource) -> str:
    return f"{os.fspath(source)}: " if isinstance(source, str | os.PathLike) else ""


def _name(source: ShapeSource) -> str:
    if isinstance(source, str | os.PathLike):
        return os.path.splitext(os.path.basename(os.fspath(source)))[0]
    return "shape"


def load_points(source: ShapeSource) -> np.ndarray:
    """The points of a CSV path or an array, checked as a polyline (any spacing).

    Raises
    ------
    InputError
        One sentence, prefixed with the file name for a file: unreadable file, bad values,
        fewer than 3 points or repeated points.
    """
    if isinstance(source, str | os.PathLike):
        xy = read_shape_csv(source)
    else:
        try:
            xy = np.asarray(source, dtype=float)
        except (TypeError, ValueError):
            raise InputError("a shape must be a CSV path or an (N, 2) array of node "
                             "coordinates") from None
    try:
        return check_shape(xy, require_equal_spacing=False)
    except InputError as exc:
        raise InputError(f"{_where(source)}{exc}") from None


def shape_from_fit(fit: MeasuredFit, source: ShapeSource) -> Shape:
    """The rod fitted to measured points (:func:`rodbench.inverse.measured.fit_measured`) as a
    :class:`Shape`: its nodes, clamp and turning angles in the points' units and frame."""
    return Shape(xy=fit.xy, origin=np.asarray(fit.clamp_point, dtype=float),
                 theta0=float(fit.clamp_angle), turning=fit.turning, dl=float(fit.dl),
                 name=_name(source))


def physical_shape(source: ShapeSource, resample: int | None = None) -> tuple[Shape, SmoothCurve]:
    """A shape as the rod a person makes: its points (any spacing, or resampled) as samples of
    the smooth curve through them (:func:`rodbench.model.continuum.smooth_curve`), the first
    where the rod leaves the clamp. The :class:`Shape` keeps the points and the frame, with the
    curve's tangent at the first point as the clamp angle and ``dl = L / (N - 1)``, ``L`` the
    curve's length.

    Raises
    ------
    InputError
        As :func:`load_points`, and for a rod that folds back on itself.
    """
    xy = load_points(source)
    if resample is not None:
        xy = resample_polyline(xy, resample)
    turning = xy_to_turning(xy)[1]
    _check_unfolded(turning, source)
    curve = smooth_curve(xy)
    shape = Shape(xy=xy, origin=xy[0].copy(), theta0=curve.theta0, turning=turning,
                  dl=curve.length / (xy.shape[0] - 1), name=_name(source))
    return shape, curve
