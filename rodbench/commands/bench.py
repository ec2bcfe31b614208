"""``rodbench bench``: speed (``forward``, ``solvers``, ``objective``), robustness
(``stability``, ``branch``), measured shapes (``measured``) and design spaces (``spaces``)."""

from __future__ import annotations

import argparse

from rodbench.defaults import BENCH_OUT
from rodbench.validation import argument_type


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="benchmark the forward models, solvers, objective and loading branch",
        description="Benchmarks of the forward models. Each writes NAME.md and NAME.json "
        "under --out and prints the tables.",
    )
    benches = p.add_subparsers(dest="benchmark", metavar="BENCHMARK", parser_class=type(p))
    benches.required = True

    f = benches.add_parser(
        "forward",
        help="time solve_static, solve_static_batch, simulate_der (and PyElastica)",
        description="Time the forward models on the paper's cantilever (E = 1e9 Pa, L = 0.6 m, "
        "r = 1 mm, rho = 1000 kg/m^3) and on random smooth natural shapes of the same rod.",
    )
    f.add_argument("--repeats", type=argument_type(1), default=7, metavar="R",
                   help="repeats per timing; the median is reported (default 7)")
    f.add_argument("--peers", action="store_true",
                   help="also relax the cantilever in PyElastica (pip install -e \".[peers]\")")
    _common(f)
    f.set_defaults(func=_run_forward)

    s = benches.add_parser(
        "stability",
        help="stress sweep of solve_static against an independent check",
        description="Solve random natural shapes over dl/L_gb in [1e-3, 1] and N in [3, 1001] "
        "and count converged-stable, flagged, and silent failures (reported ok but refuted "
        "by a plain-NumPy gradient and Hessian check).",
    )
    s.add_argument("--samples", type=argument_type(1), default=10000, metavar="S",
                   help="random cases (default 10000)")
    s.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    _common(s)
    s.set_defaults(func=_run_stability)

    v = benches.add_parser(
        "solvers",
        help="time statics, gauss-newton and bottom-up on the paper's tendril",
        description="Wall time and error of the fast solvers on the tendril of paper Fig. 9 "
        "(N = 101, dl/L_gb = 0.0418), clean and with noise of 1e-3 L, on one thread.",
    )
    v.add_argument("--repeats", type=argument_type(1), default=3, metavar="R",
                   help="repeats of bottom-up (the fast solvers get 11); median reported")
    _common(v)
    v.set_defaults(func=_run_solvers)

    b = benches.add_parser(
        "branch",
        help="does solve_static land on the slowly-loaded branch? (and its time per solve)",
        description="Solve random soft natural rods (L/L_gb 1 to 50, several clamp angles) "
        "and the natural shapes solvers answer at the stability edge (the reference run "
        "folders, fresh short runs of every solver on tendril-sweep and unreached, long "
        "cma-es searches on soft targets no rod holds), and compare each with plain "
        "continuations in 400 and 4000 load steps; count disagreements, folds and missed "
        "folds, and time solve_static on stiff and soft rods, beside another checkout's with "
        "--baseline.",
    )
    b.add_argument("--samples", type=argument_type(1), default=1000, metavar="S",
                   help="random rods (default 1000)")
    b.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    b.add_argument("--baseline", metavar="DIR",
                   help="root of another rodbench checkout to time beside this one")
    _common(b)
    b.set_defaults(func=_run_branch)

    o = benches.add_parser(
        "objective",
        help="the counted objective's overhead over the bare forward solve",
        description="Time objective(x) against solve_static and objective.batch (one "
        "generation of 40 candidates) against the same candidates one by one, at N = 64 "
        "and 101.",
    )
    o.add_argument("--repeats", type=argument_type(1), default=7, metavar="R",
                   help="repeats per timing; the median is reported (default 7)")
    _common(o)
    o.set_defaults(func=_run_objective)

    m = benches.add_parser(
        "measured",
        help="designs from noisy measured shapes against the clean shape",
        description="Fit the noisy family's measured tendrils and random smooth rods (noise "
        "of 1e-4, 1e-3 and 3e-3 L on every point), clamp fitted or stated, and report the "
        "design's eq. (7) error from the clean shape over the noisy points' own.",
    )
    m.add_argument("--draws", type=argument_type(1), default=8, metavar="D",
                   help="seeds per noise level and shape (default 8)")
    _common(m)
    m.set_defaults(func=_run_measured)

    d = benches.add_parser(
        "spaces",
        help="how the design's error falls with K in arcs:K and spline:K",
        description="Design the paper's four curves in arcs:K and spline:K (K = 1, 2, 4, 8) "
        "with space-lm and cma-es, 1000 full-rod solves a run, and report the eq. (7) error.",
    )
    _common(d)
    d.set_defaults(func=_run_spaces)

    u = benches.add_parser(
        "bottom-up",
        help="time the paper's bottom-up sweep to the paper's accuracy (beside a baseline)",
        description="Run the paper's bottom-up sweep on its curves (N = 33 to 37 and the "
        "N = 101 tendrils) and report when eq. (7) first reaches 5e-5 and the sweep's CPU "
        "time, beside another checkout's (with its own .venv) with --baseline.",
    )
    u.add_argument("--repeats", type=argument_type(1), default=3, metavar="R",
                   help="sweeps per target and checkout; medians reported (default 3)")
    u.add_argument("--baseline", metavar="DIR",
                   help="root of another rodbench checkout, with its environment in DIR/.venv")
    _common(u)
    u.set_defaults(func=_run_bottom_up)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true",
                   help="a tiny configuration that runs in seconds (a smoke test, not numbers)")
    p.add_argument("--out", default=BENCH_OUT, metavar="DIR",
                   help=f"report folder (default {BENCH_OUT})")


def _report(data: dict) -> int:
    """Print a benchmark's tables and where they were written."""
    print(data["markdown"])
    print(f"\nwrote {', '.join(data['files'])}")
    return 0


def _run_forward(args: argparse.Namespace) -> int:
    from rodbench.studies.forward import run_forward

    data = run_forward(args.repeats, quick=args.quick,
                       peers=args.peers, out=args.out)
    return _report(data)


def _run_stability(args: argparse.Namespace) -> int:
    from rodbench.studies.stability import run_stability

    data = run_stability(args.samples, seed=args.seed,
                         quick=args.quick, out=args.out)
    return _report(data)


def _run_solvers(args: argparse.Namespace) -> int:
    from rodbench.studies.solvers import run_solvers

    data = run_solvers(args.repeats, quick=args.quick, out=args.out)
    return _report(data)


def _run_branch(args: argparse.Namespace) -> int:
    from rodbench.studies.branch import run_branch

    data = run_branch(args.samples, seed=args.seed,
                      baseline=args.baseline, quick=args.quick, out=args.out)
    return _report(data)


def _run_objective(args: argparse.Namespace) -> int:
    from rodbench.studies.objective import run_objective

    data = run_objective(args.repeats, quick=args.quick,
                         out=args.out)
    return _report(data)


def _run_spaces(args: argparse.Namespace) -> int:
    from rodbench.studies.spaces import run_spaces

    return _report(run_spaces(quick=args.quick, out=args.out))


def _run_measured(args: argparse.Namespace) -> int:
    from rodbench.studies.measured import run_measured

    data = run_measured(args.draws, quick=args.quick, out=args.out)
    return _report(data)


def _run_bottom_up(args: argparse.Namespace) -> int:
    from rodbench.studies.bottom_up import run_bottom_up

    return _report(run_bottom_up(args.repeats, baseline=args.baseline, quick=args.quick,
                                 out=args.out))
