"""A design in a design space (``design --space arcs:4``): its parameters and the table of
arcs a person bends wire to (docs/guide/making.md, docs/physics.md, section 12)."""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Any

import numpy as np

from rodbench.errors import InputError
from rodbench.model.design_space import ArcsSpace, DesignSpace

ARC_COLUMNS = ("arc", "start", "length", "radius", "curvature", "turns")
"""Columns of the arc table, lengths and radii in the shape's units."""


def space_summary(space: DesignSpace, parameters: np.ndarray | None,
                  length: float) -> dict[str, Any]:
    """``space`` and ``parameters`` (and for ``arcs:K`` the ``arcs``) for a design's JSON,
    lengths in the units of the rod ``length``."""
    if parameters is None:
        parameters = space.fit(np.zeros(space.n_nodes - 2))
    return space.describe(parameters, length)


def arc_lines(summary: dict[str, Any]) -> list[str]:
    """The arc table as printed lines (empty for a space without arcs)."""
    arcs = summary.get("arcs", [])
    if not arcs:
        return []
    lines = [f"{'arc':>3}  {'start':>10}  {'length':>10}  {'radius':>10}  turns"]
    lines += [f"{a['arc']:>3}  {a['start']:>10.4g}  {a['length']:>10.4g}  {a['radius']:>10.4g}  "
              f"{a['turns']}" for a in arcs]
    return lines


def write_arcs_csv(path: str | os.PathLike[str], summary: dict[str, Any]) -> None:
    """Write the arc table (:data:`ARC_COLUMNS`) to ``path``.

    Raises
    ------
    InputError
        Where the design is in no ``arcs:K`` space, or the file cannot be written.
    """
    if "arcs" not in summary:
        raise InputError(f"--export {path}: an arc table needs --space arcs:K")
    try:
        with Path(path).open("w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=ARC_COLUMNS, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(summary["arcs"])
    except OSError as exc:
        raise InputError(f"--export {path}: cannot write it ({exc.__class__.__name__})") from None


def is_arcs(space: DesignSpace | None) -> bool:
    """``space`` is an ``arcs:K`` space."""
    return isinstance(space, ArcsSpace)
