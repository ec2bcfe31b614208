"""``bench branch``: does :func:`rodbench.solve_static` land on the slowly-loaded branch?

Random soft natural rods (:func:`sample_rods`: L/L_gb log-uniform in [1, 50], several clamp
angles) are solved by :func:`rodbench.solve_static` and followed from zero load by two plain
continuations (:func:`rodbench.model.inextensible.follow_load`) in 400 and 4000 equal load
steps. Where the two continuations reach full load and agree (largest node distance at most
:data:`AGREE` of the rod length L) and :func:`solve_static` flags no fold, its shape must be
theirs: a shape farther than :data:`AGREE` from both is a *disagreement*. (Within
:data:`AGREE` of either one is on their branch: at a fold the equilibrium is fixed only to
about the square root of the Newton tolerance, and the two continuations differ by up to
that.) Folds (the stable branch ends before full load)
are counted, from :func:`solve_static`'s flag and from the continuations.

A second sample, the *edge sample* (:func:`run_edge`, :mod:`rodbench.studies.branch_edge`),
holds the natural shapes that solvers answer on the ``infeasible``, ``tendril-sweep`` and
``unreached`` families and long ``cma-es`` searches for soft targets no rod holds: designs at
the edge of the stable set, where branches part. It is compared by the same rule,
per source.

The time per solve is measured on stiff rods (the benchmark cantilever and random smooth
shapes of the same rod, as in ``bench forward``) and on a sample of the soft rods, and, with
``baseline``, the same for the ``solve_static`` of another rodbench checkout (today's code),
each timing in its own process, the two alternating (:mod:`rodbench.studies.branch_timing`).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rodbench.errors import InputError
from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.inextensible import follow_load, solve_static
from rodbench.studies import (
    CANTILEVER,
    TOTAL_TURNING,
    SampledRod,
    fmt_time,
    markdown_table,
    random_knots,
    spline_turning,
    write_study,
)
from rodbench.studies.branch_edge import (
    FRESH_FAMILIES,
    FRESH_SEED,
    FRESH_TIME,
    FRESH_WORK,
    SEARCH_EVALS,
    SEARCH_SEEDS,
    SEARCH_TARGETS,
    EdgeRod,
    available_solvers,
    fresh_rods,
    reference_rods,
    save_edge_rods,
    search_rods,
)
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

LENGTH_RANGE = (1.0, 50.0)
"""Range of L/L_gb of the sampled rods (log-uniform)."""
NODE_RANGE = (20, 120)
"""Range of the number of nodes N of the sampled rods (uniform)."""
CLAMP_ANGLES = (-0.5 * math.pi, -0.25 * math.pi, 0.0, 0.25 * math.pi, 0.5 * math.pi)
"""Clamp angles theta0 of the sampled rods, drawn uniformly from this set."""
TURNING_RANGE = (0.0, 6.0)
"""Range of the total absolute natural turning of the smooth shapes, radians (uniform)."""
ROUGH_SCALE = (0.01, 0.5)
"""Range of the standard deviation, radians, of the rough shapes' turning angles (uniform)."""
STEPS = (400, 4000)
"""Load steps of the two reference continuations."""
AGREE = 1e-6
"""Largest node distance, over L, at which two shapes count as the same, and largest
difference of load fractions at which two folds count as the same."""
STIFF_NODES = 101
"""N of the stiff timing rods (the benchmark cantilever at N = 101)."""
STIFF_SHAPES = 10
"""Random smooth natural shapes of the stiff timing set."""
SOFT_TIMED = 100
"""Soft rods of the sample that are timed."""
ROUNDS = 7
"""Timing rounds (fresh processes) per code version."""
QUICK_EDGE = {"reference": 6, "solvers": ("statics", "cma-es"), "work": 20.0, "evals": 200}
"""The edge sample of ``--quick``: the first reference answers, two solvers on the first
instance of each fresh family with a tiny budget, one short search."""


