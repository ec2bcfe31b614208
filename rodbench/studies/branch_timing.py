"""Time ``rodbench.solve_static`` on saved rod sets; run as a script by ``bench branch``.

``python branch_timing.py RODS.npz REPEATS`` prints, as JSON, for each set of ``RODS.npz``
(keys ``SET/K/natural`` and ``SET/K/params`` = ``(dl_over_lgb, theta0)``) the time per solve of
each repeat, after a warm-up pass. It uses only ``rodbench.solve_static``, so it times whichever
rodbench ``PYTHONPATH`` puts first: today's code or another checkout's.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np


def time_sets(path: str, repeats: int) -> dict[str, list[float]]:
    """Per-solve wall time of each repeat, per rod set."""
    from rodbench import solve_static

    data = np.load(path)
    sets: dict[str, list[tuple]] = {}
    for key in sorted(data.files, key=lambda k: (k.split("/")[0], int(k.split("/")[1]))):
        name, _, field = key.split("/")
        if field == "natural":
            ratio, theta0 = data[key[: -len("natural")] + "params"]
            sets.setdefault(name, []).append((data[key], float(ratio), float(theta0)))
    times = {}
    for name, rods in sets.items():
        for natural, ratio, theta0 in rods:
            solve_static(natural, ratio, theta0)
        calls = max(1, int(np.ceil(0.05 / _once(rods))))
        per_repeat = []
        for _ in range(repeats):
            start = time.perf_counter()
            for _ in range(calls):
                for natural, ratio, theta0 in rods:
                    solve_static(natural, ratio, theta0)
            per_repeat.append((time.perf_counter() - start) / (calls * len(rods)))
        times[name] = per_repeat
    return times


def _once(rods: list[tuple]) -> float:
    from rodbench import solve_static

    start = time.perf_counter()
    for natural, ratio, theta0 in rods:
        solve_static(natural, ratio, theta0)
    return max(time.perf_counter() - start, 1e-9)


if __name__ == "__main__":
    print(json.dumps(time_sets(sys.argv[1], int(sys.argv[2]))))
