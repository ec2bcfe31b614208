"""Input checks shared by the forward models; each failure is one :class:`InputError`."""

from __future__ import annotations

import math

import numpy as np

from rodbench.errors import InputError


def check_scalar(name: str, value: float, positive: bool) -> float:
    """``value`` as a float, finite (and positive when asked), else :class:`InputError`."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(value) or (positive and value <= 0.0):
        kind = "positive and finite" if positive else "finite"
        raise InputError(f"{name} must be {kind}, got {value!r}")
    return value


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