def sample_rods(count: int, seed: int) -> list[SampledRod]:
    """``count`` random soft rods, smooth and rough in turn.

    Smooth: :func:`spline_turning` (6 knots) with total turning uniform in
    :data:`TURNING_RANGE`; rough: independent normal turning angles with a standard deviation
    uniform in :data:`ROUGH_SCALE` (clipped to +-3 rad). N is uniform in :data:`NODE_RANGE`,
    L/L_gb log-uniform in :data:`LENGTH_RANGE`, theta0 drawn from :data:`CLAMP_ANGLES`.
    """
    rng = np.random.default_rng(seed)
    rods = []
    for k in range(count):
        n = int(rng.integers(NODE_RANGE[0], NODE_RANGE[1] + 1))
        length = math.exp(rng.uniform(*np.log(LENGTH_RANGE)))
        if k % 2 == 0:
            natural = spline_turning(random_knots(rng), n, rng.uniform(*TURNING_RANGE))
        else:
            natural = np.clip(rng.normal(0.0, rng.uniform(*ROUGH_SCALE), n - 2), -3.0, 3.0)
        theta0 = float(CLAMP_ANGLES[rng.integers(len(CLAMP_ANGLES))])
        rods.append(SampledRod(natural, length / (n - 1), theta0))
    return rods


