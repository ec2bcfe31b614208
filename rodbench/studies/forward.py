"""``bench forward``: speed of the forward models on the benchmark cantilever and random shapes.

Rows, all for the rod of :data:`rodbench.studies.CANTILEVER` (the same physical rod at every N,
so ``dl / L_gb = (L / L_gb) / (N - 1)``):

- :func:`rodbench.solve_static` per solve at N = 31, 101, 301, 1001 on the straight cantilever
  and on random smooth natural shapes (one set of spline knots per shape, the same curve at
  every N), with Newton iteration counts and, for the cantilever, the tip's distance from the
  continuum elastica;
- soft rods: :func:`rodbench.solve_static` against :func:`full_load_newton` (a yardstick, not
  for users: the same energy, no branch control) at L/L_gb = 1 to 50, N = 101 and 1001;
- the batch throughput of :func:`rodbench.solve_static_batch` with all Numba threads and with one;
- :func:`rodbench.model.der.simulate_der` (the paper's dynamic model) on the cantilever, if present;
- with ``peers``: PyElastica relaxing the same cantilever (:mod:`rodbench.studies.peers`).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numba
import numpy as np

from rodbench.machine import describe_machine, machine_markdown, package_version
from rodbench.model import _inextensible_kernels as kernels
from rodbench.model.elastica import cantilever_elastica
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inextensible import (
    MAX_ITER,
    STABLE_TOL,
    TOL,
    solve_static,
    solve_static_batch,
)
from rodbench.model.parameters import gravity_weight
from rodbench.studies import (
    CANTILEVER,
    SOFT_AMPLITUDE,
    TOTAL_TURNING,
    Cantilever,
    alternate_times,
    fmt_time,
    markdown_table,
    per_call_time,
    random_knots,
    soft_natural,
    spline_turning,
    write_study,
)
from rodbench.studies.forward_scenes import run_scenes
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type, check_scalar, check_turning

NODES = (31, 101, 301, 1001)
"""Node counts of the per-solve timings."""
RANDOM_SHAPES = 10
"""Random smooth natural shapes timed at each N."""
BATCH_NODES = 101
BATCH_SHAPES = 2000
DER_NODES = (61, 101)
PEER_NODES = 61
SEED = 0
SOFT_LENGTHS = (1.0, 2.5, 5.0, 10.0, 20.0, 50.0)
"""L/L_gb of the soft-rod rows."""
SOFT_NODES = (101, 1001)
"""N of the soft-rod rows."""
YARDSTICK_MAX_ITER = 20 * MAX_ITER
"""Newton iterations allowed to :func:`full_load_newton` (very soft rods take hundreds)."""


def full_load_newton(natural_turning: np.ndarray, dl_over_lgb: float,
                     theta0: float = 0.0) -> Equilibrium:
    """A yardstick for timings, not for users: a damped Newton at full load from the natural
    shape, with :func:`rodbench.solve_static`'s energy (docs/physics.md, section 3), input
    checks and result, and no branch control.

    It may land on another equilibrium than the slowly-loaded branch (docs/physics.md,
    section 7): it is the price of one solve without that promise, as rodbench 0.1 paid it.
    """
    natural = check_turning(natural_turning, 1)
    gamma = gravity_weight(dl_over_lgb)
    theta0 = check_scalar("theta0", theta0, False)
    turning = np.empty(natural.size)
    xy = np.empty((natural.size + 2, 2))
    ok, its, residual, pivot = kernels.full_load_newton(natural, theta0, gamma, TOL,
                                                        YARDSTICK_MAX_ITER, turning, xy)
    return Equilibrium(turning, xy, bool(ok), bool(ok) and pivot > STABLE_TOL, int(its),
                       float(residual), theta0, False, None, {})


def _soft_rows(repeats: int, min_time: float, lengths, nodes) -> list[dict]:
    """solve_static and the yardstick on each rod, called in turn
    (:func:`rodbench.studies.alternate_times`)."""
    rows = []
    for n in nodes:
        natural = soft_natural(n)
        for length in lengths:
            ratio = length / (n - 1)
            t_a, t_b = alternate_times(lambda s=natural, r=ratio: solve_static(s, r),
                                  lambda s=natural, r=ratio: full_load_newton(s, r),
                                  repeats, min_time)
            eq, ref = solve_static(natural, ratio), full_load_newton(natural, ratio)
            rows.append({
                "n_nodes": n, "length_over_lgb": length, "dl_over_lgb": ratio,
                "time_solve_static_s": float(np.median(t_a)),
                "time_full_load_newton_s": float(np.median(t_b)),
                "ratio": float(np.median(np.array(t_a) / np.array(t_b))),
                "continuation_steps": eq.info["continuation_steps"],
                "iterations": eq.iterations, "full_load_newton_iterations": ref.iterations,
                "certified": eq.info["branch_certificate"] > 0.0, "ok": eq.ok,
                "fold": eq.fold, "full_load_newton_ok": ref.ok,
                "same_shape": bool(np.abs(eq.xy - ref.xy).max() / (n - 1) <= 1e-6),
            })
    return rows


def _tip_error(xy: np.ndarray, tip: np.ndarray) -> float:
    """Distance of the discrete tip (``xy`` in units of ``dl``) from ``tip``, in units of L."""
    n_edges = xy.shape[0] - 1
    return float(np.hypot(*(xy[-1] / n_edges - tip)))


def _static_rows(rod: Cantilever, nodes, repeats, min_time, n_random, tip) -> tuple[list, list]:
    rng = np.random.default_rng(SEED)
    knots = [random_knots(rng) for _ in range(n_random)]
    cantilever, random = [], []
    for n in nodes:
        ratio = rod.dl_over_lgb(n)
        straight = np.zeros(n - 2)
        t, _ = per_call_time(lambda s=straight, r=ratio: solve_static(s, r), repeats, min_time)
        eq = solve_static(straight, ratio)
        cantilever.append({
            "n_nodes": n, "dl_over_lgb": ratio, "time_s": t, "iterations": eq.iterations,
            "continuation_steps": eq.info["continuation_steps"], "ok": eq.ok,
            "tip_error_over_L": _tip_error(eq.xy, tip),
        })
        shapes = [spline_turning(k, n, TOTAL_TURNING) for k in knots]

        def solve_all(shapes=shapes, ratio=ratio) -> list:
            return [solve_static(s, ratio) for s in shapes]

        t, _ = per_call_time(solve_all, repeats, min_time)
        eqs = solve_all()
        its = [e.iterations for e in eqs]
        random.append({
            "n_nodes": n, "dl_over_lgb": ratio, "shapes": len(shapes), "time_s": t / len(shapes),
            "iterations_mean": float(np.mean(its)), "iterations_max": int(max(its)),
            "continuation_used": sum(e.info["continuation_steps"] > 0 for e in eqs),
            "all_ok": all(e.ok for e in eqs),
        })
    return cantilever, random


def _ratio(rows: list, big: int, small: int) -> float | None:
    times = {r["n_nodes"]: r["time_s"] for r in rows}
    if big in times and small in times:
        return times[big] / times[small]
    return None


def _batch(rod: Cantilever, n_shapes: int, repeats: int, min_time: float) -> dict:
    rng = np.random.default_rng(SEED + 1)
    natural = np.array([spline_turning(random_knots(rng), BATCH_NODES, TOTAL_TURNING)
                        for _ in range(n_shapes)])
    ratio = rod.dl_over_lgb(BATCH_NODES)
    threads = numba.config.NUMBA_NUM_THREADS
    before = numba.get_num_threads()
    times = {}
    try:
        for label, count in (("all", threads), ("one", 1)):
            numba.set_num_threads(count)
            times[label], _ = per_call_time(
                lambda: solve_static_batch(natural, ratio), repeats, min_time
            )
    finally:
        numba.set_num_threads(before)
    eqs = solve_static_batch(natural, ratio)
    return {
        "n_nodes": BATCH_NODES, "shapes": n_shapes, "dl_over_lgb": ratio, "threads": threads,
        "time_all_s": times["all"], "time_one_s": times["one"],
        "throughput_all_per_s": n_shapes / times["all"],
        "throughput_one_per_s": n_shapes / times["one"],
        "speedup": times["one"] / times["all"], "all_ok": all(e.ok for e in eqs),
    }


def _load_der() -> tuple[Callable | None, str]:
    try:
        from rodbench.model.der import simulate_der
    except ImportError as exc:
        return None, f"rodbench.model.der.simulate_der is not available ({exc}); DER rows skipped"
    return simulate_der, ""


def _der(rod: Cantilever, nodes, repeats: int, tip) -> dict:
    simulate_der, note = _load_der()
    if simulate_der is None:
        return {"available": False, "note": note, "rows": []}
    rows = []
    for n in nodes:
        ratio, r_dl, straight = rod.dl_over_lgb(n), rod.radius_over_dl(n), np.zeros(n - 2)

        def relax(straight=straight, ratio=ratio, r_dl=r_dl):
            return simulate_der(straight, ratio, 0.0, radius_over_dl=r_dl)

        t, _ = per_call_time(relax, repeats, 0.0)
        eq = relax()
        rows.append({
            "n_nodes": n, "dl_over_lgb": ratio, "radius_over_dl": r_dl, "time_s": t,
            "iterations": eq.iterations, "ok": eq.ok, "tip_error_over_L": _tip_error(eq.xy, tip),
        })
    return {"available": True, "note": "", "rows": rows}


def _peers(rod: Cantilever, repeats: int, min_time: float, tip, quick: bool) -> dict:
    from rodbench.studies import peers

    if peers.load_pyelastica() is None:
        return {"requested": True, "available": False, "note": peers.INSTALL_HINT}
    import elastica

    compile_s = peers.warm_up(rod, PEER_NODES - 1)
    limits = {"max_steps": 2000, "check_every": 1000} if quick else {}
    pe = peers.relax_cantilever(rod, PEER_NODES - 1, **limits)
    ratio, straight = rod.dl_over_lgb(PEER_NODES), np.zeros(PEER_NODES - 2)
    t, _ = per_call_time(lambda: solve_static(straight, ratio), repeats, min_time)
    eq = solve_static(straight, ratio)
    pe_error = float(np.hypot(*(np.array(pe["tip_over_L"]) - tip)))
    note = "" if pe["at_rest"] else (
        f"PyElastica stopped after {pe['steps']} steps before the tip came to rest"
        + (" (--quick)" if quick else "")
    )
    return {
        "requested": True, "available": True, "note": note,
        "pyelastica_version": (
            getattr(elastica, "__version__", None) or package_version("pyelastica")
        ),
        "n_nodes": PEER_NODES, "pyelastica_compile_s": compile_s, "pyelastica": pe,
        "rodbench_time_s": t, "rodbench_iterations": eq.iterations,
        "rodbench_tip_over_L": (eq.xy[-1] / (PEER_NODES - 1)).tolist(),
        "rodbench_tip_error_over_L": _tip_error(eq.xy, tip),
        "pyelastica_tip_error_over_L": pe_error,
        "time_ratio_pyelastica_over_rodbench": pe["wall_s"] / t,
    }


def run_forward(
    repeats: int = 7, *, quick: bool = False, peers: bool = False, scenes: bool = False,
    out: str | None = None,
) -> dict:
    """Run the forward benchmark; write ``forward.md`` and ``forward.json`` under ``out``.

    Parameters
    ----------
    repeats : int
        Repeats per timing (the median is reported).
    quick : bool
        A configuration that runs in seconds (shorter repeats, fewer shapes, smaller batch,
        DER at N = 61 only, PyElastica stopped after 2000 steps); for tests, not for numbers.
    peers : bool
        Also relax the cantilever in PyElastica, if it is installed.
    scenes : bool
        Instead, the scenes against the default scene
        (:func:`rodbench.studies.forward_scenes.run_scenes`).
    out : str, optional
        Report folder; no files when None.

    Returns
    -------
    dict
        The report (as written to ``forward.json``), with ``markdown`` holding the text.
    """
    if scenes:
        return run_scenes(repeats, quick=quick, out=out)
    start = time.perf_counter()
    rod = CANTILEVER
    min_time = 0.005 if quick else 0.1
    tip = cantilever_elastica(rod.q).tip
    cantilever, random = _static_rows(rod, NODES, repeats, min_time, 3 if quick else RANDOM_SHAPES,
                                      tip)
    data = {
        "benchmark": "forward",
        "quick": quick,
        "repeats": repeats,
        "rod": {
            "youngs_modulus_pa": rod.youngs_modulus, "length_m": rod.length,
            "radius_m": rod.radius, "density_kg_m3": rod.density, "gravity_m_s2": rod.gravity,
            "length_over_lgb": rod.length_over_lgb, "q": rod.q,
            "elastica_tip_over_L": tip.tolist(),
        },
        "machine": describe_machine(),
        "static": {
            "cantilever": cantilever,
            "random": random,
            "random_total_turning_rad": TOTAL_TURNING,
            "ratio_1001_over_101": {
                "cantilever": _ratio(cantilever, 1001, 101),
                "random": _ratio(random, 1001, 101),
            },
        },
        "soft": _soft_rows(repeats, min_time, SOFT_LENGTHS[:3] if quick else SOFT_LENGTHS,
                           SOFT_NODES[:1] if quick else SOFT_NODES),
        "batch": _batch(rod, 200 if quick else BATCH_SHAPES, repeats, min_time),
        "der": _der(rod, DER_NODES[:1] if quick else DER_NODES, 1 if quick else repeats, tip),
        "peers": (_peers(rod, repeats, min_time, tip, quick) if peers
                  else {"requested": False, "available": None, "note": ""}),
    }
    data["wall_s"] = time.perf_counter() - start
    data["markdown"] = forward_markdown(data)
    if out is not None:
        report = {k: v for k, v in data.items() if k != "markdown"}
        data["files"] = [str(p) for p in write_study(out, "forward", report, data["markdown"])]
    return data


def _soft_table(rows: list[dict]) -> str:
    return markdown_table(
        ["N", "L/L_gb", "solve_static", "full-load Newton", "ratio", "continuation steps",
         "iterations (solve_static / Newton)", "certified", "same shape"],
        [[r["n_nodes"], f"{r['length_over_lgb']:g}", fmt_time(r["time_solve_static_s"]),
          fmt_time(r["time_full_load_newton_s"]), f"{r['ratio']:.2f}", r["continuation_steps"],
          f"{r['iterations']} / {r['full_load_newton_iterations']}",
          "yes" if r["certified"] else "no", "yes" if r["same_shape"] else "NO"]
         for r in rows])


def _g(value: float | None, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def forward_markdown(data: dict) -> str:
    """The forward report as Markdown (also what the command prints)."""
    rod, static, batch, der, peers = (data[k] for k in ("rod", "static", "batch", "der", "peers"))
    lines = [
        "# rodbench forward benchmark" + (" (--quick: not for numbers)" if data["quick"] else ""),
        "",
        f"Rod: E = {rod['youngs_modulus_pa']:g} Pa, L = {rod['length_m']:g} m, "
        f"r = {rod['radius_m']:g} m, rho = {rod['density_kg_m3']:g} kg/m^3, g = "
        f"{rod['gravity_m_s2']:g} m/s^2: L/L_gb = {rod['length_over_lgb']:.4f}, "
        f"q = {rod['q']:.4f}; continuum elastica tip ({rod['elastica_tip_over_L'][0]:.4f}, "
        f"{rod['elastica_tip_over_L'][1]:.4f}) L. Times: median of {data['repeats']} repeats, "
        "after a warm-up call.",
        "",
        "## solve_static, per solve",
        "",
    ]
    rows = []
    for c, r in zip(static["cantilever"], static["random"], strict=True):
        rows.append([
            c["n_nodes"], f"{c['dl_over_lgb']:.4g}", fmt_time(c["time_s"]), c["iterations"],
            f"{c['tip_error_over_L']:.2e}", fmt_time(r["time_s"]),
            f"{r['iterations_mean']:.1f} / {r['iterations_max']}",
            "yes" if c["ok"] and r["all_ok"] else "NO",
        ])
    lines.append(markdown_table(
        ["N", "dl/L_gb", "cantilever", "iters", "tip err / L", "random smooth", "iters mean/max",
         "all ok"], rows))
    ratio = static["ratio_1001_over_101"]
    lines += [
        "",
        f"time(N=1001) / time(N=101): cantilever {_g(ratio['cantilever'])}, random "
        f"{_g(ratio['random'])}. Random shapes: {static['random'][0]['shapes']} cubic-spline "
        f"natural curvatures (6 knots), total turning {static['random_total_turning_rad']} rad.",
        "",
        "## Soft rods: solve_static against a full-load Newton",
        "",
        f"Natural edge angles {SOFT_AMPLITUDE:g} sin(2 pi s / L), clamp horizontal. The yardstick "
        "(`rodbench.studies.forward.full_load_newton`, not for users) is a damped Newton at full "
        "load from the natural shape with the same energy, checks and result and no branch "
        "control, as rodbench 0.1 solved; it may land on another branch. Within each repeat the "
        "two are called in turn, call by call, timed by the thread's CPU clock (time waiting "
        "for a core on a shared machine does not count); times are medians over the repeats, "
        "the ratio the median of the repeats' ratios.",
        "",
        _soft_table(data["soft"]),
        "",
        f"## solve_static_batch: {batch['shapes']} random shapes, N = {batch['n_nodes']}",
        "",
        markdown_table(
            ["threads", "batch time", "solves / s"],
            [[batch["threads"], fmt_time(batch["time_all_s"]),
              f"{batch['throughput_all_per_s']:.4g}"],
             [1, fmt_time(batch["time_one_s"]), f"{batch['throughput_one_per_s']:.4g}"]],
        ),
        "",
        f"Speedup {batch['speedup']:.2f} on {batch['threads']} threads; all ok: "
        f"{'yes' if batch['all_ok'] else 'NO'}.",
        "",
        "## simulate_der (dynamic DER), cantilever",
        "",
    ]
    if der["available"]:
        lines.append(markdown_table(
            ["N", "r/dl", "time", "time steps", "tip err / L", "ok"],
            [[r["n_nodes"], f"{r['radius_over_dl']:.4g}", fmt_time(r["time_s"]), r["iterations"],
              f"{r['tip_error_over_L']:.2e}", "yes" if r["ok"] else "NO"] for r in der["rows"]],
        ))
    else:
        lines.append(der["note"])
    lines += ["", "## Peers", ""]
    if not peers["requested"]:
        lines.append("Not run (add --peers).")
    elif not peers["available"]:
        lines.append(peers["note"])
    else:
        pe = peers["pyelastica"]
        lines += [
            f"PyElastica {peers['pyelastica_version']}: the same cantilever, N = "
            f"{peers['n_nodes']} nodes, OneEndFixedBC, gravity -y, AnalyticalLinearDamper "
            f"({pe['damping_per_s']:.3g} 1/s, critical for the first mode), position Verlet with "
            f"dt = {pe['dt_s']:.3g} s, until the tip speed < {pe['tip_speed_tol']:g} m/s "
            f"({pe['steps']} steps, {pe['simulated_s']:.3g} s simulated). Its Numba compilation "
            f"({peers['pyelastica_compile_s']:.3g} s) is not counted.",
            "",
            markdown_table(
                ["solver", "wall time", "tip / L", "tip distance from elastica / L"],
                [["rodbench solve_static", fmt_time(peers["rodbench_time_s"]),
                  "({:.4f}, {:.4f})".format(*peers["rodbench_tip_over_L"]),
                  f"{peers['rodbench_tip_error_over_L']:.2e}"],
                 ["PyElastica", fmt_time(pe["wall_s"]),
                  "({:.4f}, {:.4f})".format(*pe["tip_over_L"]),
                  f"{peers['pyelastica_tip_error_over_L']:.2e}"]],
            ),
            "",
            f"PyElastica / rodbench wall time: {peers['time_ratio_pyelastica_over_rodbench']:.3g}.",
        ]
        if peers["note"]:
            lines += ["", peers["note"] + "."]
    lines += ["", "## Machine", "", machine_markdown(data["machine"]), "",
              f"Benchmark wall time: {data['wall_s']:.1f} s."]
    return "\n".join(lines)


STUDY = Study(
    name="forward",
    help="time solve_static, solve_static_batch, simulate_der (and PyElastica)",
    description="Time the forward models on the paper's cantilever (E = 1e9 Pa, L = 0.6 m, "
    "r = 1 mm, rho = 1000 kg/m^3) and on random smooth natural shapes of the same rod.",
    run=run_forward,
    options=(
        Option("--repeats", "repeats per timing; the median is reported (default 7)",
               type=argument_type(1), default=7, metavar="R"),
        Option("--peers", "also relax the cantilever in PyElastica (pip install -e \".[peers]\")",
               switch=True),
        Option("--scenes", "instead, time a tip mass and held far ends against the default "
               "scene (N = 101 and 1001, L/L_gb 1 to 10)", switch=True),
    ),
)
"""``rodbench bench forward``."""
