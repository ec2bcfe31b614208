"""Named hyperparameter presets of a solver, written by ``rodbench tune``.

A preset is a JSON file ``DIR/SOLVER.NAME.json`` holding the solver, the preset's name, the
parameters it sets and how they were found (tuning suite, trials, budget). ``SOLVER:NAME``
(e.g. ``ga:tuned``) names the solver with that preset wherever a solver name is accepted
(``run --solvers``, ``design --solver``); its rows are labelled ``SOLVER:NAME``, beside the
default rows. ``DIR`` is ``$RODBENCH_PRESETS`` when set, else ``presets`` in the current folder.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from rodbench.defaults import PRESETS_DIR
from rodbench.errors import InputError
from rodbench.jsonable import strict_json

PRESETS_ENV = "RODBENCH_PRESETS"


def presets_dir(directory: str | os.PathLike | None = None) -> Path:
    """``directory``, else ``$RODBENCH_PRESETS``, else ``presets`` in the current folder."""
    if directory is not None:
        return Path(directory)
    return Path(os.environ.get(PRESETS_ENV) or PRESETS_DIR)


def split_label(label: str) -> tuple[str, str | None]:
    """``"ga:tuned"`` -> ``("ga", "tuned")``; ``"ga"`` -> ``("ga", None)``.

    A label that starts with a solver namespace (``ng:``, :meth:`Registry.register_namespace
    <rodbench.benchmark.registry.Registry.register_namespace>`) names its solver with the
    namespace's colon: ``"ng:NGOpt"`` -> ``("ng:NGOpt", None)``, ``"ng:NGOpt:tuned"`` ->
    ``("ng:NGOpt", "tuned")``.
    """
    from rodbench.benchmark.solver import solver_registry

    solver, colon, preset = label.partition(":")
    if colon and solver in solver_registry.namespaces:
        name, colon, preset = preset.partition(":")
        solver = f"{solver}:{name}" if name else label
    if colon and not (solver and preset):
        raise InputError(f"{label!r} is not of the form SOLVER or SOLVER:PRESET")
    return solver, (preset if colon else None)


def preset_path(solver: str, name: str, directory: str | os.PathLike | None = None) -> Path:
    """Where preset ``name`` of ``solver`` is kept."""
    return presets_dir(directory) / f"{solver}.{name}.json"


def save_preset(
    solver: str,
    name: str,
    params: Mapping[str, Any],
    tuning: Mapping[str, Any],
    directory: str | os.PathLike | None = None,
) -> Path:
    """Write a preset; returns its path."""
    path = preset_path(solver, name, directory)
    record = {"solver": solver, "name": name, "params": dict(params), "tuning": dict(tuning)}
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(strict_json(record, indent=2, sort_keys=True) + "\n")
    except OSError as exc:
        raise InputError(f"cannot write the preset {path}: {exc.strerror}") from None
    return path


def load_preset(
    solver: str, name: str, directory: str | os.PathLike | None = None
) -> dict[str, Any]:
    """The preset record (``solver``, ``name``, ``params``, ``tuning``).

    Raises
    ------
    InputError
        When there is no such preset or it is not a preset of ``solver``.
    """
    path = preset_path(solver, name, directory)
    try:
        record = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(
            f"there is no preset {name!r} of {solver} ({path} is missing; write it with "
            f"rodbench tune {solver} --name {name})"
        ) from None
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read the preset {path}: {exc}") from None
    if record.get("solver") != solver or not isinstance(record.get("params"), dict):
        raise InputError(f"{path} is not a preset of {solver}")
    return record


def resolve_preset(label: str) -> tuple[str, dict[str, Any] | None]:
    """The solver name of ``SOLVER`` or ``SOLVER:PRESET`` and the preset record (or None)."""
    solver, name = split_label(label)
    return solver, (None if name is None else load_preset(solver, name))
