"""The kinds of target a report ranks solvers on, each in its own leaderboard.

Problems of the default scene without a design space split by what the target is (the kinds of
:data:`rodbench.report.verdict.KINDS`: a rod holds it, no rod holds it, its feasibility is not
recorded, measured and scored against its clean shape). A family whose problems pose a scene
(a point load, a profile, buoyancy, a far-end support) or a design space (arcs, splines,
thicknesses) is a kind of its own: its solvers differ (only some claim a scene or search a
space), and so do its errors. Within a kind, solvers are compared only on the targets they all
ran (:func:`~rodbench.report.verdict.same_solvers`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import pandas as pd

from rodbench.benchmark.family import family_registry
from rodbench.benchmark.space import space_of
from rodbench.report.document import slug
from rodbench.report.verdict import KINDS, same_solvers


@cache
def family_setting(family: str) -> str | None:
    """``"scene SUPPORT"`` or ``"design space SPEC"`` for a family whose problems pose one
    (read off its first instance), None for the default scene or an unregistered family."""
    if family not in family_registry:
        return None
    registered = family_registry[family]()
    problem = registered.make(registered.instances()[0])
    if space_of(problem) is not None:
        return f"design space {problem.tags.get('space')}"
    if problem.scene is not None:
        return f"scene {problem.scene.support}"
    return None


@dataclass(frozen=True)
class TargetKind:
    """One kind of target and the rows of the solvers that all ran on its targets."""

    stem: str
    title: str
    rows: pd.DataFrame
    score: str


def target_kinds(frame: pd.DataFrame) -> list[TargetKind]:
    """The kinds of target of ``frame``, each split by the set of solvers that ran on it (the
    set with the most problems first)."""
    settings = frame["family"].astype(str).map(family_setting)
    default = frame[settings.isna().to_numpy()]
    kinds: list[tuple[str, str, pd.DataFrame, str]] = []
    for (_, many), select, column in KINDS:
        rows = default[select(default).to_numpy(dtype=bool)]
        if not rows.empty:
            kinds.append((slug(many), many, rows, column))
    for family in sorted(settings.dropna().index.map(frame["family"]).unique()):
        rows = frame[(frame["family"] == family).to_numpy()]
        kinds.append((slug(f"family-{family}"), f"family {family} ({family_setting(family)})",
                      rows, "score"))
    out = []
    for stem, title, rows, column in kinds:
        groups = same_solvers(rows)
        for i, group in enumerate(groups):
            suffix = "" if len(groups) == 1 else (
                f", solver set {i + 1} of {len(groups)} (families "
                f"{', '.join(sorted(group['family'].unique()))})")
            out.append(TargetKind(stem if i == 0 else f"{stem}-{i + 1}", title + suffix, group,
                                  column))
    return out

