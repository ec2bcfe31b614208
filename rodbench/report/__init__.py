"""The speed-against-error report of a run folder.

:func:`build_report` reads ``DIR/results.jsonl`` and ``DIR/problems.jsonl`` and writes
``OUT/index.html`` and ``OUT/report.md`` (default ``OUT = DIR/report``), with figures as PNG and
SVG under ``OUT/figures/`` and every table as CSV under ``OUT/tables/``. Given several run
folders it merges their rows into one report (:mod:`rodbench.runner.merge`):

- a verdict first: per kind of target, which solver comes closest and which is fastest, at
  what median time (:mod:`~rodbench.report.verdict`);
- per suite, and per family within it, the median and interquartile range of error and wall
  time per solver, success rates at the error targets, the best value in bold, and a rank-sum
  test against the best solver (:mod:`~rodbench.report.tables`);
- speed against error, COCO-style ECDFs and anytime traces, overall and per family
  (:mod:`~rodbench.report.figures`);
- the budgets, what each solver spent of them and where its time went, with the tuning
  budget of tuned presets (:mod:`~rodbench.report.cost`);
- per problem with a best-known error (a family's ``best_known``), each solver's gap to it
  over its designs that hold a 1% stiffness margin;
- the stability table and galleries in the manner of paper Figs. 7 and 8
  (:mod:`~rodbench.report.gallery`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd

from rodbench.benchmark.family import family_registry
from rodbench.errors import InputError
from rodbench.report.cost import cost_table, tuning_notes
from rodbench.report.data import TARGETS, load_results, with_margin
from rodbench.report.document import (
    FIGURES_DIR,
    TABLES_DIR,
    FigureRef,
    Section,
    slug,
    write_html,
    write_markdown,
    write_tables,
)
from rodbench.report.figures import anytime, colors, ecdf, save, speed_vs_error
from rodbench.report.gallery import gallery, gallery_problems
from rodbench.report.tables import best_known_table, stability_table, summary_table
from rodbench.report.verdict import verdict_paragraphs
from rodbench.runner.merge import RunFolders, folders, merge_problems

__all__ = ["build_report"]

_SCORING = (
    "Error is paper eq. (7) between the forward solve of a solver's design and the target. A "
    "task that failed (error or timeout), or whose design is not a converged, stable "
    "equilibrium, counts as an infinite error. Success at a target means such a valid design "
    f"with an error at most the target ({', '.join(f'{t:g}' for t in TARGETS)}). For noisy "
    "targets a second table scores the same designs against the clean target, the shape the "
    "measurement was taken of."
)


def _scopes(frame: pd.DataFrame) -> list[tuple[str, str, pd.DataFrame]]:
    """(file stem, title, rows): all families, then each family."""
    scopes = [("all", "all families", frame)]
    for family, rows in frame.groupby("family", sort=True):
        scopes.append((slug(str(family)), f"family {family}", rows))
    return scopes


def _overview(frame: pd.DataFrame, directories: list[Path]) -> Section:
    counts = frame["status"].value_counts()
    versions = sorted({(r, v) for r, v in zip(frame["rodbench_version"], frame["versions"],
                                               strict=True) if isinstance(v, str)})
    version_text = "; ".join(
        f"rodbench {r}, " + ", ".join(f"{k} {val}" for k, val in json.loads(v).items())
        for r, v in versions
    )
    blocks = [
        f"Run folder{'s' * (len(directories) > 1)} "
        f"{', '.join(os.fspath(d) for d in directories)}: {len(frame)} tasks ("
        + ", ".join(f"{n} {status}" for status, n in counts.items())
        + f") on {frame['problem'].nunique()} problems.",
        "Suites: " + ", ".join(sorted(frame["suite"].unique())) + ". Families: "
        + ", ".join(sorted(frame["family"].unique())) + ". Solvers: "
        + ", ".join(sorted(frame["label"].unique())) + ".",
        "Runs: " + ", ".join(sorted(frame["run_id"].unique())) + ". Machines: "
        + "; ".join(sorted(m for m in frame["machine"].unique() if isinstance(m, str))) + ".",
        f"Versions: {version_text or 'unknown'}.",
    ]
    if frame["solved"].any():
        blocks.append(FigureRef("speed-error-all", "Speed against error, all families."))
    return Section("Overview", blocks)


def _tables(frame: pd.DataFrame) -> Section:
    section = Section("Error and time per suite and family", [_SCORING])
    for suite, rows in frame.groupby("suite", sort=True):
        for stem, title, scope in _scopes(rows):
            name = f"summary-{slug(str(suite))}-{stem}"
            section.blocks.append(summary_table(scope, name, f"Suite {suite}, {title}"))
            if scope["has_clean"].all():
                section.blocks.append(summary_table(
                    scope.assign(score=scope["clean_score"]), f"{name}-clean",
                    f"Suite {suite}, {title}, against the clean target",
                ))
    best_known = {
        f"{family}/{instance}": known
        for family in frame["family"].unique() if family in family_registry
        for instance, known in family_registry[family].best_known.items()
    }
    if best_known:
        section.blocks.append(best_known_table(frame, best_known))
    return section


def _cost(frame: pd.DataFrame) -> Section:
    section = Section("Budgets and cost", [cost_table(frame, "cost-all", "Budget and cost")])
    section.blocks += tuning_notes(frame)
    return section


def _figure_sections(frame: pd.DataFrame, palette: dict, figures: Path) -> list[Section]:
    kinds = (
        ("speed-error", "Speed against error", speed_vs_error,
         "Wall time against error per solved task (dots), each solver's median over all its "
         "tasks (diamonds) and the Pareto front of the medians (dashed rings). Diamonds that "
         "would hide one another are drawn around their place (a black dot), with a thin line "
         "to it."),
        ("ecdf", "ECDFs of run lengths", ecdf,
         "Fraction of (task, target) pairs whose anytime trace reached the target, against "
         "evaluations, work and seconds."),
        ("anytime", "Anytime traces", anytime,
         "Best error so far against evaluations, work and seconds: median (line) and "
         "interquartile range (band) over tasks."),
    )
    sections = []
    for prefix, title, draw, caption in kinds:
        section = Section(title)
        for stem, scope_title, scope in _scopes(frame):
            name = f"{prefix}-{stem}"
            drawn = draw(scope, palette, f"{title}, {scope_title}")
            if drawn.figure is None:
                section.blocks.append(f"{title}, {scope_title}: no figure. {drawn.note}")
                continue
            save(drawn.figure, figures, name)
            section.blocks.append(FigureRef(name, f"{caption} {scope_title.capitalize()}."
                                            + (f" {drawn.note}" if drawn.note else "")))
        sections.append(section)
    return sections


def _galleries(
    frame: pd.DataFrame, palette: dict, directories: list[Path], figures: Path
) -> Section:
    problems = merge_problems(directories)
    section = Section("Galleries", [
        "In the manner of paper Figs. 7 and 8: the target with each solver's deformed design "
        "(its error in the legend), the natural shapes, and the turning angles. Each solver "
        "shows its repeat of median error."
    ])
    for pid in gallery_problems(frame, problems):
        name = f"gallery-{slug(pid)}"
        save(gallery(problems[pid], frame[frame["problem"] == pid], palette), figures, name)
        section.blocks.append(FigureRef(name, f"{pid}: {problems[pid].description}".strip()))
    return section


def build_report(directories: RunFolders, out: str | os.PathLike | None = None) -> Path:
    """Write the report of a run folder, or of several merged; returns ``index.html``'s path.

    Raises
    ------
    InputError
        When a folder holds no results, the folders cannot be merged, several folders come
        without ``out``, or the output folder cannot be written.
    """
    paths = folders(directories)
    if out is None and len(paths) > 1:
        raise InputError("the report of several run folders needs an output folder (out=OUT, "
                         "on the command line -o OUT)")
    out = paths[0] / "report" if out is None else Path(out)
    frame = with_margin(load_results(paths), merge_problems(paths))
    try:
        for sub in (FIGURES_DIR, TABLES_DIR):
            (out / sub).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot write the report to {out}: {exc.strerror}") from None
    palette = colors(list(frame["label"].unique()))
    figures = out / FIGURES_DIR
    sections = [
        Section("Verdict", verdict_paragraphs(frame)),
        _overview(frame, paths),
        _tables(frame),
        _cost(frame),
        *_figure_sections(frame, palette, figures),
        Section("Stability", [stability_table(frame)]),
        _galleries(frame, palette, paths, figures),
    ]
    title = "rodbench report: " + ", ".join(p.name or os.fspath(p) for p in paths)
    write_tables(out, sections)
    write_html(out / "index.html", title, sections)
    write_markdown(out / "report.md", title, sections)
    return out / "index.html"
