"""Make an example plug-in of ``examples/`` installed, as ``pip install`` leaves it.

A ``*.dist-info`` folder generated from the plug-in's own ``pyproject.toml`` (its name, version
and entry points) goes on ``sys.path`` beside the plug-in's folder, so that a registry finds it
through ``importlib.metadata`` entry points exactly as it finds a pip-installed package.
"""

from __future__ import annotations

import re
import sys
import tomllib
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from rodbench.benchmark.registry import Registry

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@contextmanager
def installed_example(
    folder: str, registry: Registry, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> Iterator[dict[str, str]]:
    """Inside the block ``examples/folder`` is installed; yields its entry points.

    The registry is reloaded on entry (so it finds the plug-in) and on exit (so it forgets it),
    and the plug-in's modules are unloaded after.
    """
    project = tomllib.loads((EXAMPLES / folder / "pyproject.toml").read_text())["project"]
    entry_points = project["entry-points"][registry.group]
    dist_name = re.sub(r"[-_.]+", "_", project["name"])
    dist_info = tmp_path / f"{dist_name}-{project['version']}.dist-info"
    dist_info.mkdir()
    (dist_info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {project['name']}\nVersion: {project['version']}\n"
    )
    (dist_info / "entry_points.txt").write_text(
        f"[{registry.group}]\n" + "".join(f"{k} = {v}\n" for k, v in entry_points.items())
    )
    len(registry)
    modules = set(sys.modules)
    with monkeypatch.context() as patch:
        patch.syspath_prepend(str(EXAMPLES / folder))
        patch.syspath_prepend(str(tmp_path))
        registry.reload()
        try:
            yield entry_points
        finally:
            patch.undo()
            for module in set(sys.modules) - modules:
                del sys.modules[module]
            registry.reload()
