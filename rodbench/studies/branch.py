"""``bench branch``: does :func:`rodbench.solve_static` land on the slowly-loaded branch?

Random soft natural rods (:func:`sample_rods`: L/L_gb log-uniform in [1, 50], several clamp
angles) are solved by :func:`rodbench.solve_static` and followed from zero load by two plain
continuations (:func:`rodbench.model.inextensible.follow_load`) in 400 and 4000 equal load
steps. Where the two continuations reach full load and agree (largest node distance at most
:data:`AGREE` of the rod length L) and :func:`solve_static` flags no fold, its shape must be
theirs: a larger distance is a *disagreement*. Folds (the stable branch ends before full load)
are counted, from :func:`solve_static`'s flag and from the continuations.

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
"""Largest node distance, over L, at which two shapes count as the same."""
STIFF_NODES = 101
"""N of the stiff timing rods (the benchmark cantilever at N = 101)."""
STIFF_SHAPES = 10
"""Random smooth natural shapes of the stiff timing set."""
SOFT_TIMED = 100
"""Soft rods of the sample that are timed."""
ROUNDS = 7
"""Timing rounds (fresh processes) per code version."""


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
    eq = solve_static(rod.natural, rod.dl_over_lgb, rod.theta0)
    refs = [follow_load(rod.natural, rod.dl_over_lgb, rod.theta0, steps=s) for s in STEPS]
    refs_reach = all(r.converged for r in refs)
    refs_distance = node_distance(refs[0].xy, refs[1].xy)
    refs_agree = refs_reach and refs_distance <= AGREE
    distance = node_distance(eq.xy, refs[1].xy)
    return {
        "n_nodes": rod.n_nodes, "dl_over_lgb": rod.dl_over_lgb,
        "length_over_lgb": rod.length_over_lgb, "theta0": rod.theta0,
        "ok": eq.ok, "fold": eq.fold, "fold_load": eq.fold_load,
        "certified": eq.info["branch_certificate"] > 0.0,
        "continuation_steps": eq.info["continuation_steps"],
        "refs_reach_full_load": refs_reach, "refs_fold_load": [r.fold_load for r in refs],
        "refs_distance": refs_distance, "refs_agree": refs_agree,
        "distance": distance,
        "disagreement": refs_agree and not eq.fold and distance > AGREE,
    }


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


def run_branch(samples: int, *, seed: int = 0, baseline: str | None = None, quick: bool = False,
               out: str = "reports/bench") -> dict:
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
        One timing round, for a smoke test.
    out : str
        Report folder.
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
    data = {
        "benchmark": "branch", "samples": samples, "seed": seed, "quick": quick,
        "distribution": {"length_over_lgb": f"log-uniform in {list(LENGTH_RANGE)}",
                         "n_nodes": f"uniform in {list(NODE_RANGE)}",
                         "theta0": list(CLAMP_ANGLES),
                         "smooth_total_turning": f"uniform in {list(TURNING_RANGE)}",
                         "rough_turning_std": f"uniform in {list(ROUGH_SCALE)}"},
        "steps": list(STEPS), "agree": AGREE,
        "counts": _counts(records), "wall_s": wall, "timings": timings, "rounds": rounds,
        "baseline": str(base) if base is not None else None,
        "disagreements": [r | {"index": i} for i, r in enumerate(records) if r["disagreement"]],
        "notable": [r | {"index": i} for i, r in enumerate(records)
                    if r["fold"] or not r["refs_agree"] or not r["ok"]],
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
        f"and its shape is more than {AGREE:g} L from theirs (largest node distance).",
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
        + (f"; baseline: `solve_static` of `{data['baseline']}`." if data["baseline"]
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
    lines += ["## Machine", "", machine_markdown(data["machine"])]
    return "\n".join(lines)
