"""What a paper figure returns, and saving it as PNG and SVG (no pyplot, no display)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from rodbench.plotting import save_figure


@dataclass(frozen=True)
class FigureResult:
    """Files written for one figure, its README paragraph and its key numbers."""

    name: str
    files: list[Path]
    summary: str
    numbers: dict[str, Any] = field(default_factory=dict)


def save(fig: Figure, out_dir: Path, stem: str) -> list[Path]:
    """Write ``stem.png`` (150 dpi) and ``stem.svg`` into ``out_dir``."""
    return save_figure(fig, out_dir, stem, dpi=150)
