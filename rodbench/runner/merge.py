"""The results of several run folders as one table, as long as they are comparable.

Folders merge when every suite they ran has the same version in all of them: a suite's version
changes whenever its list of instances or a generator of one of them changes
(:mod:`rodbench.benchmark.suites`), so rows of different versions score different problems. The
``suite`` column holds ``NAME@vVERSION`` (``rodbench run``), or a bare name where no version
is known (tasks built outside a named suite).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from rodbench.benchmark.problem import Problem
from rodbench.errors import InputError
from rodbench.runner.store import RESULTS_JSONL, load_frame, load_problems

if TYPE_CHECKING:
    import pandas as pd

RunFolders = str | os.PathLike | Sequence[str | os.PathLike]
"""One run folder or several."""


def folders(directories: RunFolders) -> list[Path]:
    """The run folders as paths; naming one twice is an :class:`InputError`."""
    if isinstance(directories, str | os.PathLike):
        directories = [directories]
    paths = [Path(d) for d in directories]
    if not paths:
        raise InputError("give at least one run folder")
    seen: dict[Path, Path] = {}
    for path in paths:
        resolved = path.resolve()
        if resolved in seen:
            raise InputError(f"run folder {os.fspath(path)} is given twice")
        seen[resolved] = path
    return paths


def suite_version(label: str) -> tuple[str, str | None]:
    """``("smoke", "1")`` from ``"smoke@v1"``; ``(name, None)`` for a bare name.

    Examples
    --------
    >>> suite_version("smoke@v1"), suite_version("custom")
    (('smoke', '1'), ('custom', None))
    """
    name, at, version = label.rpartition("@v")
    return (name, version) if at and version.isdigit() else (label, None)


def _check_versions(frames: Sequence[pd.DataFrame], paths: Sequence[Path]) -> None:
    """Refuse folders that ran one suite at different (or unknown against known) versions."""
    where: dict[str, dict[str | None, Path]] = {}
    for frame, path in zip(frames, paths, strict=True):
        for label in frame["suite"].dropna().unique():
            name, version = suite_version(str(label))
            where.setdefault(name, {}).setdefault(version, path)
    for name, versions in sorted(where.items()):
        if len(versions) > 1:
            found = ", ".join(f"{'v' + v if v else 'no version'} in {os.fspath(p)}"
                              for v, p in versions.items())
            raise InputError(f"the run folders ran suite {name} at different versions "
                             f"({found}); merge only results of the same suite version")


def merge_frames(directories: RunFolders) -> pd.DataFrame:
    """The rows of every run folder, in the order given, as one typed table.

    Raises
    ------
    InputError
        When a folder holds no results, is named twice, or the folders ran one suite at
        different versions.
    """
    import pandas as pd

    paths = folders(directories)
    frames = [load_frame(path) for path in paths]
    for frame, path in zip(frames, paths, strict=True):
        if frame.empty:
            raise InputError(f"{os.fspath(path)} holds no results ({RESULTS_JSONL} is missing "
                             "or empty)")
    _check_versions(frames, paths)
    if len(frames) == 1:
        return frames[0]
    return pd.concat(frames, ignore_index=True)


def merge_problems(directories: RunFolders) -> dict[str, Problem]:
    """The problems of every run folder, by id (the first folder's record of each)."""
    problems: dict[str, Problem] = {}
    for path in folders(directories):
        for pid, problem in load_problems(path).items():
            problems.setdefault(pid, problem)
    return problems
