"""Whether a report pools rows of several machines, versions or commits, and the warning.

Rows of one report compare in error whatever ran them, but their times compare only when one
machine ran them with one version of the code. :func:`pooling_warning` says what a report
pools; the report then draws times per machine (:func:`machine_groups`) and can give them in
yardsticks (:mod:`~rodbench.report.units`).
"""

from __future__ import annotations

import pandas as pd

UNKNOWN = "unknown"


def _values(frame: pd.DataFrame, column: str) -> pd.Series:
    if column not in frame:
        return pd.Series(UNKNOWN, index=frame.index)
    return frame[column].astype(object).where(frame[column].notna(), UNKNOWN).astype(str)


def machines(frame: pd.DataFrame) -> pd.Series:
    """Per row, the machine that ran it (the ``machine`` column: host, OS build, CPU)."""
    return _values(frame, "machine")


def machine_names(frame: pd.DataFrame) -> dict[str, str]:
    """Short names for the machines of ``frame``: ``machine 1``... by their number of rows,
    most first, each with its CPU (the ``machine`` column's CPU field)."""
    counts = machines(frame).value_counts()
    names = {}
    for i, machine in enumerate(counts.index):
        parts = [p.strip() for p in machine.split(",")]
        cpu = parts[-2] if len(parts) >= 3 else machine
        names[machine] = f"machine {i + 1} ({cpu})"
    return names


def machine_groups(frame: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """``[("", frame)]`` where one machine ran every row, else (name, rows) per machine."""
    names = machine_names(frame)
    if len(names) < 2:
        return [("", frame)]
    by_machine = machines(frame)
    return [(name, frame[by_machine == machine]) for machine, name in names.items()]


def pooling_warning(frame: pd.DataFrame) -> str | None:
    """A paragraph on what the report pools (machines, versions, commits, dirty trees, rows
    without a yardstick), or None where one machine ran every row with one commit."""
    parts = []
    names = machine_names(frame)
    if len(names) > 1:
        counts = machines(frame).value_counts()
        parts.append(f"{len(names)} machines (" + "; ".join(
            f"{names[m]}: {counts[m]} rows, `{m}`" for m in counts.index) + ")")
    versions = _values(frame, "rodbench_version").value_counts()
    if len(versions) > 1:
        parts.append(f"{len(versions)} versions (" + ", ".join(
            f"{v}: {n} rows" for v, n in versions.items()) + ")")
    commits = _values(frame, "commit").value_counts()
    if len(commits) > 1:
        parts.append(f"{len(commits)} commits (" + ", ".join(
            f"{c[:12]}: {n} rows" for c, n in commits.items()) + ")")
    dirty = (int(frame["commit_dirty"].fillna(False).astype(bool).sum())
             if "commit_dirty" in frame else 0)
    dirty_text = (f"{dirty} rows were run from a source tree with uncommitted changes to "
                  "tracked files: their commit alone does not reproduce them." if dirty else "")
    if not parts:
        return f"Warning: {dirty_text}" if dirty_text else None
    no_yardstick = (frame["yardstick_s"].isna().sum() if "yardstick_s" in frame
                    else len(frame))
    yardstick = (f" {no_yardstick} rows record no yardstick, so their times cannot be "
                 "converted." if no_yardstick else
                 " `--time-unit yardstick` gives every time in multiples of its machine's "
                 "yardstick, which compares machines.")
    apart = " The figures draw each machine's rows apart." if len(names) > 1 else ""
    return ("Warning: this report pools rows of " + "; ".join(parts) + ". Errors compare "
            "across them; times compare only between rows of one machine and one version."
            + apart + yardstick + (f" {dirty_text}" if dirty_text else ""))