def node_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest node distance between two shapes (units of ``dl``), over the rod length."""
    return float(np.hypot(*(a - b).T).max() / (a.shape[0] - 1))


def compare(rod: SampledRod) -> dict:
    """:func:`solve_static` against the two reference continuations of :data:`STEPS`."""
    return compare_with_reference(rod)[0]


def compare_with_reference(rod: SampledRod) -> tuple[dict, Equilibrium]:
    """:func:`compare`'s record, and the continuation in ``STEPS[-1]`` steps it measured
    ``distance`` from."""
    eq = solve_static(rod.natural, rod.dl_over_lgb, rod.theta0)
    refs = [follow_load(rod.natural, rod.dl_over_lgb, rod.theta0, steps=s) for s in STEPS]
    refs_reach = all(r.converged for r in refs)
    refs_distance = node_distance(refs[0].xy, refs[1].xy)
    refs_agree = refs_reach and refs_distance <= AGREE
    refs_same_fold = (not any(r.converged for r in refs)
                      and abs(refs[0].fold_load - refs[1].fold_load) <= AGREE)
    distance = node_distance(eq.xy, refs[1].xy)
    record = {
        "n_nodes": rod.n_nodes, "dl_over_lgb": rod.dl_over_lgb,
        "length_over_lgb": rod.length_over_lgb, "theta0": rod.theta0,
        "ok": eq.ok, "fold": eq.fold, "fold_load": eq.fold_load,
        "certified": eq.info["branch_certificate"] > 0.0,
        "continuation_steps": eq.info["continuation_steps"],
        "refs_reach_full_load": refs_reach, "refs_fold_load": [r.fold_load for r in refs],
        "refs_distance": refs_distance, "refs_agree": refs_agree,
        "distance": distance, "distance_coarse": node_distance(eq.xy, refs[0].xy),
        "disagreement": (refs_agree and not eq.fold
                         and min(distance, node_distance(eq.xy, refs[0].xy)) > AGREE),
        "refs_same_fold": refs_same_fold,
        "missed_fold": refs_same_fold and not eq.fold,
    }
    return record, refs[1]


def _stiff_rods() -> list[SampledRod]:
    rng = np.random.default_rng(0)
    ratio = CANTILEVER.dl_over_lgb(STIFF_NODES)
    shapes = [spline_turning(random_knots(rng), STIFF_NODES, TOTAL_TURNING)
              for _ in range(STIFF_SHAPES)]
    return [SampledRod(np.zeros(STIFF_NODES - 2), ratio, 0.0),
            *(SampledRod(s, ratio, 0.0) for s in shapes)]


def _save_sets(path: Path, sets: dict[str, list[SampledRod]]) -> None:
    arrays = {}
    for name, rods in sets.items():
        for k, rod in enumerate(rods):
            arrays[f"{name}/{k}/natural"] = rod.natural
            arrays[f"{name}/{k}/params"] = np.array([rod.dl_over_lgb, rod.theta0])
    np.savez(path, **arrays)


def _time_in_process(source: Path | None, rods_file: Path, repeats: int) -> dict[str, float]:
    """Per-solve times from :mod:`rodbench.studies.branch_timing` run in a fresh process whose
    ``rodbench`` is imported from ``source`` (None: this one)."""
    script = Path(__file__).with_name("branch_timing.py")
    env = dict(os.environ)
    if source is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(source), env.get("PYTHONPATH", "")])
    done = subprocess.run([sys.executable, str(script), str(rods_file), str(repeats)], env=env,
                          capture_output=True, text=True, check=False,
                          cwd=str(source) if source is not None else None)
    if done.returncode != 0:
        raise InputError(f"the timing run failed: {done.stderr.strip().splitlines()[-1:]}")
    return json.loads(done.stdout)


def _timings(rods: list[SampledRod], baseline: Path | None, rounds: int) -> dict:
    sets = {"stiff cantilever": _stiff_rods()[:1], "stiff random smooth": _stiff_rods()[1:],
            "soft": rods[:SOFT_TIMED]}
    with tempfile.TemporaryDirectory() as tmp:
        rods_file = Path(tmp) / "rods.npz"
        _save_sets(rods_file, sets)
        runs: dict[str, list[dict]] = {"current": [], "baseline": []}
        for _ in range(rounds):
            runs["current"].append(_time_in_process(None, rods_file, 3))
            if baseline is not None:
                runs["baseline"].append(_time_in_process(baseline, rods_file, 3))
    out = {}
    for name in sets:
        row = {"rods": len(sets[name])}
        for label, times in runs.items():
            if times:
                row[label] = float(np.median([t for run in times for t in run[name]]))
        out[name] = row
    return out


def edge_sample(quick: bool, reports: str) -> list[EdgeRod]:
    """The edge sample (:mod:`rodbench.studies.branch_edge`), or its ``--quick`` cut
    :data:`QUICK_EDGE`."""
    if not quick:
        return [*reference_rods(reports), *fresh_rods(), *search_rods()]
    return [*reference_rods(reports)[: QUICK_EDGE["reference"]],
            *fresh_rods(list(QUICK_EDGE["solvers"]), QUICK_EDGE["work"], instances=1),
            *search_rods(QUICK_EDGE["evals"], SEARCH_SEEDS[:1], tuple(SEARCH_TARGETS)[:1])]


def _edge_settings(quick: bool, reports: str) -> dict:
    if quick:
        return {"quick": QUICK_EDGE, "reports": reports}
    return {"reports": reports, "reference_families": "infeasible, tendril-sweep, unreached",
            "fresh_families": list(FRESH_FAMILIES), "fresh_solvers": available_solvers(),
            "fresh_seed": FRESH_SEED, "fresh_work": FRESH_WORK, "fresh_time_limit_s": FRESH_TIME,
            "search_solver": "cma-es", "search_targets": SEARCH_TARGETS,
            "search_seeds": list(SEARCH_SEEDS), "search_evals": SEARCH_EVALS}


def _source_order(record: dict) -> tuple[int, str]:
    return ["reference", "fresh", "long cma-es"].index(record["source"]), record["family"]


def run_edge(quick: bool = False, reports: str = "reports",
             rods_file: str | None = None) -> dict:
    """Compare the edge sample's rods with the reference continuations, by source.

    Returns the settings, the counts per ``source: family`` and in all, every rod's
    provenance and comparison (``rods``), and the indices of its ``disagreements`` and of its
    ``notable`` rods (a fold flagged, continuations that fold or differ, or a result not ok).

    Parameters
    ----------
    quick : bool
        The small sample :data:`QUICK_EDGE`.
    reports : str
        Folder holding the run folders ``reference*`` (the ``reference`` source).
    rods_file : str, optional
        Where to save the sample and the 4000-step shapes
        (:func:`rodbench.studies.branch_edge.save_edge_rods`).
    """
    start = time.perf_counter()
    rods = edge_sample(quick, reports)
    collected = time.perf_counter()
    compared = [compare_with_reference(r.rod) for r in rods]
    done = time.perf_counter()
    if rods_file is not None:
        save_edge_rods(rods_file, rods, [ref.xy for _, ref in compared],
                       [ref.converged for _, ref in compared])
    records = [r.provenance() | record | {"index": i}
               for i, (r, (record, _)) in enumerate(zip(rods, compared, strict=True))]
    groups: dict[str, list[dict]] = {}
    for record in sorted(records, key=_source_order):
        groups.setdefault(f"{record['source']}: {record['family']}", []).append(record)
    return {
        "settings": _edge_settings(quick, reports),
        "counts": {name: _counts(group) for name, group in groups.items()},
        "total": _counts(records), "collect_s": collected - start, "compare_s": done - collected,
        "rods": records,
        "disagreements": [r["index"] for r in records if r["disagreement"]],
        "notable": [r["index"] for r in records
                    if r["fold"] or not r["refs_agree"] or not r["ok"]],
    }


def _checkout_label(root: Path) -> str:
    """The baseline as its commit (no machine-local path): ``commit <sha>``, marked where
    the checkout has uncommitted changes; ``a checkout without git`` elsewhere."""
    def git(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              check=False)

    head = git("rev-parse", "--short=12", "HEAD")
    if head.returncode != 0:
        return "a checkout without git"
    dirty = git("status", "--porcelain", "--untracked-files=no").stdout.strip()
    return f"commit {head.stdout.strip()}" + (" with uncommitted changes" if dirty else "")


def run_branch(samples: int, *, seed: int = 0, baseline: str | None = None, quick: bool = False,
               out: str = "reports/bench", edge: bool = True, reports: str = "reports",
               rods_file: str | None = None) -> dict:
    """Compare ``samples`` random soft rods with the reference continuations; time solves.

    Parameters
    ----------
    samples : int
        Number of rods.
    seed : int
        Seed of :func:`sample_rods`.
    baseline : str, optional
        Root of another rodbench checkout whose ``solve_static`` is timed beside this one.
    quick : bool
        One timing round and the small edge sample, for a smoke test.
    out : str
        Report folder.
    edge, reports, rods_file
        Whether to compare the edge sample too (:func:`run_edge`, with ``reports`` and
        ``rods_file``).
    """
    base = None
    if baseline is not None:
        base = Path(baseline).resolve()
        if not (base / "rodbench" / "__init__.py").is_file():
            raise InputError(f"--baseline {baseline} is not a rodbench checkout "
                             "(no rodbench/__init__.py)")
    rods = sample_rods(samples, seed)
    start = time.perf_counter()
    records = [compare(rod) for rod in rods]
    wall = time.perf_counter() - start
    rounds = 1 if quick else ROUNDS
    timings = _timings(rods, base, rounds)
    edge_data = run_edge(quick, reports, rods_file) if edge else None
    data = {
        "benchmark": "branch", "samples": samples, "seed": seed, "quick": quick,
        "distribution": {"length_over_lgb": f"log-uniform in {list(LENGTH_RANGE)}",
                         "n_nodes": f"uniform in {list(NODE_RANGE)}",
                         "theta0": list(CLAMP_ANGLES),
                         "smooth_total_turning": f"uniform in {list(TURNING_RANGE)}",
                         "rough_turning_std": f"uniform in {list(ROUGH_SCALE)}"},
        "steps": list(STEPS), "agree": AGREE,
        "counts": _counts(records), "wall_s": wall, "timings": timings, "rounds": rounds,
        "baseline": _checkout_label(base) if base is not None else None,
        "disagreements": [r | {"index": i} for i, r in enumerate(records) if r["disagreement"]],
        "notable": [r | {"index": i} for i, r in enumerate(records)
                    if r["fold"] or not r["refs_agree"] or not r["ok"]],
        "edge": edge_data,
        "machine": describe_machine(),
    }
    markdown = branch_markdown(data)
    files = write_study(out, "branch", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in files], "records": records, **data}


def _counts(records: list[dict]) -> dict:
    def count(key: str) -> int:
        return sum(bool(r[key]) for r in records)

    return {
        "rods": len(records),
        "certified": count("certified"),
        "refs_agree": count("refs_agree"),
        "refs_disagree": sum(r["refs_reach_full_load"] and not r["refs_agree"] for r in records),
        "refs_fold": sum(not r["refs_reach_full_load"] for r in records),
        "folds_flagged": count("fold"),
        "folds_flagged_refs_agree": sum(r["fold"] and r["refs_agree"] for r in records),
        "refs_fold_not_flagged": sum(not r["refs_reach_full_load"] and not r["fold"]
                                     for r in records),
        "missed_folds": count("missed_fold"),
        "compared": sum(r["refs_agree"] and not r["fold"] for r in records),
        "disagreements": count("disagreement"),
        "not_ok": sum(not r["ok"] for r in records),
    }


def _timing_table(data: dict) -> str:
    rows = []
    for name, row in data["timings"].items():
        current, base = row.get("current"), row.get("baseline")
        ratio = f"{current / base:.2f}" if current and base else "-"
        rows.append([name, row["rods"], fmt_time(current), fmt_time(base), ratio])
    return markdown_table(["rods", "count", "solve_static now", "baseline", "now / baseline"],
                          rows)


def _load(fraction: float | None) -> str:
    return "-" if fraction is None else f"{fraction:.6f}"


def branch_markdown(data: dict) -> str:
    """The branch report as Markdown (also what the command prints)."""
    c = data["counts"]
    lines = [
        "# rodbench loading-branch benchmark" + (" (--quick)" if data["quick"] else ""),
        "",
        f"{c['rods']} random soft natural rods (seed {data['seed']}): L/L_gb log-uniform in "
        f"[{LENGTH_RANGE[0]:g}, {LENGTH_RANGE[1]:g}], N uniform in [{NODE_RANGE[0]}, "
        f"{NODE_RANGE[1]}], clamp angle from {{-pi/2, -pi/4, 0, pi/4, pi/2}}; natural shapes "
        f"smooth (total turning uniform in [0, {TURNING_RANGE[1]:g}] rad) and rough (normal "
        f"turning angles, standard deviation uniform in [{ROUGH_SCALE[0]:g}, "
        f"{ROUGH_SCALE[1]:g}] rad) in turn. Each is solved "
        f"by `solve_static` and followed from zero load by plain continuations in "
        f"{STEPS[0]} and {STEPS[1]} equal load steps. Disagreement: the two continuations "
        f"reach full load within {AGREE:g} L of each other, `solve_static` flags no fold, "
        f"and its shape is more than {AGREE:g} L from each of them (largest node distance; "
        f"at a fold the equilibrium is fixed only to about the square root of the Newton "
        f"tolerance, and the two continuations differ by up to that).",
        "",
        markdown_table(["outcome", "rods"], [
            ["branch certificate holds (full-load Newton used)", c["certified"]],
            ["continuations agree at full load", c["refs_agree"]],
            ["compared (continuations agree, no fold flagged)", c["compared"]],
            ["**disagreements**", c["disagreements"]],
            ["folds flagged by solve_static", c["folds_flagged"]],
            ["  of which both continuations reach full load (stepping over it)",
             c["folds_flagged_refs_agree"]],
            ["continuations end in a fold", c["refs_fold"]],
            ["  of which solve_static flags no fold", c["refs_fold_not_flagged"]],
            ["  **of which both fold at the same load and no fold is flagged (missed folds)**",
             c["missed_folds"]],
            ["continuations reach full load but differ", c["refs_disagree"]],
            ["solve_static result not ok", c["not_ok"]],
        ]),
        "",
        "Where `solve_static` flags a fold and both continuations reach full load, their "
        "equal steps may have stepped over the fold onto the branch the rod snaps to: "
        "`solve_static` halves its load step down to 1e-6 before it calls a fold.",
        "",
        f"Wall time of the comparison: {data['wall_s']:.1f} s.",
        "",
        "## Time per solve",
        "",
        f"Medians over {data['rounds']} rounds of 3 repeats, each round a fresh process, the "
        "current code and the baseline alternating"
        + (f"; baseline: `solve_static` of rodbench at {data['baseline']}." if data["baseline"]
           else " (no --baseline given)."),
        f" Stiff: the benchmark cantilever (L/L_gb = {CANTILEVER.length_over_lgb:.2f}, "
        f"N = {STIFF_NODES}) straight and with {STIFF_SHAPES} random smooth natural shapes "
        f"(as in `bench forward`); soft: the first {SOFT_TIMED} rods above.",
        "",
        _timing_table(data),
        "",
    ]
    if data["notable"]:
        lines += ["## Folds and disagreeing continuations", "", markdown_table(
            ["rod", "N", "L/L_gb", "theta0", "fold load", "fold loads (400 / 4000)",
             "400 vs 4000 / L", "solve_static vs 4000 / L"],
            [[r["index"], r["n_nodes"], f"{r['length_over_lgb']:.3g}", f"{r['theta0']:.3f}",
              _load(r["fold_load"]), " / ".join(_load(x) for x in r["refs_fold_load"]),
              f"{r['refs_distance']:.2e}", f"{r['distance']:.2e}"]
             for r in data["notable"]]), ""]
    if data["disagreements"]:
        lines += ["## Disagreements", "", markdown_table(
            ["rod", "N", "L/L_gb", "theta0", "distance / L", "certified", "cont. steps"],
            [[r["index"], r["n_nodes"], f"{r['length_over_lgb']:.3g}", f"{r['theta0']:.3f}",
              f"{r['distance']:.2e}", r["certified"], r["continuation_steps"]]
             for r in data["disagreements"]]), ""]
    if data["edge"] is not None:
        lines += _edge_markdown(data["edge"])
    lines += ["## Machine", "", machine_markdown(data["machine"])]
    return "\n".join(lines)


def edge_table(edge: dict) -> str:
    """The edge sample's outcomes per source and family, and in all."""
    def row(name: str, c: dict) -> list:
        return [name, c["rods"], c["refs_agree"], c["compared"], c["disagreements"],
                c["folds_flagged"], c["refs_fold"], c["refs_fold_not_flagged"],
                c["missed_folds"], c["refs_disagree"], c["not_ok"]]

    return markdown_table(
        ["source: family", "rods", "continuations agree", "compared", "**disagreements**",
         "folds flagged", "continuations fold", "of which not flagged",
         "**missed folds**", "continuations differ", "not ok"],
        [*(row(name, c) for name, c in edge["counts"].items()),
         row("**all**", edge["total"])])


