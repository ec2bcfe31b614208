"""``bench stability``: a stress sweep of :func:`rodbench.solve_static` with an independent check.

Random cases: ``dl / L_gb`` log-uniform in [1e-3, 1], ``N`` log-uniform (rounded) in [3, 1001],
clamp angle uniform in (-pi, pi), and natural shapes of four kinds: smooth (cubic spline
curvature through 2-8 random knots, total turning up to 4 pi, at most 2.5 rad per node),
straight, rough (independent turning angles up to +-a, a log-uniform in [0.01, 2.5]) and
extreme (independent, up to +-3 rad). Each result is sorted into

- ``ok``: reported converged and stable, and the independent check agrees;
- ``not_converged`` / ``unstable``: flagged by the solver itself;
- ``silent``: reported converged and stable, but the independent check refutes it.

The independent check does not use the Numba kernels. It recomputes, in plain NumPy from the
reported deformed turning angles, the gradient of

    E = sum 1/2 (kappa - kappabar)^2 + gamma sum_k w_k y_k,
    kappa = 2 tan(dth / 2),  gamma = (dl / L_gb)^3 / 2,

(docs/physics.md, sections 2-3) and requires ``max |dE/dtheta| <= RESIDUAL_TOL (1 + max |tau| +
gamma W_0)``, the residual relative to the moment scale. Its Hessian comes from complex-step
differentiation of that gradient (exact to round-off, no step-size trade-off): dense, with
:func:`numpy.linalg.eigvalsh`, for ``N <= DENSE_MAX_NODES``; above that, from three
complex-step probes of the tridiagonal band, with :func:`scipy.linalg.eigvalsh_tridiagonal`.
The smallest eigenvalue must not be below ``-EIG_TOL`` times the largest in magnitude.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.linalg import eigvalsh_tridiagonal

from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.geometry import edge_angles
from rodbench.model.inextensible import solve_static_batch
from rodbench.model.parameters import gravity_weight
from rodbench.studies import SampledRod, fmt_time, markdown_table, spline_turning, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

RESIDUAL_TOL = 1e-8
"""Largest independent gradient, relative to the moment scale, accepted as an equilibrium
(the solver converges to 1e-11 of the same scale)."""
EIG_TOL = 1e-10
"""Smallest Hessian eigenvalue over the largest in magnitude below ``-EIG_TOL`` refutes
stability."""
MARGINAL = 1e-9
"""Stable results with a relative smallest eigenvalue below this are counted as marginal."""
DENSE_MAX_NODES = 300
"""Largest N checked with the dense Hessian; above it the tridiagonal band is probed."""
XY_TOL = 1e-9
"""Largest node distance (units of dl, per node) between reported and recomputed positions."""
STEP = 1e-20
"""Complex step."""
MAX_NODES = 1001
LOG_RATIO_RANGE = (-3.0, 0.0)
KINDS = ("smooth", "straight", "rough", "extreme")
KIND_P = (0.55, 0.10, 0.30, 0.05)
SMOOTH_MAX_TURN = 2.5
EXTREME_TURN = 3.0


@dataclass(frozen=True)
class RandomRod(SampledRod):
    """One random rod of the study: a sampled rod with its index and kind."""

    index: int
    kind: str


def draw_case(rng: np.random.Generator, index: int, max_nodes: int = MAX_NODES) -> RandomRod:
    """One random case (see the module docstring for the distribution)."""
    n = int(np.clip(round(math.exp(rng.uniform(math.log(3), math.log(max_nodes)))), 3,
                    max_nodes))
    ratio = float(10.0 ** rng.uniform(*LOG_RATIO_RANGE))
    theta0 = float(rng.uniform(-math.pi, math.pi))
    kind = str(rng.choice(KINDS, p=KIND_P))
    if kind == "smooth":
        turning = spline_turning(rng.standard_normal(int(rng.integers(2, 9))), n,
                                 rng.uniform(0.0, 4.0 * math.pi))
        peak = np.abs(turning).max()
        if peak > SMOOTH_MAX_TURN:
            turning *= SMOOTH_MAX_TURN / peak
    elif kind == "straight":
        turning = np.zeros(n - 2)
    elif kind == "rough":
        amplitude = 10.0 ** rng.uniform(-2.0, math.log10(SMOOTH_MAX_TURN))
        turning = rng.uniform(-amplitude, amplitude, n - 2)
    else:
        turning = rng.uniform(-EXTREME_TURN, EXTREME_TURN, n - 2)
    return RandomRod(turning, ratio, theta0, index=index, kind=kind)


def weights_beyond(n_nodes: int) -> np.ndarray:
    """``W_j`` for ``j = 0..N-2``: nodes ``j+1..N-2`` weigh 1, the free end ``N-1`` weighs 1/2."""
    return (n_nodes - 2 - np.arange(n_nodes - 1)) + 0.5


def numpy_energy(theta: np.ndarray, kappabar: np.ndarray, gamma: float) -> float:
    """The energy in units of ``EI / dl`` at edge angles ``theta`` (shape (N-1,)), plain NumPy."""
    kappa = 2.0 * np.tan(0.5 * np.diff(theta))
    heights = np.concatenate(([0.0], np.cumsum(np.sin(theta))))  # y_k, k = 0..N-1
    w = np.ones(theta.size + 1)
    w[0] = 0.0  # the clamped node does not move
    w[-1] = 0.5
    return float(0.5 * np.sum((kappa - kappabar) ** 2) + gamma * np.dot(w, heights))


def numpy_gradient(
    theta: np.ndarray, kappabar: np.ndarray, gamma: float
) -> tuple[np.ndarray, np.ndarray]:
    """``dE/dtheta_j`` for ``j = 1..N-2`` and the moments ``tau_i``, plain NumPy.

    ``theta`` has shape (..., N-1) and may be complex (for complex-step derivatives).
    ``dE/dtheta_j = tau_j - tau_{j+1} + gamma W_j cos(theta_j)``, ``tau_{N-1} = 0``,
    ``tau_i = (kappa_i - kappabar_i) (1 + kappa_i^2 / 4)`` (``d kappa / d dth``).
    """
    kappa = 2.0 * np.tan(0.5 * (theta[..., 1:] - theta[..., :-1]))
    tau = (kappa - kappabar) * (1.0 + 0.25 * kappa * kappa)
    tau_next = np.zeros_like(tau)
    tau_next[..., :-1] = tau[..., 1:]
    w = weights_beyond(theta.shape[-1] + 1)[1:]
    return tau - tau_next + gamma * w * np.cos(theta[..., 1:]), tau


def _smallest_eigenvalue(theta: np.ndarray, kappabar: np.ndarray, gamma: float) -> dict:
    """Smallest Hessian eigenvalue over the largest in magnitude, by complex step."""
    m = theta.size - 1
    if m + 2 <= DENSE_MAX_NODES:
        probe = np.tile(theta.astype(complex), (m, 1))
        probe[np.arange(m), np.arange(1, m + 1)] += 1j * STEP
        hess = numpy_gradient(probe, kappabar, gamma)[0].imag / STEP  # row j: d grad / d th_j+1
        scale = max(np.abs(hess).max(), 1e-300)
        asym = float(np.abs(hess - hess.T).max() / scale)
        eig = np.linalg.eigvalsh(0.5 * (hess + hess.T))
        lo, hi = float(eig[0]), float(np.abs(eig).max())
        method = "dense"
    else:
        columns = []
        for c in range(3):
            probe = theta.astype(complex)
            probe[1 + np.arange(c, m, 3)] += 1j * STEP
            columns.append(numpy_gradient(probe, kappabar, gamma)[0].imag / STEP)
        rows = np.arange(m)
        diag = np.choose(rows % 3, columns)
        upper = np.choose((rows[:-1] + 1) % 3, [col[:-1] for col in columns])
        lower = np.choose(rows[:-1] % 3, [col[1:] for col in columns])
        scale = max(np.abs(diag).max(), np.abs(upper).max(initial=0.0), 1e-300)
        asym = float(np.abs(upper - lower).max(initial=0.0) / scale)
        off = 0.5 * (upper + lower)
        lo = float(eigvalsh_tridiagonal(diag, off, select="i", select_range=(0, 0))[0])
        top = float(eigvalsh_tridiagonal(diag, off, select="i", select_range=(m - 1, m - 1))[0])
        hi = max(abs(lo), abs(top))
        method = "tridiagonal"
    return {"eig_min_rel": lo / max(hi, 1e-300), "asymmetry": asym, "hessian": method}


def independent_check(case: RandomRod, turning: np.ndarray, xy: np.ndarray) -> dict:
    """Check a reported equilibrium without the solver's kernels.

    Parameters
    ----------
    case : RandomRod
        The natural shape, ``dl / L_gb`` and clamp angle that were solved.
    turning, xy : ndarray
        The reported deformed turning angles (N-2,) and node positions (N, 2), units of dl.

    Returns
    -------
    dict
        ``residual`` (relative to ``1 + max|tau| + gamma W_0``), ``residual_load`` (relative
        to ``max|tau| + gamma W_0`` alone), ``eig_min_rel``, ``asymmetry``, ``hessian``,
        ``xy_error``, ``turning_ok`` and ``refuted`` with the ``reasons``.
    """
    n = case.n_nodes
    turning = np.asarray(turning, dtype=float)
    theta = edge_angles(turning, case.theta0)
    kappabar = 2.0 * np.tan(0.5 * case.natural)
    gamma = gravity_weight(case.dl_over_lgb)
    turning_ok = bool(np.all(np.isfinite(turning)) and np.all(np.abs(turning) < math.pi))
    reasons = []
    if not turning_ok:
        reasons.append("a deformed turning angle is not in (-pi, pi)")
        return {"residual": math.inf, "residual_load": math.inf, "eig_min_rel": -math.inf,
                "asymmetry": math.nan, "hessian": "", "xy_error": math.nan,
                "turning_ok": False, "refuted": True, "reasons": reasons}
    grad, tau = numpy_gradient(theta, kappabar, gamma)
    load = gamma * (n - 1.5)
    gmax = float(np.abs(grad).max())
    residual = gmax / (1.0 + np.abs(tau).max() + load)
    residual_load = gmax / max(np.abs(tau).max() + load, 1e-300)
    eig = _smallest_eigenvalue(theta, kappabar, gamma)
    recomputed = np.zeros((n, 2))
    recomputed[1:, 0] = np.cumsum(np.cos(theta))
    recomputed[1:, 1] = np.cumsum(np.sin(theta))
    xy_error = float(np.hypot(*(np.asarray(xy) - recomputed).T).max())
    if not residual <= RESIDUAL_TOL:
        reasons.append(f"independent residual {residual:.3g} > {RESIDUAL_TOL:g}")
    if not eig["eig_min_rel"] >= -EIG_TOL:
        reasons.append(f"smallest Hessian eigenvalue {eig['eig_min_rel']:.3g} < 0")
    if not xy_error <= XY_TOL * n:
        reasons.append(f"positions differ from the turning angles by {xy_error:.3g} dl")
    return {"residual": float(residual), "residual_load": float(residual_load), **eig,
            "xy_error": xy_error, "turning_ok": True, "refuted": bool(reasons),
            "reasons": reasons}


def _case_record(case: RandomRod, eq, check: dict | None) -> dict:
    record = {
        "index": case.index, "kind": case.kind, "n_nodes": case.n_nodes,
        "dl_over_lgb": case.dl_over_lgb, "length_over_lgb": case.dl_over_lgb * (case.n_nodes - 1),
        "theta0": case.theta0, "converged": eq.converged, "stable": eq.stable,
        "iterations": eq.iterations, "continuation_steps": eq.info["continuation_steps"],
        "solver_residual": eq.residual, "smallest_pivot": eq.info["smallest_pivot"],
    }
    if check is not None:
        record.update({k: check[k] for k in ("residual", "residual_load", "eig_min_rel",
                                             "hessian", "xy_error", "reasons")})
    return record


def _length_bin(length_over_lgb: float) -> str:
    for edge, label in ((0.1, "< 0.1"), (1.0, "0.1 - 1"), (10.0, "1 - 10"), (100.0, "10 - 100")):
        if length_over_lgb < edge:
            return label
    return ">= 100"


def run_stability(
    samples: int = 10000, *, seed: int = 0, quick: bool = False, out: str | None = None
) -> dict:
    """Run the stress sweep; write ``stability.md``, ``stability.json`` under ``out``.

    Parameters
    ----------
    samples : int
        Number of random cases (``quick`` caps it at 200).
    seed : int
        Seed of :func:`numpy.random.default_rng`; case ``i`` is the ``i``-th draw.
    quick : bool
        A run of seconds, for tests.
    out : str, optional
        Report folder; no files when None. Silent failures also get their natural turning
        angles saved as ``stability_failures/case_INDEX.npy`` there.

    Returns
    -------
    dict
        The report (as in ``stability.json``), with ``markdown`` holding the text.
    """
    start = time.perf_counter()
    samples = min(samples, 200) if quick else samples
    rng = np.random.default_rng(seed)
    cases = [draw_case(rng, i) for i in range(samples)]
    by_n: dict[int, list[RandomRod]] = {}
    for case in cases:
        by_n.setdefault(case.n_nodes, []).append(case)
    solve_static_batch(np.zeros((2, 1)), 0.1)  # compile before timing
    results = {}
    solve_s = 0.0
    for n, group in sorted(by_n.items()):
        natural = np.array([c.natural for c in group]).reshape(len(group), n - 2)
        ratios = np.array([c.dl_over_lgb for c in group])
        clamps = np.array([c.theta0 for c in group])
        t0 = time.perf_counter()
        eqs = solve_static_batch(natural, ratios, clamps)
        solve_s += time.perf_counter() - t0
        results.update({c.index: e for c, e in zip(group, eqs, strict=True)})
    t0 = time.perf_counter()
    records = []
    for case in cases:
        eq = results[case.index]
        check = independent_check(case, eq.turning, eq.xy)
        if eq.ok:
            category = "silent" if check["refuted"] else "ok"
        else:
            category = "not_converged" if not eq.converged else "unstable"
        record = _case_record(case, eq, check)
        record["category"] = category
        record["flag_refuted"] = (not eq.ok) and check["refuted"]
        records.append(record)
    check_s = time.perf_counter() - t0
    data = _summarise(records, cases, samples, seed, quick, solve_s, check_s)
    data["wall_s"] = time.perf_counter() - start
    data["markdown"] = stability_markdown(data)
    if out is not None:
        silent = [r for r in records if r["category"] == "silent"]
        if silent:
            folder = Path(out) / "stability_failures"
            folder.mkdir(parents=True, exist_ok=True)
            for r in silent:
                path = folder / f"case_{r['index']}.npy"
                np.save(path, cases[r["index"]].natural)
                r["natural_file"] = str(path)
        report = {k: v for k, v in data.items() if k != "markdown"}
        data["files"] = [str(p) for p in write_study(out, "stability", report, data["markdown"])]
    return data


def _summarise(records, cases, samples, seed, quick, solve_s, check_s) -> dict:
    counts = {k: sum(r["category"] == k for r in records)
              for k in ("ok", "not_converged", "unstable", "silent")}
    counts["flagged"] = counts["not_converged"] + counts["unstable"]
    counts["flagged_but_check_passes"] = sum(
        r["category"] in ("not_converged", "unstable") and not r["flag_refuted"] for r in records
    )
    reported_ok = [r for r in records if r["category"] in ("ok", "silent")]
    counts["marginal"] = sum(r["eig_min_rel"] < MARGINAL for r in reported_ok)
    counts["dense_hessian"] = sum(r["hessian"] == "dense" for r in records)
    by_kind = {kind: {cat: sum(r["kind"] == kind and r["category"] == cat for r in records)
                      for cat in ("ok", "not_converged", "unstable", "silent")}
               for kind in KINDS}
    bins = ("< 0.1", "0.1 - 1", "1 - 10", "10 - 100", ">= 100")
    by_length = {b: {cat: sum(_length_bin(r["length_over_lgb"]) == b and r["category"] == cat
                              for r in records)
                     for cat in ("ok", "not_converged", "unstable", "silent")} for b in bins}

    def worst(key, reverse):
        pool = sorted(reported_ok, key=lambda r: r[key], reverse=reverse)
        return pool[:5]

    flagged = [r for r in records if r["category"] in ("not_converged", "unstable")]
    for r in records:
        if r["category"] == "silent":
            r["natural"] = cases[r["index"]].natural.tolist()
    return {
        "benchmark": "stability",
        "quick": quick,
        "samples": samples,
        "seed": seed,
        "distribution": {
            "dl_over_lgb": "log-uniform in [1e-3, 1]",
            "n_nodes": f"round(exp(uniform(log 3, log {MAX_NODES})))",
            "theta0": "uniform in (-pi, pi)",
            "kinds": dict(zip(KINDS, KIND_P, strict=True)),
        },
        "tolerances": {"residual": RESIDUAL_TOL, "eig_min_rel": -EIG_TOL,
                       "marginal_eig": MARGINAL, "xy_per_node": XY_TOL,
                       "dense_max_nodes": DENSE_MAX_NODES},
        "counts": counts,
        "by_kind": by_kind,
        "by_length_over_lgb": by_length,
        "solve_s": solve_s,
        "check_s": check_s,
        "iterations_max": max(r["iterations"] for r in records),
        "continuation_steps_max": max(r["continuation_steps"] for r in records),
        "worst_residual": worst("residual", True),
        "worst_eig": worst("eig_min_rel", False),
        "silent_failures": [r for r in records if r["category"] == "silent"],
        "flagged": flagged,
        "machine": describe_machine(),
    }


def _row(r: dict) -> list:
    return [r["index"], r["kind"], r["n_nodes"], f"{r['dl_over_lgb']:.3g}",
            f"{r['length_over_lgb']:.3g}", f"{r['theta0']:.3f}", f"{r['residual']:.2e}",
            f"{r['eig_min_rel']:.2e}", r["iterations"], r["continuation_steps"]]


HEAD = ["case", "kind", "N", "dl/L_gb", "L/L_gb", "theta0", "indep. residual", "eig min / max",
        "iters", "cont. steps"]


def stability_markdown(data: dict) -> str:
    """The stability report as Markdown (also what the command prints)."""
    c = data["counts"]
    n = data["samples"]
    lines = [
        "# rodbench stability sweep" + (" (--quick)" if data["quick"] else ""),
        "",
        f"{n} random cases (seed {data['seed']}): dl/L_gb log-uniform in [1e-3, 1], N "
        f"log-uniform in [3, {MAX_NODES}], theta0 uniform, natural shapes "
        + ", ".join(f"{k} {p:.0%}" for k, p in data["distribution"]["kinds"].items())
        + f". Independent check: NumPy gradient residual <= {RESIDUAL_TOL:g} of the moment "
        f"scale; complex-step Hessian (dense for N <= {DENSE_MAX_NODES}, "
        f"{c['dense_hessian']} cases; tridiagonal above), smallest eigenvalue >= "
        f"-{EIG_TOL:g} of the largest.",
        "",
        markdown_table(
            ["outcome", "cases", "share"],
            [[label, c[key], f"{c[key] / n:.2%}"] for label, key in (
                ("converged and stable, verified", "ok"),
                ("flagged: not converged", "not_converged"),
                ("flagged: converged, unstable", "unstable"),
                ("SILENT FAILURES (reported ok, refuted)", "silent"),
            )],
        ),
        "",
        f"Flagged cases that the independent check would have accepted: "
        f"{c['flagged_but_check_passes']} of {c['flagged']}. Reported-ok cases with a relative "
        f"smallest eigenvalue below {MARGINAL:g} (marginal): {c['marginal']}.",
        "",
        f"Time: solve {data['solve_s']:.2f} s ({fmt_time(data['solve_s'] / n)} per case, "
        f"solve_static_batch grouped by N on {data['machine']['numba_threads']} threads), "
        f"independent check {data['check_s']:.2f} s, wall {data['wall_s']:.1f} s. Most Newton "
        f"iterations {data['iterations_max']}, most continuation steps "
        f"{data['continuation_steps_max']}.",
        "",
        "## By natural-shape kind",
        "",
        markdown_table(["kind", "ok", "not converged", "unstable", "silent"],
                       [[k, *v.values()] for k, v in data["by_kind"].items()]),
        "",
        "## By L/L_gb",
        "",
        markdown_table(["L/L_gb", "ok", "not converged", "unstable", "silent"],
                       [[k, *v.values()] for k, v in data["by_length_over_lgb"].items()]),
        "",
        "## Worst reported-ok cases: largest independent residual",
        "",
        markdown_table(HEAD, [_row(r) for r in data["worst_residual"]]),
        "",
        "## Worst reported-ok cases: smallest Hessian eigenvalue",
        "",
        markdown_table(HEAD, [_row(r) for r in data["worst_eig"]]),
        "",
    ]
    if data["silent_failures"]:
        lines += ["## Silent failures", "",
                  markdown_table(HEAD, [_row(r) for r in data["silent_failures"]]), "",
                  "Natural turning angles: in stability.json and stability_failures/.", ""]
    if data["flagged"]:
        lines += ["## Flagged cases (first 20)", "",
                  markdown_table(HEAD, [_row(r) for r in data["flagged"][:20]]), ""]
    lines += ["## Machine", "", machine_markdown(data["machine"])]
    return "\n".join(lines)


STUDY = Study(
    name="stability",
    help="stress sweep of solve_static against an independent check",
    description="Solve random natural shapes over dl/L_gb in [1e-3, 1] and N in [3, 1001] "
    "and count converged-stable, flagged, and silent failures (reported ok but refuted "
    "by a plain-NumPy gradient and Hessian check).",
    run=run_stability,
    options=(
        Option("--samples", "random cases (default 10000)", type=argument_type(1),
               default=10000, metavar="S"),
        Option("--seed", "random seed (default 0)", type=int, default=0),
    ),
)
"""``rodbench bench stability``."""
