"""The machine a run or a benchmark ran on: CPU, cores, memory, OS and package versions.

The one place that reads ``/proc/cpuinfo`` and the installed versions: :func:`describe_machine`
for the benchmark reports, :func:`machine_line` and :func:`package_versions` for the rows of a
run.
"""

from __future__ import annotations

import importlib.metadata
import os
import platform
import sys
from collections.abc import Iterable
from pathlib import Path


def cpu_model() -> str:
    """The CPU model from ``/proc/cpuinfo`` where there is one, else what ``platform`` says."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() in ("model name", "Model", "Hardware", "cpu model"):
                return value.strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def _memory_bytes() -> int | None:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity; the CPU count off Linux)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _load_average() -> float | None:
    try:
        return round(os.getloadavg()[0], 2)
    except (OSError, AttributeError):
        return None


def describe_machine() -> dict:
    """CPU model (from ``/proc/cpuinfo`` where there is one), logical and usable cores, memory,
    OS, the versions of Python, NumPy, SciPy and Numba with Numba's thread count, and the
    1-minute load average when the description was taken (other work skews timings).
    """
    import numba
    import numpy
    import scipy

    memory = _memory_bytes()
    return {
        "cpu_model": cpu_model(),
        "logical_cores": os.cpu_count(),
        "usable_cores": usable_cores(),
        "memory_gib": None if memory is None else round(memory / 2**30, 1),
        "os": platform.platform(),
        "python": sys.version.split()[0],
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "numba_threads": numba.config.NUMBA_NUM_THREADS,
        "load_average_1min": _load_average(),
    }


def machine_markdown(machine: dict) -> str:
    """The machine description as a Markdown bullet list."""
    return "\n".join(f"- {key.replace('_', ' ')}: {value}" for key, value in machine.items())


def machine_line() -> str:
    """Host, architecture, OS, CPU model and CPU count, in one line (the ``machine`` column)."""
    return (f"{platform.node()}: {platform.machine()}, {platform.system()} {platform.release()}, "
            f"{cpu_model()}, {os.cpu_count()} CPUs")


def package_version(module: str) -> str | None:
    """Installed version of the distribution that provides ``module``, if any."""
    try:
        return importlib.metadata.version(module)
    except importlib.metadata.PackageNotFoundError:
        pass
    for dist in importlib.metadata.packages_distributions().get(module, []):
        try:
            return importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            continue
    return None


def package_versions(modules: Iterable[str]) -> dict[str, str]:
    """Python's version and those of the installed ``modules`` (missing ones left out)."""
    versions = {m: package_version(m) for m in dict.fromkeys(modules)}
    return {"python": platform.python_version(), **{m: v for m, v in versions.items() if v}}
