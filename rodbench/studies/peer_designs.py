"""``bench peers``: PyElastica, a continuous Cosserat rod, makes rodbench's designs.

A few designs, each ``rodbench.design(target, rod=Rod(...))`` of a physical rod: one instance
of each of four families of the benchmark read as a physical rod (:data:`FAMILY_CASES`) and
the tutorial's hook (docs/tutorial/design-a-rod.md). PyElastica builds each design's natural
shape as the smooth curve through its points, clamped at its first point in the curve's
direction there (:func:`rodbench.studies.peers.clamped_nodes`), and relaxes it while gravity
rises slowly (:func:`rodbench.studies.peers.relax_natural`), at ``n`` and ``2n`` elements.
Where it lands is compared with the target's points at their arc lengths: the smooth curve
through the target's points gives each point's arc length ``s_i``, the cubic spline through
PyElastica's nodes in their arc length along the natural curve gives the rod's point at
``s_i``, and the table shows the largest distance over L and in mm. The difference between the
``n`` and ``2n`` rods is PyElastica's own discretisation error; rodbench's forward model of the
same made rod, refined (:func:`refined_rodbench`), is the other model's answer beside it.

A family instance is read as a rod of length :data:`LENGTH`, radius ``LENGTH /``
:data:`SLENDERNESS` and density :data:`DENSITY`, its Young's modulus the one that gives the
instance's ``dl / L_gb`` (paper eq. 5: ``E = 8 rho g L_gb^3 / r^2``, ``L_gb = dl / (dl /
L_gb)``); its target is scaled to that length. A tip mass (``tip-loaded``) is its fraction of
the rod's own mass ``rho pi r^2 L``, a force ``M g`` on PyElastica's last node.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from importlib.resources import files

import numpy as np
from scipy.interpolate import CubicSpline

import rodbench
from rodbench.benchmark.suites import make_problem
from rodbench.errors import InputError
from rodbench.machine import describe_machine, machine_markdown
from rodbench.model.continuum import smooth_curve
from rodbench.model.parameters import STANDARD_GRAVITY, Rod
from rodbench.model.scene import Scene
from rodbench.studies import Cantilever, markdown_table, peers, write_study
from rodbench.studies.study import Option, Study
from rodbench.validation import argument_type

FAMILY_CASES = (("random-smooth", "03"), ("tendril-sweep", "E5"),
                ("paper-special", "semicircles"), ("tip-loaded", "mass-01"))
"""One instance of each family, seed 0 (``L / L_gb`` 2.3, 4.2, 4.4 and 2.6). Of
``random-smooth`` and ``tip-loaded``, rods below ``L / L_gb`` = 3 whose targets turn little
from one edge to the next (0.51 and 0.59 rad at most; the families' others up to 0.86): on
``fig3-n33`` and ``mass-00`` (``L / L_gb`` 5.2 and 5.7) PyElastica's rod stretches by 1.4e-3
and 2.9e-3, and lands up to 1.2e-3 L from rodbench's inextensible one. The tendril of the
paper's section 4.2 (0.92 rad) on the middle rod of its sweep."""
LENGTH = 0.2
"""Length of the rods the family instances are read as, m."""
SLENDERNESS = 200.0
"""``L / r`` of those rods: slender enough that stretching and shear stay below 1e-3 (the
table gives them), stout enough that the axial wave leaves an affordable time step (PyElastica
steps grow as ``n L / r`` per period of the first mode)."""
DENSITY = 1000.0
"""Density of those rods, kg/m^3."""
HOOK_ROD = Rod(youngs_modulus=2e8, radius=1e-3, density=1000.0)
"""The tutorial's soft polymer rod (E = 2e8 Pa, r = 1 mm, rho = 1000 kg/m^3)."""
ELEMENTS_PER_EDGE = 2
"""PyElastica's elements ``n`` per edge of the natural points, up to ``--elements``: the
smooth curve's curvature changes from one interval to the next, and PyElastica converges at
second order once its elements are about as long as the points' spacing (the ``n`` to ``2n``
difference falls 4.1 times from 36 to 144 elements on ``random-smooth/05``, N = 37, and 3.9
times from 32 to 126 on ``paper-special/semicircles``, N = 64)."""
MAX_ELEMENTS = 100
"""Most elements ``n`` (each design is also relaxed at ``2n``): a PyElastica run's steps grow
as ``n L / r``, and the tendril at 400 elements alone takes 70 s."""
REFINED_ELEMENTS = 800
"""Edges of rodbench's refined forward solve of each made rod (:func:`refined_rodbench`)."""
QUICK_CASE = ("random-smooth", "02")
"""The one rod of ``--quick`` (N = 34, ``L / L_gb`` = 1.27)."""
QUICK_ELEMENTS = 12
"""Most elements of ``--quick`` (and 24)."""


@dataclass(frozen=True)
class PeerCase:
    """A design to make: its target (m, clamp first), the rod and a tip mass (kg)."""

    name: str
    target: np.ndarray
    rod: Rod
    tip_mass: float = 0.0


def family_case(family: str, instance: str) -> PeerCase:
    """A family instance (seed 0) as a physical rod of :data:`LENGTH` (module docstring)."""
    problem = make_problem(family, instance, 0)
    target = np.asarray(problem.target, dtype=float)
    dl = LENGTH / (problem.n_nodes - 1)
    edge = float(np.hypot(*np.diff(target, axis=0).T).mean())
    radius = LENGTH / SLENDERNESS
    lgb = dl / problem.dl_over_lgb
    rod = Rod(8.0 * DENSITY * STANDARD_GRAVITY * lgb**3 / radius**2, radius, DENSITY)
    masses = problem.scene.point_masses if problem.scene is not None else ()
    tip = sum(m for _, m in masses) * DENSITY * math.pi * radius**2 * LENGTH
    return PeerCase(f"{family}/{instance}", target * (dl / edge), rod, tip)


def hook_case() -> PeerCase:
    """The tutorial's hook: the shipped natural shape sagged by its rod is the target."""
    natural = files("rodbench") / "data" / "hook_natural.csv"
    return PeerCase("tutorial hook", rodbench.forward(natural, rod=HOOK_ROD).xy, HOOK_ROD)


def landing(relaxed: dict, target: np.ndarray) -> np.ndarray:
    """Distance (m) of the relaxed rod from each target point, at the points' arc lengths."""
    rod_at = CubicSpline(relaxed["sigma"], relaxed["nodes"], axis=0)
    return np.linalg.norm(rod_at(smooth_curve(target).s) - target, axis=1)


def refined_rodbench(natural: np.ndarray, case: PeerCase,
                     n_elements: int = REFINED_ELEMENTS) -> np.ndarray:
    """rodbench's own forward model of the same made rod, refined: its deformed shape at the
    target's arc lengths (m), a check on PyElastica by the other model.

    The smooth curve through ``natural`` is cut into ``n_elements`` equal edges placed as
    PyElastica's elements (:func:`rodbench.studies.peers.clamped_nodes`: the first edge
    straddles the clamp, and the discrete rod, whose first edge is held, is clamped at that
    edge's middle); each edge keeps its direction and the length ``h`` (``rodbench.forward``
    takes equal edges), the rod is the paper's discrete one (``dl_over_lgb`` and a
    nondimensional scene, read node for node), and the deformed nodes are interpolated at the
    target's arc lengths.
    From 200 to 400 and 400 to 800 edges the tutorial hook's shape changes by 5.8e-5 and
    1.5e-5 L (second order).
    """
    nodes, sigma, _ = peers.clamped_nodes(natural, n_elements)
    edges = np.diff(nodes, axis=0)
    angles = np.unwrap(np.arctan2(edges[:, 1], edges[:, 0]))
    h = float(sigma[1] - sigma[0])
    points = rodbench.turning_to_xy(np.diff(angles), theta0=float(angles[0]), dl=h) + nodes[0]
    rod_mass = case.rod.density * math.pi * case.rod.radius**2 * n_elements * h
    scene = Scene(point_masses=[(-1, case.tip_mass / rod_mass)]) if case.tip_mass else None
    deformed = rodbench.forward(points, dl_over_lgb=case.rod.dl_over_lgb(h), scene=scene).xy
    return CubicSpline(sigma, deformed, axis=0)(smooth_curve(case.target).s)


def make_design(case: PeerCase, max_elements: int) -> dict:
    """Design ``case`` with rodbench, make it in PyElastica at ``n`` and ``2n`` elements,
    ``n`` :data:`ELEMENTS_PER_EDGE` per edge of the natural points, at most ``max_elements``.

    Returns
    -------
    dict
        The case (``name``, ``n_nodes``, ``length_over_lgb``, the rod, ``tip_mass_kg``),
        rodbench's answer (``solver``, ``reached``, its own ``max_deviation_over_L`` and the
        design's ``design_s``) and for each of ``n`` and ``2n`` (``coarse``, ``fine``) the
        largest distance from the target over L and in mm, with PyElastica's run
        (:func:`rodbench.studies.peers.relax_natural`, without its nodes); ``n_vs_2n_over_L``,
        the largest distance between the two rods at the target's arc lengths;
        ``refined_rodbench_over_L`` (:func:`refined_rodbench` from the target) and
        ``pyelastica_vs_refined_rodbench_over_L`` (from the ``2n`` rod).
    """
    start = time.perf_counter()
    scene = {"tip_mass": case.tip_mass} if case.tip_mass else None
    result = rodbench.design(case.target, rod=case.rod, scene=scene)
    design_s = time.perf_counter() - start
    length = smooth_curve(case.target).length
    rod = Cantilever(case.rod.youngs_modulus, length, case.rod.radius, case.rod.density,
                     case.rod.gravity)
    n_elements = min(ELEMENTS_PER_EDGE * (result.natural_xy.shape[0] - 1), max_elements)
    runs, rods = {}, {}
    for key, n in (("coarse", n_elements), ("fine", 2 * n_elements)):
        relaxed = peers.relax_natural(result.natural_xy, rod, n,
                                      tip_force=case.tip_mass * case.rod.gravity)
        distance = landing(relaxed, case.target)
        rods[key] = CubicSpline(relaxed["sigma"], relaxed["nodes"], axis=0)
        runs[key] = {"n_elements": n, "max_distance_over_L": float(distance.max() / length),
                     "max_distance_mm": float(distance.max() * 1e3),
                     **{k: v for k, v in relaxed.items() if k not in ("nodes", "sigma")}}
    arcs = smooth_curve(case.target).s
    between = np.linalg.norm(rods["coarse"](arcs) - rods["fine"](arcs), axis=1).max()
    refined = refined_rodbench(result.natural_xy, case)
    agreement = np.linalg.norm(rods["fine"](arcs) - refined, axis=1).max()
    return {
        "name": case.name, "n_nodes": case.target.shape[0], "length_m": length,
        "length_over_lgb": length / case.rod.gravito_bending_length,
        "youngs_modulus": case.rod.youngs_modulus, "radius": case.rod.radius,
        "density": case.rod.density, "tip_mass_kg": case.tip_mass,
        "solver": result.solver, "reached": bool(result.reached),
        "max_deviation_over_L": float(result.max_deviation / length), "design_s": design_s,
        "natural_points": int(result.natural_xy.shape[0]),
        **runs, "n_vs_2n_over_L": float(between / length),
        "refined_rodbench_over_L": float(
            np.linalg.norm(refined - case.target, axis=1).max() / length),
        "pyelastica_vs_refined_rodbench_over_L": float(agreement / length),
    }


def _row(record: dict) -> list[str]:
    coarse, fine = record["coarse"], record["fine"]
    tip = f", tip {record['tip_mass_kg'] * 1e3:.3g} g" if record["tip_mass_kg"] else ""
    return [
        record["name"], str(record["n_nodes"]), f"{record['length_over_lgb']:.2f}",
        f"{record['youngs_modulus']:.3g} Pa, r {record['radius'] * 1e3:.3g} mm, "
        f"L {record['length_m'] * 1e3:.1f} mm{tip}",
        f"{record['max_deviation_over_L']:.1e}", f"{coarse['n_elements']}",
        f"{coarse['max_distance_over_L']:.2e}", f"{fine['max_distance_over_L']:.2e}",
        f"{fine['max_distance_mm']:.3g}", f"{record['n_vs_2n_over_L']:.1e}",
        f"{record['pyelastica_vs_refined_rodbench_over_L']:.1e}",
        f"{max(fine['max_axial_strain'], fine['max_shear_strain']):.1e}",
    ]


def run_peers(elements: int = MAX_ELEMENTS, *, quick: bool = False,
              out: str = "reports/bench") -> dict:
    """The table of where PyElastica's rods land (:func:`make_design` for every case).

    Parameters
    ----------
    elements : int
        Most elements ``n`` of PyElastica's rods (each design also at ``2n``).
    quick : bool
        :data:`QUICK_CASE` alone, at most :data:`QUICK_ELEMENTS`, a smoke test of seconds.
    out : str
        Report folder.

    Raises
    ------
    InputError
        If PyElastica is not installed, or ``elements`` is below 4.
    """
    if peers.load_pyelastica() is None:
        raise InputError(peers.INSTALL_HINT)
    if elements < 4:
        raise InputError(f"--elements must be at least 4, got {elements}")
    cases = ([family_case(*QUICK_CASE)] if quick
             else [family_case(*c) for c in FAMILY_CASES] + [hook_case()])
    n = QUICK_ELEMENTS if quick else elements
    start = time.perf_counter()
    records = [make_design(case, n) for case in cases]
    wall = time.perf_counter() - start
    headers = ["design", "N", "L/L_gb", "rod", "rodbench (made rod)", "n",
               "PyElastica, n", "2n", "2n, mm", "n vs 2n", "2n vs rodbench refined",
               "strain"]
    version = peers.pyelastica_version()
    machine = describe_machine()
    markdown = "\n\n".join([
        "# rodbench peers: PyElastica makes the designs",
        f"Each target designed by `rodbench.design(target, rod=Rod(...))`; PyElastica "
        f"{version} builds the natural shape as the smooth curve through its points "
        f"(clamped at the first point, in the curve's direction) and relaxes it as gravity "
        f"(and a tip load) rises over {peers.RAMP_PERIODS:g} period of the first mode. "
        f"Largest distance from the target's points at their arc lengths, over L: rodbench's "
        f"own (the made rod's, as `design` reports it), PyElastica's rod at n and 2n elements (n = "
        f"{ELEMENTS_PER_EDGE} per edge of the natural points, at most {n}), and in mm; "
        f"`n vs 2n` is the largest distance between PyElastica's two rods over L "
        f"(its discretisation), `2n vs rodbench refined` that between the 2n rod and "
        f"rodbench's forward model of the same smooth curve at {REFINED_ELEMENTS} edges (the "
        f"clamp at the middle of the first), `strain` the largest stretch or shear of the 2n "
        f"rod. "
        f"Family instances (seed 0) read as rods of L = {LENGTH * 1e3:.0f} mm, "
        f"L / r = {SLENDERNESS:g}, {DENSITY:g} kg/m^3 and the Young's modulus of their "
        f"dl / L_gb. {len(records)} designs in {wall:.0f} s.",
        markdown_table(headers, [_row(r) for r in records]),
        "## Machine\n\n" + machine_markdown(machine),
    ])
    data = {"max_elements": n, "elements_per_edge": ELEMENTS_PER_EDGE, "quick": quick,
            "pyelastica_version": version, "ramp_periods": peers.RAMP_PERIODS,
            "rest_tol": peers.REST_TOL, "results": records, "wall_time_s": wall, "machine": machine}
    written = write_study(out, "peers", data, markdown)
    return {"markdown": markdown, "files": [str(p) for p in written], "results": records}


STUDY = Study(
    name="peers",
    help="PyElastica (a continuous Cosserat rod) makes designs: how far each lands from its "
    "target (2 to 2.5 min)",
    description="Design one instance each of random-smooth, tendril-sweep, paper-special and "
    "tip-loaded, read as physical rods, and the tutorial's hook; build each natural shape in "
    "PyElastica as the smooth curve through its points, relax it as gravity rises slowly at n "
    "and 2n elements, and report the largest distance from the target (over L and in mm). "
    "Needs PyElastica (pip install -e \".[peers]\"); 2 to 2.5 minutes on a 2-core machine.",
    run=run_peers,
    options=(Option("--elements", "most elements n of PyElastica's rods (each also at 2n)",
                    argument_type(4), MAX_ELEMENTS, "N"),),
)
