"""Time ``bottom-up`` on saved target names; run as a script by ``bench bottom-up``.

``python bottom_up_timing.py ACCURACY TARGET...`` runs the paper's single bottom-up sweep
(Algorithm 1 from the free end) once on each target after a warm-up run, and prints, as JSON,
per target the CPU and wall time of the sweep, the time at which the best whole-rod eq. (7)
error first reached ``ACCURACY`` (from the objective's anytime trace), the final error and the
forward solves. It uses only what every rodbench version since the plug-in layout has
(``import_plugins``, ``get_problem``, ``run_solver`` and the solver ``registry``, whose old
name it keeps for that reason), so it times whichever rodbench the
interpreter imports: today's code or another checkout's.
"""

from __future__ import annotations

import json
import sys
import time


def _params(registry) -> dict:
    """The paper's single sweep: ``sweeps = 1`` (no checkpoints) where the solver has sweeps."""
    defaults = registry["bottom-up"].parameters
    return {"sweeps": 1, "checkpoints": 0} if "sweeps" in defaults else {}


def time_targets(accuracy: float, targets: list[str]) -> dict[str, dict]:
    """One timed sweep per target (after one untimed warm-up sweep on the first)."""
    from rodbench.benchmark.solver import registry, run_solver
    from rodbench.benchmark.suites import get_problem
    from rodbench.runner.plugins import import_plugins

    import_plugins()
    params = _params(registry)
    problems = {name: get_problem(name) for name in targets}
    run_solver("bottom-up", problems[targets[0]], params=params)  # warm-up: compile
    out = {}
    for name, problem in problems.items():
        cpu = time.process_time()
        res = run_solver("bottom-up", problem, params=params)
        cpu = time.process_time() - cpu
        reached = [p.seconds for p in res.trace if p.best_error <= accuracy]
        out[name] = {
            "n_nodes": problem.n_nodes, "dl_over_lgb": problem.dl_over_lgb,
            "cpu_s": cpu, "wall_s": res.wall_time_s,
            "wall_to_accuracy_s": reached[0] if reached else None,
            "error": float(res.score.error), "n_evals": int(res.n_evals),
        }
    return out


if __name__ == "__main__":
    print(json.dumps(time_targets(float(sys.argv[1]), sys.argv[2:])))
