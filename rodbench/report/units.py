"""The unit of the report's times: seconds, or yardsticks (multiples of the machine's speed).

A row's ``yardstick_s`` (:mod:`rodbench.yardstick`) is the median time of a fixed computation
on the worker's machine at its start. ``rodbench report --time-unit yardstick`` divides every
time of a row (wall, forward and solver time, and the seconds of its anytime trace) by it
(:func:`in_units`), so that rows run on two machines compare: a task that took 3 s where the
yardstick took 20 ms took 150 yardsticks. The unit in use is a context variable
(:func:`using`), which the labels of the tables and figures read (:func:`time_label`).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

import numpy as np
import pandas as pd

from rodbench.errors import InputError

TIME_UNITS = ("s", "yardstick")
"""The units ``--time-unit`` takes."""
TIME_COLUMNS = ("wall_time_s", "forward_time_s", "solver_time_s")
"""The time columns of a row that a unit change divides."""
_UNIT: ContextVar[str] = ContextVar("time_unit", default="s")


@contextmanager
def using(unit: str) -> Iterator[None]:
    """The report's times are in ``unit`` inside the block."""
    if unit not in TIME_UNITS:
        raise InputError(f"the time unit must be one of {', '.join(TIME_UNITS)}, got {unit!r}")
    token = _UNIT.set(unit)
    try:
        yield
    finally:
        _UNIT.reset(token)


def time_unit() -> str:
    """The unit in use: ``"s"`` or ``"yardstick"``."""
    return _UNIT.get()


def unit_symbol() -> str:
    """``"s"``, or ``"yardsticks"``."""
    return "s" if time_unit() == "s" else "yardsticks"


def time_label(what: str = "wall time") -> str:
    """An axis or column label with the unit: ``wall time (s)``."""
    return f"{what} ({unit_symbol()})"


def relabel(text: str) -> str:
    """A label written in seconds, ``(s)``, in the unit in use."""
    return text if time_unit() == "s" else text.replace("(s)", f"({unit_symbol()})")


def in_units(frame: pd.DataFrame, unit: str) -> pd.DataFrame:
    """``frame`` with its times in ``unit``: divided by each row's ``yardstick_s`` for
    ``"yardstick"``, as they are for ``"s"``.

    Raises
    ------
    InputError
        For yardsticks, when some rows record none (rows written before the column existed).
    """
    if unit == "s":
        return frame
    yardstick = (frame["yardstick_s"] if "yardstick_s" in frame
                 else pd.Series(np.nan, index=frame.index)).astype(float)
    missing = yardstick.isna() | ~(yardstick > 0)
    if missing.any():
        folders = sorted(frame.loc[missing, "run_id"].astype(str).unique())
        raise InputError(f"{int(missing.sum())} rows (runs {', '.join(folders[:3])}"
                         f"{', ...' if len(folders) > 3 else ''}) record no yardstick, so their "
                         "times cannot be given in yardsticks; run them again or use "
                         "--time-unit s")
    scaled = {c: frame[c].astype(float) / yardstick for c in TIME_COLUMNS if c in frame}
    traces = [None if not isinstance(t, str) else
              json.dumps([[p[0], p[1] / y, *p[2:]] for p in json.loads(t)])
              for t, y in zip(frame["trace"], yardstick, strict=True)]
    return frame.assign(**scaled, trace=traces)