def _edge_rows(records: list[dict]) -> list[list]:
    return [[r["index"], r["source"], r["problem"], r["solver"], r["seed"], r["n_nodes"],
             f"{r['length_over_lgb']:.3g}", f"{r['theta0']:.3f}", _load(r["fold_load"]),
             " / ".join(_load(x) for x in r["refs_fold_load"]), f"{r['refs_distance']:.2e}",
             f"{r['distance_coarse']:.2e} / {r['distance']:.2e}"] for r in records]


def _edge_markdown(edge: dict) -> list[str]:
    s = edge["settings"]
    if "quick" in s:
        sources = f"the --quick cut {s['quick']}"
    else:
        targets = ", ".join(f"{name} (N = {n}, L/L_gb = {length:g}, theta0 = {theta0:g}, "
                            f"turning {turning:g})"
                            for name, (n, length, theta0, turning) in s["search_targets"].items())
        sources = (
            f"*reference*: every answer on {s['reference_families']} in the committed run "
            f"folders `{s['reports']}/reference*` (their `natural` column, on the problem of "
            f"that folder's problems.jsonl); *fresh*: every available solver "
            f"({', '.join(s['fresh_solvers'])}) on every instance of "
            f"{' and '.join(s['fresh_families'])}, seed {s['fresh_seed']}, "
            f"{s['fresh_work']:g} full-rod solves and {s['fresh_time_limit_s']:g} s each; "
            f"*long cma-es*: `cma-es` with {s['search_evals']} forward solves, seeds "
            f"{s['search_seeds']}, on soft targets no rod holds: {targets}.")
    headers = ["rod", "source", "problem", "solver", "seed", "N", "L/L_gb", "theta0",
               "fold load", "fold loads (400 / 4000)", "400 vs 4000 / L",
               "solve_static vs 400 / 4000, / L"]
    lines = [
        "## Edge sample: natural shapes that solvers answer", "",
        "Designs at the edge of the stable set, where branches part, compared by the same "
        f"rule. Sources: {sources} Each rod's solver, problem and seed are in branch.json "
        f"(`edge.rods`). Collecting took {edge['collect_s']:.0f} s, comparing "
        f"{edge['compare_s']:.1f} s.",
        "",
        edge_table(edge),
        "",
        "*Missed folds*: both continuations end in a fold at the same load fraction (within "
        f"{AGREE:g}) and `solve_static` flags none: it has stepped over the fold onto another "
        "branch and answers a stable shape at full load as if the rod had reached it.",
        "",
    ]
    for title, key in (("Edge disagreements", "disagreements"),
                       ("Edge folds and disagreeing continuations", "notable")):
        if edge[key]:
            rows = _edge_rows([edge["rods"][i] for i in edge[key]])
            lines += [f"### {title}", "", markdown_table(headers, rows), ""]
    return lines


STUDY = Study(
    name="branch",
    help="does solve_static land on the slowly-loaded branch? (and its time per solve)",
    description="Solve random soft natural rods (L/L_gb 1 to 50, several clamp angles) "
    "and the natural shapes solvers answer at the stability edge (the reference run "
    "folders, fresh short runs of every solver on tendril-sweep and unreached, long "
    "cma-es searches on soft targets no rod holds), and compare each with plain "
    "continuations in 400 and 4000 load steps; count disagreements, folds and missed "
    "folds, and time solve_static on stiff and soft rods, beside another checkout's with "
    "--baseline.",
    run=run_branch,
    options=(
        Option("--samples", "random rods (default 1000)", type=argument_type(1), default=1000,
               metavar="S"),
        Option("--seed", "random seed (default 0)", type=int, default=0),
        Option("--baseline", "root of another rodbench checkout to time beside this one",
               metavar="DIR"),
    ),
)
"""``rodbench bench branch``."""
