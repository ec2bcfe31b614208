"""Plug-in solver modules named in the environment, imported by the runner and its workers.

Modules named in the environment variable ``RODBENCH_PLUGINS`` (comma separated) are imported
by the parent of a run and by every worker subprocess, so that the solvers they register are
known on both sides.
"""

from __future__ import annotations

import importlib
import os

from rodbench.errors import InputError

PLUGINS_ENV = "RODBENCH_PLUGINS"
"""Environment variable: comma-separated modules that register solvers, imported everywhere."""


def import_plugins() -> None:
    """Import the modules named in ``RODBENCH_PLUGINS``, registering their solvers.

    Raises
    ------
    InputError
        When one cannot be imported.
    """
    for name in filter(None, (n.strip() for n in os.environ.get(PLUGINS_ENV, "").split(","))):
        try:
            importlib.import_module(name)
        except ImportError as exc:
            raise InputError(
                f"cannot import plug-in module {name!r} named in {PLUGINS_ENV}: {exc}"
            ) from None
