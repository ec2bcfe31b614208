"""Input checks, the one place for them: each failure is one :class:`InputError` sentence.

The library names the parameter (``seeds must be at least 1, got 0``); the command line
checks its flags with the same functions through :func:`argument_type`, so a flag's message
reads ``argument --seeds: must be at least 1, got 0``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from rodbench.errors import InputError

REQUIREMENTS = {
    "finite": ("finite", lambda v: True),
    "positive": ("positive and finite", lambda v: v > 0.0),
    "nonnegative": ("zero or positive, and finite", lambda v: v >= 0.0),
    "at least 1": ("at least 1 and finite", lambda v: v >= 1.0),
}
"""Kinds of real number a check accepts: kind -> (what the message says, test)."""


def _real(value: Any, kind: str) -> tuple[float | None, str]:
    """``(value as float, "")`` when it is a number of ``kind``, else ``(None, requirement)``."""
    words, test = REQUIREMENTS[kind]
    if isinstance(value, bool):
        return None, f"a number, {words}"
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None, f"a number, {words}"
    if not (math.isfinite(number) and test(number)):
        return None, words
    return number, ""


def check_real(name: str, value: Any, kind: str = "finite") -> float:
    """``value`` as a float that is ``kind`` (see :data:`REQUIREMENTS`), else :class:`InputError`.

    Examples
    --------
    >>> check_real("dl_over_lgb", "0.1", "positive")
    0.1
    >>> check_real("damping", -1, "nonnegative")
    Traceback (most recent call last):
    ...
    rodbench.errors.InputError: damping must be zero or positive, and finite, got -1
    """
    number, requirement = _real(value, kind)
    if number is None:
        raise InputError(f"{name} must be {requirement}, got {value!r}")
    return number


def check_scalar(name: str, value: float, positive: bool) -> float:
    """:func:`check_real` with kind ``"positive"`` or ``"finite"``."""
    return check_real(name, value, "positive" if positive else "finite")


def _count(value: Any, minimum: int) -> int | None:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        return None
    return int(value) if value >= minimum else None


def check_count(name: str, value: Any, minimum: int = 1) -> int:
    """``value`` as an ``int`` of at least ``minimum``, else :class:`InputError`."""
    number = _count(value, minimum)
    if number is None:
        raise InputError(f"{name} must be a whole number of at least {minimum}, got {value!r}")
    return number


def check_budgets(
    budget_evals: Any, budget_work: Any, time_limit: Any
) -> tuple[int | None, float | None, float | None]:
    """The three budgets of a solve, each optional: forward solves (a whole number of at
    least 1), work in full-rod solves (at least 1) and seconds (positive); else
    :class:`InputError`."""
    return (
        None if budget_evals is None else check_count("budget_evals", budget_evals),
        None if budget_work is None else check_real("budget_work", budget_work, "at least 1"),
        None if time_limit is None else check_real("time_limit", time_limit, "positive"),
    )


def argument_type(kind: str | int) -> Callable[[str], float | int]:
    """An argparse ``type=`` that applies the same check as the library to a flag's text.

    ``kind`` is a kind of real number (:data:`REQUIREMENTS`) or, as an ``int``, the smallest
    whole number accepted.
    """

    def parse(text: str) -> float | int:
        if isinstance(kind, int):
            try:
                number = _count(int(text), kind)
            except ValueError:
                number = None
            if number is None:
                raise argparse.ArgumentTypeError(
                    f"must be a whole number of at least {kind}, got {text!r}"
                )
            return number
        number, requirement = _real(text, kind)
        if number is None:
            raise argparse.ArgumentTypeError(f"must be {requirement}, got {text!r}")
        return number

    parse.__name__ = "number" if isinstance(kind, str) else "count"
    return parse


def check_turning(natural_turning: np.ndarray, ndim: int = 1) -> np.ndarray:
    """Natural turning angles as a contiguous float array of ``ndim`` dimensions.

    Each angle must be finite and strictly inside ``(-pi, pi)`` (a turning angle of pi is
    an infinite curvature ``2 tan(dth / 2)``), and there must be at least one.
    """
    try:
        natural = np.ascontiguousarray(natural_turning, dtype=float)
    except (TypeError, ValueError):
        raise InputError("natural turning angles must be an array of numbers") from None
    if natural.ndim != ndim:
        shape = "(N-2,)" if ndim == 1 else "(P, N-2)"
        raise InputError(f"natural turning angles must have shape {shape}, got {natural.shape}")
    if natural.shape[-1] < 1:
        raise InputError("a rod needs at least 3 nodes (one turning angle)")
    flat = natural.reshape(-1)
    if not np.abs(flat).max() < math.pi:  # also false for NaN
        i = int(np.argmin(np.abs(flat) < math.pi))
        raise InputError(
            f"natural turning angle {i} is {flat[i]!r}; "
            "turning angles must be finite and strictly between -pi and pi"
        )
    return natural
