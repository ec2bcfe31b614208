"""The speed-against-error report of a run folder.

:func:`build_report` reads ``DIR/results.jsonl`` and ``DIR/problems.jsonl`` and writes
``OUT/index.html`` and ``OUT/report.md`` (default ``OUT = DIR/report``), with figures as PNG and
SVG under ``OUT/figures/`` and every table as CSV under ``OUT/tables/``. Given several run
folders it merges their rows into one report (:mod:`rodbench.runner.merge`):

- leaderboards first: per kind of target (:mod:`~rodbench.report.kinds`), every solver's
  median error and time with bootstrap 95% intervals, the closest, the fastest and the front
  between them (:mod:`~rodbench.report.leaderboard`), a ranking across families with its
  Friedman test and Nemenyi critical difference (:mod:`~rodbench.report.ranking`), a warning
  where the rows come from several machines or versions (:mod:`~rodbench.report.pooling`),
  and a link to the interactive page (:mod:`~rodbench.report.interactive`);
- a verdict: per kind of target, which solver comes closest and which is fastest, at
  what median time (:mod:`~rodbench.report.verdict`);
- per suite, and per family within it, the median and interquartile range of error and wall
  time per solver, success rates at the error targets, the best value in bold, and a rank-sum
  test against the best solver (:mod:`~rodbench.report.tables`);
- speed against error, COCO-style ECDFs with fixed-target (ERT) and fixed-budget tables
  (:mod:`~rodbench.report.runtimes`) and anytime traces, overall and per family, each
  machine's rows in figures of their own, at most 12 solvers labelled a figure
  (:mod:`~rodbench.report.figures`, :mod:`~rodbench.report.labels`);
- the budgets, what each solver spent of them and where its time went, with the tuning
  budget of tuned presets (:mod:`~rodbench.report.cost`);
- per problem with a best-known error (a family's ``best_known``), each solver's gap to it
  over its designs that hold a 1% stiffness margin;
- the stability table and galleries in the manner of paper Figs. 7 and 8
  (:mod:`~rodbench.report.gallery`).

Times are in seconds, or in yardsticks inside :func:`rodbench.report.units.using`
(``rodbench report --time-unit yardstick``).
"""

from __future__ import annotations

import dataclasses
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
    Link,
    Section,
    slug,
    write_html,
    write_markdown,
    write_tables,
)
from rodbench.report.figures import anytime, colors, ecdf, save, speed_vs_error
from rodbench.report.gallery import gallery, gallery_problems
from rodbench.report.interactive import INTERACTIVE_DIR, write_interactive
from rodbench.report.kinds import target_kinds
from rodbench.report.labels import grey_rest
from rodbench.report.leaderboard import leaderboard
from rodbench.report.pooling import machine_groups, pooling_warning
from rodbench.report.ranking import ranking_table
from rodbench.report.runtimes import ert_table, fixed_budget_table
from rodbench.report.tables import Table, best_known_table, stability_table, summary_table
from rodbench.report.units import in_units, relabel, time_unit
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


def _leaderboards(frame: pd.DataFrame, kinds: list) -> Section:
    warning = pooling_warning(frame)
    blocks: list = [warning] if warning else []
    blocks.append(Link("One table per kind of target: targets a rod holds, targets no rod "
                       "holds, measured targets (scored against their clean shapes), and each "
                       "family that poses a scene or a design space. Within a table the "
                       "solvers ran on the same targets. The interactive page filters the "
                       "tasks by family, solver and machine:",
                       f"{INTERACTIVE_DIR}/index.html", "interactive page"))
    blocks += [leaderboard(kind) for kind in kinds]
    blocks += [table for kind in kinds if (table := ranking_table(kind)) is not None]
    return Section("Leaderboards", blocks)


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


def _runtime_tables(kinds: list) -> list[Table]:
    return [table for kind in kinds for table in (ert_table(kind), fixed_budget_table(kind))]


def _figure_scopes(frame: pd.DataFrame) -> list[tuple[str, str, pd.DataFrame]]:
    """:func:`_scopes`, each split by machine where several ran its rows."""
    out = []
    for stem, title, scope in _scopes(frame):
        for i, (machine, rows) in enumerate(machine_groups(scope)):
            out.append((f"{stem}-m{i + 1}" if machine else stem,
                        f"{title}, {machine}" if machine else title, rows))
    return out


def _figure_sections(frame: pd.DataFrame, palette: dict, figures: Path,
                     kinds: list) -> list[Section]:
    figure_kinds = (
        ("speed-error", "Speed against error", speed_vs_error,
         f"{relabel('Wall time (s)')} against error per solved task (dots), each solver's "
         "median over all its tasks (diamonds) and the Pareto front of the medians (dashed "
         "rings). Diamonds that would hide one another are drawn around their place (a black "
         "dot), with a thin line to it."),
        ("ecdf", "ECDFs of run lengths", ecdf,
         "Fraction of (task, target) pairs whose anytime trace reached the target, against "
         "evaluations, work and seconds."),
        ("anytime", "Anytime traces", anytime,
         "Best error so far against evaluations, work and seconds: median (line) and "
         "interquartile range (band) over tasks."),
    )
    sections = []
    for prefix, title, draw, caption in figure_kinds:
        section = Section(title)
        if prefix == "ecdf":
            section.blocks += _runtime_tables(kinds)
        for stem, scope_title, scope in _figure_scopes(frame):
            name = f"{prefix}-{stem}"
            shown, shown_palette, greyed = grey_rest(scope, palette)
            drawn = draw(shown, shown_palette, f"{title}, {scope_title}")
            if drawn.figure is None:
                section.blocks.append(f"{title}, {scope_title}: no figure. {drawn.note}")
                continue
            save(drawn.figure, figures, name)
            notes = " ".join(n for n in (drawn.note, greyed) if n)
            section.blocks.append(FigureRef(name, f"{caption} {scope_title.capitalize()}."
                                            + (f" {notes}" if notes else "")))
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


def _relabelled(section: Section) -> Section:
    """``section`` with its tables' time columns in the unit in use."""
    return Section(section.title, [
        dataclasses.replace(b, header=tuple(relabel(h) for h in b.header))
        if isinstance(b, Table) else b for b in section.blocks])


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
    frame = in_units(with_margin(load_results(paths), merge_problems(paths)), time_unit())
    try:
        for sub in (FIGURES_DIR, TABLES_DIR):
            (out / sub).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot write the report to {out}: {exc.strerror}") from None
    palette = colors(list(frame["label"].unique()))
    figures = out / FIGURES_DIR
    kinds = target_kinds(frame)
    sections = [
        _leaderboards(frame, kinds),
        Section("Verdict", verdict_paragraphs(frame)),
        _overview(frame, paths),
        _tables(frame),
        _cost(frame),
        *_figure_sections(frame, palette, figures, kinds),
        Section("Stability", [stability_table(frame)]),
        _galleries(frame, palette, paths, figures),
    ]
    sections = [_relabelled(section) for section in sections]
    title = "rodbench report: " + ", ".join(p.name or os.fspath(p) for p in paths)
    write_interactive(out, title, frame, palette)
    write_tables(out, sections)
    write_html(out / "index.html", title, sections)
    write_markdown(out / "report.md", title, sections)
    return out / "index.html"
