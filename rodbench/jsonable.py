"""JSON-safe copies of results: the one conversion used by the run store and the benchmarks."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def jsonable(value: Any) -> Any:
    """A copy of ``value`` that :func:`json.dumps` writes with ``allow_nan=False``.

    Non-finite floats (NaN, +-inf) become ``None`` (JSON ``null``: JSON has no infinity), numpy
    scalars and arrays Python numbers and lists, mapping keys strings.
    """
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer | np.bool_):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [jsonable(v) for v in value]
    return value


def strict_json(value: Any, **dumps: Any) -> str:
    """``value`` as strict JSON text (RFC 8259: ``null`` for NaN and infinity, which
    :func:`json.dumps` would otherwise write as the non-standard ``NaN`` and ``Infinity``).

    The one writer of every ``--json`` summary; ``dumps`` goes on to :func:`json.dumps`.
    """
    return json.dumps(jsonable(value), allow_nan=False, **dumps)
