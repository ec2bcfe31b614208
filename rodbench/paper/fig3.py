"""Paper Fig. 3: the error of a random guess as its first n angles are made true.

For three random smooth rods with the paper's sizes and dl/L_gb (N = 33, 62, 94; 0.1639,
0.1427, 0.0799: instances ``random-smooth/fig3-n*``), a random guess of the N - 2 natural
turning angles, uniform in ``[-pi/5, pi/5]`` (paper section 3.1), has its first n angles
replaced by the true ones, n = 0..N-2, and the eq. (7) error of its deformed shape against
the target is computed. The paper's point: the error does not fall monotonically with n.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from rodbench.benchmark.problem import Problem
from rodbench.model.geometry import edge_angles, turning_to_xy
from rodbench.model.inextensible import solve_static_batch
from rodbench.model.metrics import error_eq7
from rodbench.paper._plot import FigureResult, save

CASES = ("random-smooth/fig3-n33", "random-smooth/fig3-n62", "random-smooth/fig3-n94")
GUESS_BOUND = np.pi / 5
GUESS_SEED = 3


@dataclass(frozen=True)
class Replacement:
    """Errors of the partly true guesses of one case."""

    problem: Problem
    guess: np.ndarray
    errors: np.ndarray
    """Shape (N-1,): ``errors[n]`` with the first n angles true."""
    ok: np.ndarray
    """Whether each forward solve ended at a converged, stable equilibrium."""

    @property
    def increases(self) -> int:
        """How many times the error rises when one more angle is made true."""
        return int(np.sum(np.diff(self.errors) > 0))


def replacement_errors(problem: Problem, rng: np.random.Generator) -> Replacement:
    """Errors (eq. 7) of a random guess with its first n angles replaced by the true ones."""
    m = problem.natural.size
    guess = rng.uniform(-GUESS_BOUND, GUESS_BOUND, m)
    rows = np.tile(guess, (m + 1, 1))
    for n in range(1, m + 1):
        rows[n, :n] = problem.natural[:n]
    eqs = solve_static_batch(rows, problem.dl_over_lgb, problem.theta0)
    errors = np.array([error_eq7(eq.xy + problem.target[0], problem.target) for eq in eqs])
    return Replacement(problem, guess, errors, np.array([eq.ok for eq in eqs]))


def compute(cases=CASES) -> list[Replacement]:
    from rodbench.benchmark.suites import get_problem

    rng = np.random.default_rng(GUESS_SEED)
    return [replacement_errors(get_problem(name), rng) for name in cases]


def plot(results: list[Replacement]) -> Figure:
    fig = Figure(figsize=(4.2 * len(results), 10), layout="constrained")
    axes = fig.subplots(3, len(results), squeeze=False)
    for k, r in enumerate(results):
        p, label = r.problem, "ABC"[k]
        natural = turning_to_xy(p.natural, p.theta0)
        a1, a2, a3 = axes[:, k]
        a1.plot(*natural.T, "-", color="0.5", label="true undeformed")
        a1.plot(*p.target.T, "-", color="tab:blue", label="true deformed")
        a1.set_aspect("equal", adjustable="datalim")
        a1.set(title=f"({label}1) N = {p.n_nodes}, dl/L_gb = {p.dl_over_lgb:.4f}",
               xlabel="x / dl", ylabel="y / dl")
        a1.legend(fontsize=7)
        edges = np.arange(p.n_nodes - 1)
        a2.plot(edges, edge_angles(p.natural, p.theta0), "-", color="0.5", label="undeformed")
        a2.plot(edges, edge_angles(p.target_turning, p.theta0), "-", color="tab:blue",
                label="deformed")
        a2.set(title=f"({label}2) orientation angles", xlabel="edge i", ylabel="theta_i (rad)")
        a2.legend(fontsize=7)
        n = np.arange(r.errors.size)
        a3.semilogy(n[:-1], r.errors[:-1], ".-", color="tab:red", ms=3)
        rises = np.flatnonzero(np.diff(r.errors) > 0) + 1
        a3.semilogy(rises[rises < n[-1]], r.errors[rises[rises < n[-1]]], "o", mfc="none",
                    color="k", ms=5, label=f"error rises ({r.increases} times)")
        a3.set(title=f"({label}3) error with the first n angles true", xlabel="n",
               ylabel="e (eq. 7)")
        a3.legend(fontsize=7)
    return fig


def summary(results: list[Replacement]) -> str:
    worse = [str(r.problem.n_nodes) for r in results if r.errors[1:-1].max() > r.errors[0]]
    worse_text = (f"for N = {', '.join(worse)} some partly true guesses are even worse than "
                  "the fully random one" if worse else "no partly true guess is worse than the "
                  "fully random one, but the decrease is far from steady")
    rows = "\n".join(
        f"| {r.problem.n_nodes} | {r.problem.dl_over_lgb:.4f} | {r.errors[0]:.3g} | "
        f"{r.errors[1:-1].max():.3g} | {r.increases} of {r.errors.size - 1} | "
        f"{int(np.sum(~r.ok))} |"
        for r in results
    )
    return f"""## Fig. 3: error of a random guess as its first n angles are made true

![fig3](fig3.png)

Random smooth rods with the paper's N and dl/L_gb (`random-smooth/fig3-n*`, our own random
shapes), a random guess uniform in [-pi/5, pi/5], its first n angles replaced by the true
ones (n = 0..N-2):

| N | dl/L_gb | e(0) | largest e(n), 0 < n < N-2 | steps where e rises | unstable solves |
|---|---|---|---|---|---|
{rows}

Paper: "the deviation does not change monotonically as the number of unknown variables
decreases". Ours agrees: in every case the error rises at many steps ({worse_text});
it reaches 0 only at n = N-2. The paper gives no numbers and its curves are other random
draws, so only this qualitative behaviour compares.
"""


def make(out_dir: Path) -> FigureResult:
    results = compute()
    files = save(plot(results), out_dir, "fig3")
    numbers = {"increases": [r.increases for r in results],
               "errors": [r.errors.tolist() for r in results]}
    return FigureResult("fig3", files, summary(results), numbers)
