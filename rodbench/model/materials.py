"""Materials: the rows of a materials CSV, and the table of typical ones shipped with the
package (``rodbench/data/materials.csv``).

The table gives typical values (not a specification: a batch can differ by tens of percent)
of Young's modulus, density and the elastic-limit strain of six materials a rod is made of,
each row with its ``source``; :func:`rodbench.designable` asks about them when no material is
given.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path

from rodbench.errors import InputError
from rodbench.validation import check_real

MATERIAL_COLUMNS = {"youngs_modulus": ("youngs_modulus", "E"), "density": ("density", "rho")}
"""The required columns of a materials CSV beside ``name``, each by its name or its symbol;
``yield_strain`` and ``source`` are optional."""

TYPICAL_MATERIALS = "materials.csv"
"""The packaged table of typical materials, in ``rodbench/data/``."""


@dataclass(frozen=True)
class Material:
    """One material: its name, Young's modulus (Pa), density (kg/m^3), elastic-limit strain
    (None where not known) and where its values come from."""

    name: str
    youngs_modulus: float
    density: float
    yield_strain: float | None = None
    source: str = ""


def _yield_strain(text: str | None) -> float | None:
    if text is None or not text.strip():
        return None
    strain = check_real("yield_strain", text, "positive")
    if strain >= 1.0:
        raise InputError(f"yield_strain is a strain, below 1 (0.02 is 2%), got {text!r}")
    return strain


def read_materials(path: str | os.PathLike[str]) -> list[Material]:
    """A CSV of materials with header ``name,youngs_modulus,density`` (or ``name,E,rho``; SI
    units), and optionally ``yield_strain`` and ``source``, one material a row.

    Examples
    --------
    >>> [m.name for m in typical_materials()][:3]
    ['silicone', 'TPU', 'nylon']
    """
    try:
        with Path(path).open(newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.__class__.__name__})") from None
    header = set(rows[0]) if rows else set()
    columns = {key: next((c for c in names if c in header), None)
               for key, names in MATERIAL_COLUMNS.items()}
    if "name" not in header or None in columns.values():
        raise InputError(f"{path}: the header must be 'name,youngs_modulus,density' "
                         "(or 'name,E,rho'), with 'yield_strain' and 'source' optional")
    materials = []
    for line, row in enumerate(rows, start=2):
        try:
            materials.append(Material(
                row["name"],
                check_real("youngs_modulus", row[columns["youngs_modulus"]], "positive"),
                check_real("density", row[columns["density"]], "positive"),
                _yield_strain(row.get("yield_strain")),
                row.get("source") or ""))
        except InputError as exc:
            raise InputError(f"{path}, line {line}: {exc}") from None
    return materials


def typical_materials() -> list[Material]:
    """The packaged table of typical materials (:data:`TYPICAL_MATERIALS`): silicone, TPU,
    nylon, spring steel, nitinol and carbon fibre, each with its elastic-limit strain and
    its source."""
    return read_materials(Path(str(files("rodbench") / "data" / TYPICAL_MATERIALS)))
