"""Design the natural shape of a rod traced from a photo (a dense, irregular polyline, in mm).

``python design_traced.py [OUT_DIR]`` prints the summary and writes ``traced_design.png`` (the
figure of the design) and ``traced_natural.csv`` (the natural shape, mm) to OUT_DIR (default:
here). ``traced.csv`` comes from ``make_trace.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import rodbench

HERE = Path(__file__).parent
N_NODES = 81
"""Nodes of the designed rod: the traced polyline is resampled to this many, equally spaced."""


def main(out_dir: Path) -> rodbench.DesignResult:
    points = np.loadtxt(HERE / "traced.csv", delimiter=",", skiprows=1) / 1000.0  # mm -> m
    rod = rodbench.Rod(youngs_modulus=2e8, radius=1e-3, density=1000.0)
    result = rodbench.design(points, rod=rod, resample=N_NODES)
    print(f"{len(points)} traced points -> {result}")
    print(f"stable target: {result.stable_target}; margin held: {result.margin_held}")
    result.plot().savefig(out_dir / "traced_design.png", dpi=120)
    np.savetxt(out_dir / "traced_natural.csv", 1000.0 * result.natural_xy, fmt="%.6f",
               delimiter=",", header="x,y", comments="")
    print(f"wrote {out_dir / 'traced_design.png'} and {out_dir / 'traced_natural.csv'}")
    return result


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
