"""Writing figures: PNG and SVG side by side, byte-for-byte reproducible."""

from __future__ import annotations

from pathlib import Path

import matplotlib
from matplotlib.figure import Figure

SVG_HASH_SALT = "rodbench"
"""Fixed salt of the ids in matplotlib's SVG output, so that a rerun rewrites the same file."""


def save_figure(fig: Figure, directory: Path, stem: str, dpi: int) -> list[Path]:
    """Write ``directory/stem.png`` (at ``dpi``) and ``directory/stem.svg``; return the paths.

    Creation dates are left out of both files and SVG ids are salted with
    :data:`SVG_HASH_SALT`, so regenerating a report changes only the figures whose content
    changed.
    """
    paths = [directory / f"{stem}.png", directory / f"{stem}.svg"]
    with matplotlib.rc_context({"svg.hashsalt": SVG_HASH_SALT}):
        fig.savefig(paths[0], dpi=dpi, metadata={"Software": None})
        fig.savefig(paths[1], metadata={"Date": None})
    return paths
