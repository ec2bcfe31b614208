"""Which code ran: the commit of rodbench's source tree, and whether it had changes.

A results row records the version (:data:`rodbench.version.__version__`) and, where the
package is imported from a git checkout (an editable install, or a clone on ``sys.path``), the
commit of that checkout and whether its tracked files differed from it. Where no git is present
(an installed wheel, or no ``git`` program) the commit is the package version, ``vVERSION``,
and the dirty flag is unknown.
"""

from __future__ import annotations

import subprocess
from functools import cache
from pathlib import Path
from typing import NamedTuple

from rodbench.version import __version__

GIT_TIMEOUT_S = 10.0
"""How long one ``git`` call may take before the commit counts as unknown."""


class Provenance(NamedTuple):
    """The ``commit`` and ``commit_dirty`` columns of a results row."""

    commit: str
    dirty: bool | None


def _git(root: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              timeout=GIT_TIMEOUT_S, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def source_root() -> Path:
    """The folder that holds the ``rodbench`` package's source (a checkout's root where it is
    one)."""
    return Path(__file__).resolve().parents[1]


@cache
def provenance(root: Path | None = None) -> Provenance:
    """The commit of the git checkout whose root is ``root`` (default :func:`source_root`) and
    whether its tracked files differ from it; ``(vVERSION, None)`` where ``root`` is not the
    root of a checkout (an installed package inside another project's folder is not one) or
    ``git`` cannot run."""
    root = source_root() if root is None else root
    top = _git(root, "rev-parse", "--show-toplevel")
    commit = _git(root, "rev-parse", "HEAD") if top else None
    if not commit or Path(top).resolve() != root.resolve():
        return Provenance(f"v{__version__}", None)
    status = _git(root, "status", "--porcelain", "--untracked-files=no")
    return Provenance(commit, None if status is None else bool(status))
