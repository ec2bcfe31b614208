"""At most :data:`MAX_LABELS` solver labels a figure: the rest drawn in grey, without a label.

A figure of every solver and preset (36 labels on the committed reference runs) cannot be
read. :func:`grey_rest` keeps the colours and legend entries of the :data:`MAX_LABELS`
solvers of lowest median score in a scope and draws the others in grey: their labels get
matplotlib's leading underscore, which keeps an artist out of the legend.
"""

from __future__ import annotations

import pandas as pd

from rodbench.report.data import order

MAX_LABELS = 12
"""Most solver labels in one figure's legend."""
GREY = (0.72, 0.72, 0.72)
"""Colour of the solvers a figure does not label."""


def grey_rest(scope: pd.DataFrame, palette: dict[str, tuple],
              limit: int = MAX_LABELS) -> tuple[pd.DataFrame, dict[str, tuple], str]:
    """``scope`` with the labels past the ``limit`` best (by median score, :func:`order`)
    renamed ``_LABEL``, the palette with grey for those, and a caption sentence naming them
    (empty where none is greyed)."""
    ranked = order(scope)
    rest = ranked[limit:]
    if not rest:
        return scope, palette, ""
    renamed = scope.assign(label=scope["label"].where(~scope["label"].isin(rest),
                                                      "_" + scope["label"]))
    greyed = {**palette, **{f"_{label}": GREY for label in rest}}
    note = (f"The {limit} solvers of lowest median error are labelled; the other "
            f"{len(rest)} are drawn in grey: {', '.join(f'`{r}`' for r in rest)}.")
    return renamed, greyed, note
