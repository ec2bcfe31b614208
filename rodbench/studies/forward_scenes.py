"""``bench forward --scenes``: the forward solve in scenes against the default scene's.

Rows at N = 101 and 1001 and L/L_gb from 1 to 10, one natural shape per N (the soft rods'
edge angles ``0.1 sin(2 pi s / L)`` of :func:`rodbench.studies.soft_natural`), each
solved in the default scene and in three scenes of the same rod (docs/physics.md, section 10):

- ``tip mass``: clamped-free with a mass of half the rod's own at the tip (a point load);
- ``pinned``: the far end pinned at :data:`HELD_CHORD` of where the natural shape puts it;
- ``clamped``: the far end clamped there too, at the natural shape's last edge angle.

Each scene is timed against the default solve of the same shape, the two called in turn
(:func:`rodbench.studies.alternate_times`, the thread's CPU clock), and reported as the
median ratio of the repeats. The clamped-free scenes run the default scene's kernels with the
scene's arrays; the held ones the bordered continuation of :mod:`rodbench.model.held`.
"""

from __future__ import annotations

import time

import numpy as np

from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.inextensible import solve_static
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene
from rodbench.studies import (
    alternate_times,
    fmt_time,
    markdown_table,
    soft_natural,
    write_study,
)

SCENE_NODES = (101, 1001)
"""N of the rows."""
SCENE_LENGTHS = (1.0, 2.0, 3.0, 5.0, 10.0)
"""L/L_gb of the rows."""
TIP_MASS = 0.5
"""The tip mass, a fraction of the rod's own mass."""
HELD_CHORD = 0.9
"""The held far end's point, a fraction of where the natural shape puts the far node."""


def scenes_for(natural: np.ndarray) -> dict[str, Scene]:
    """The three scenes of the rows for one natural shape (module docstring)."""
    theta = np.concatenate(([0.0], np.cumsum(natural)))
    chord = HELD_CHORD * np.array([np.cos(theta).sum(), np.sin(theta).sum()]) / theta.size
    point = (float(chord[0]), float(chord[1]))
    return {
        "tip mass": Scene(point_masses=[(-1, TIP_MASS)]),
        "pinned": Scene(support="clamped-pinned", far_end=point),
        "clamped": Scene(support="clamped-clamped", far_end=(*point, float(theta[-1]))),
    }


def scene_rows(repeats: int, min_time: float, nodes=SCENE_NODES,
               lengths=SCENE_LENGTHS) -> list[dict]:
    """One row per N and L/L_gb: the default solve's time and each scene's time and ratio."""
    rows = []
    for n in nodes:
        natural = soft_natural(n)
        scenes = scenes_for(natural)
        for length in lengths:
            ratio = length / (n - 1)
            default = solve_static(natural, ratio)
            row = {"n_nodes": n, "length_over_lgb": length, "default_ok": default.ok,
                   "default_continuation_steps": default.info["continuation_steps"],
                   "scenes": {}}
            times_default = []
            for name, scene in scenes.items():
                t_a, t_b = alternate_times(lambda s=natural, r=ratio: solve_static(s, r),
                                      lambda s=natural, r=ratio, c=scene: solve_scene(s, r, 0.0, c),
                                      repeats, min_time)
                times_default += t_a
                eq = solve_scene(natural, ratio, 0.0, scene)
                row["scenes"][name] = {
                    "time_s": float(np.median(t_b)),
                    "ratio": float(np.median(np.array(t_b) / np.array(t_a))),
                    "ok": eq.ok, "fold": eq.fold,
                    "continuation_steps": eq.info["continuation_steps"],
                }
            row["default_time_s"] = float(np.median(times_default))
            rows.append(row)
    return rows


def _cell(scene: dict) -> str:
    flag = "" if scene["ok"] else (" fold" if scene["fold"] else " NOT OK")
    return f"{fmt_time(scene['time_s'])} ({scene['ratio']:.2f}x){flag}"


def scenes_markdown(data: dict) -> str:
    """The scene rows as Markdown (also what the command prints)."""
    rows = data["rows"]
    names = list(rows[0]["scenes"]) if rows else []
    table = markdown_table(
        ["N", "L/L_gb", "default", *names],
        [[r["n_nodes"], f"{r['length_over_lgb']:g}",
          fmt_time(r["default_time_s"]) + ("" if r["default_ok"] else " NOT OK"),
          *[_cell(r["scenes"][name]) for name in names]] for r in rows])
    return "\n".join([
        "# rodbench forward benchmark: scenes" + (" (--quick: not for numbers)"
                                                   if data["quick"] else ""),
        "",
        f"Natural edge angles 0.1 sin(2 pi s / L), clamp horizontal; a tip mass of {TIP_MASS:g} "
        f"of the rod's own mass; held far ends at {HELD_CHORD:g} of where the natural shape "
        "puts the far node (clamped: at its last edge's angle). Each scene is timed against "
        "the default solve of the same shape, the two called in turn, by the thread's CPU "
        f"clock; times are medians of {data['repeats']} repeats, the ratio (in brackets) the "
        "median of the repeats' ratios.",
        "",
        table,
        "",
        "## Machine",
        "",
        f"{machine_markdown(data['machine'])}\n\nBenchmark wall time: {data['wall_s']:.1f} s.",
    ])


def run_scenes(repeats: int = 7, *, quick: bool = False, out: str | None = None) -> dict:
    """Run the scene rows; write ``forward-scenes.md`` and ``forward-scenes.json`` under
    ``out`` (none when None). ``quick``: N = 101 and L/L_gb 1 and 3 only, short repeats."""
    start = time.perf_counter()
    rows = scene_rows(repeats, 0.005 if quick else 0.05, SCENE_NODES[:1] if quick else SCENE_NODES,
                      (1.0, 3.0) if quick else SCENE_LENGTHS)
    data = {"benchmark": "forward-scenes", "quick": quick, "repeats": repeats, "rows": rows,
            "machine": describe_machine(), "wall_s": time.perf_counter() - start}
    data["markdown"] = scenes_markdown(data)
    if out is not None:
        report = {k: v for k, v in data.items() if k != "markdown"}
        data["files"] = [str(p) for p in write_study(out, "forward-scenes", report,
                                                     data["markdown"])]
    return data
