"""Many designs at once: one call per target over the machine's cores, answers in input order.

:func:`design_in_order` runs a design function (``rodbench.design``) on every target, in
worker processes forked from this one (the Numba kernels hold the GIL, so threads would run
one at a time; a forked worker inherits the kernels already compiled here), in chunks so that
each worker takes many targets per round trip; the pool is kept for the next call. Each worker
keeps one BLAS thread: the small
dense solves of a design (Levenberg-Marquardt's normal equations) run several times slower
when BLAS threads contend for the same cores. A target whose design raises is answered by a
:class:`DesignFailure` in its place; the others go on.
"""

from __future__ import annotations

import atexit
import math
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from functools import partial
from typing import Any

from threadpoolctl import threadpool_limits

from rodbench.machine import usable_cores

CHUNKS_PER_WORKER = 4
"""Chunks each worker takes over a call: few enough that a round trip costs little beside the
designs, enough that a slow target does not leave the other workers idle at the end."""


@dataclass(frozen=True)
class DesignFailure:
    """The answer for a target whose design raised.

    Attributes
    ----------
    index : int
        The target's position in the input.
    kind : str
        The exception's class name (``InputError`` for bad input).
    message : str
        Its sentence.
    """

    index: int
    kind: str
    message: str

    @property
    def reached(self) -> bool:
        """A failure reaches nothing."""
        return False


def _attempt(design: Callable[..., Any], kwargs: dict[str, Any],
             item: tuple[int, Any]) -> Any:
    """``design(target, **kwargs)``, or the :class:`DesignFailure` of what it raised."""
    index, target = item
    try:
        return design(target, **kwargs)
    except Exception as error:  # one target's failure must not stop the others
        return DesignFailure(index, type(error).__name__, str(error))


def _one_blas_thread() -> None:
    threadpool_limits(1)


def design_in_order(design: Callable[..., Any], targets: Sequence[Any],
                    workers: int | None = None, **kwargs: Any) -> list[Any]:
    """``design(target, **kwargs)`` for every target, over ``workers`` processes.

    Parameters
    ----------
    design : callable
        The design function (``rodbench.design``); it and ``kwargs`` must pickle.
    targets : sequence
        The targets, each what ``design`` takes first.
    workers : int, optional
        Worker processes; default the cores this process may use. 1, or a single target,
        designs here, without workers.
    **kwargs
        Passed to every call.

    Returns
    -------
    list
        One answer per target, in input order: its result, or its :class:`DesignFailure`.
    """
    items = list(enumerate(targets))
    workers = usable_cores() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    attempt = partial(_attempt, design, kwargs)
    if workers == 1 or len(items) <= 1:
        with threadpool_limits(1):
            return [attempt(item) for item in items]
    workers = min(workers, len(items))
    chunk = max(1, math.ceil(len(items) / (workers * CHUNKS_PER_WORKER)))
    try:
        return list(worker_pool(workers).map(attempt, items, chunksize=chunk))
    except BrokenProcessPool:  # a worker died (killed, out of memory): once more, fresh
        _POOLS.pop(workers).shutdown(cancel_futures=True)
        return list(worker_pool(workers).map(attempt, items, chunksize=chunk))


_POOLS: dict[int, ProcessPoolExecutor] = {}
"""The worker pools of this process by size, kept between calls: forking a process that has
loaded the kernels costs about 0.2 s on the 2-core machine, a tenth of 1,900 designs."""


def worker_pool(workers: int) -> ProcessPoolExecutor:
    """The pool of ``workers`` forked processes, started on first use and shut down at exit."""
    if workers not in _POOLS:
        context = multiprocessing.get_context("fork")
        _POOLS[workers] = ProcessPoolExecutor(workers, mp_context=context,
                                              initializer=_one_blas_thread)
        if len(_POOLS) == 1:
            atexit.register(_shutdown)
    return _POOLS[workers]


def _shutdown() -> None:
    for pool in _POOLS.values():
        pool.shutdown(cancel_futures=True)
    _POOLS.clear()
