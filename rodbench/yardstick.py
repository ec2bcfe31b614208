"""The machine's speed, measured with a fixed computation: the yardstick of a run's times.

NEVER CHANGE THIS MODULE'S WORKLOAD. Its worth is that it stays the same computation across
rodbench's releases, so that the ``yardstick_s`` of two runs, on two machines or years apart,
measure the machines and not the code. A new workload would be a new yardstick with a new
name and column, never an edit of :func:`workload`.

The workload is a pure-Python loop (an integer linear congruential sequence and a float
recurrence, the interpreter's speed) and elementwise NumPy work on a fixed array (a sort,
a cumulative sum, ``exp`` and ``sqrt``: memory and vector speed), 21 ms on the AMD EPYC
2-core VM at load average 2 (0.17 s for :func:`measure`). It uses no BLAS, no random
generator and none of rodbench's code, so neither thread settings, NumPy's generators nor
rodbench's changes move it. :func:`measure` times it :data:`REPEATS` times after one
untimed call and takes the median; a report divides times by it to compare machines
(``rodbench report --time-unit yardstick``).
"""

from __future__ import annotations

import statistics
import time

import numpy as np

REPEATS = 7
"""Timed calls of :func:`workload`; their median is the yardstick."""
LOOP_STEPS = 40_000
ARRAY_SIZE = 1 << 16
VECTOR_ROUNDS = 4


def workload() -> float:
    """The fixed computation; returns a number that depends on every step, so that no step
    can be skipped."""
    state, x = 12345, 0.5
    for _ in range(LOOP_STEPS):
        state = (1103515245 * state + 12345) % 2147483648
        x = 3.9 * x * (1.0 - x) + state * 1e-18
    values = np.sin(np.arange(ARRAY_SIZE, dtype=np.float64) * 0.6180339887)
    total = 0.0
    for _ in range(VECTOR_ROUNDS):
        ordered = np.sort(values)
        total += float(np.cumsum(np.sqrt(np.exp(ordered) + 1.0))[-1])
        values = ordered[::-1] * 0.999
    return x + total


def measure(repeats: int = REPEATS) -> float:
    """Median wall time, seconds, of ``repeats`` calls of :func:`workload` after one untimed
    call (about 0.2 s in all)."""
    workload()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        workload()
        times.append(time.perf_counter() - start)
    return statistics.median(times)
