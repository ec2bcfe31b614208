"""Peer solvers for ``bench forward --peers`` and ``bench peers``: PyElastica (Cosserat rods).

PyElastica has no static solver: a rod is relaxed by damped dynamics (position Verlet,
:class:`elastica.AnalyticalLinearDamper`) until it is at rest. ``bench forward --peers`` drops a
straight cantilever (:func:`relax_cantilever`); ``bench peers`` builds a designed natural shape
and raises gravity slowly (:func:`relax_natural`). All PyElastica code of rodbench lives in this
module; PyElastica is optional (``pip install -e ".[peers]"``).
"""

from __future__ import annotations

import importlib
import importlib.metadata
import logging
import math
import time
from types import ModuleType
from typing import Any

import numpy as np

from rodbench.model.continuum import smooth_curve
from rodbench.studies import Cantilever

INSTALL_HINT = 'PyElastica is not installed; for the peer comparison: pip install -e ".[peers]"'

SHEAR_OVER_YOUNG = 1.0 / 3.0
"""Shear modulus over Young's modulus: Poisson's ratio 0.5, PyElastica's default."""
DT_SAFETY = 0.85
"""Time step over the explicit stability limit of the stiffest (shear-rotation) mode: 2e-6 s
(1.15 times the limit) diverged within 0.04 s for the benchmark rod, 1.47e-6 s relaxed."""
FIRST_MODE = 1.875104**2
"""``omega_1 sqrt(rho A L^4 / EI)`` of a cantilever (Euler-Bernoulli)."""


def load_pyelastica() -> ModuleType | None:
    """The ``elastica`` package of PyElastica, or None when it is not installed."""
    try:
        module = importlib.import_module("elastica")
    except ImportError:
        return None
    return module if hasattr(module, "CosseratRod") else None


def pyelastica_version() -> str:
    """The installed PyElastica's version (its distribution's metadata)."""
    return importlib.metadata.version("pyelastica")


def time_step(rod: Cantilever, n_elements: int) -> float:
    """Explicit time step for ``rod`` cut into ``n_elements`` elements, in s.

    The stiffest modes are the shear-rotation mode of one element, ``omega = 2 c_G / r``, and
    the axial wave across one element, ``omega = 2 c_E / dl``; position Verlet is stable for
    ``dt < 2 / omega``. Returns ``DT_SAFETY`` times the smaller limit.
    """
    c_shear = math.sqrt(SHEAR_OVER_YOUNG * rod.youngs_modulus / rod.density)
    c_axial = math.sqrt(rod.youngs_modulus / rod.density)
    dl = rod.length / n_elements
    return DT_SAFETY * min(rod.radius / c_shear, dl / c_axial)


def critical_damping(rod: Cantilever) -> float:
    """Uniform damping constant (1/s) critically damping the first bending mode: ``2 omega_1``."""
    area = math.pi * rod.radius**2
    inertia = math.pi * rod.radius**4 / 4.0
    omega_1 = FIRST_MODE * math.sqrt(
        rod.youngs_modulus * inertia / (rod.density * area * rod.length**4)
    )
    return 2.0 * omega_1


def _simulator(ea: ModuleType):
    """A PyElastica simulator with constraints, forcing and damping."""

    class Simulator(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
        pass

    return Simulator()


def _build(ea: ModuleType, rod: Cantilever, n_elements: int, dt: float, damping: float):
    sim = _simulator(ea)
    cosserat = ea.CosseratRod.straight_rod(
        n_elements,
        np.zeros(3),
        np.array([1.0, 0.0, 0.0]),
        np.array([0.0, 0.0, 1.0]),
        rod.length,
        rod.radius,
        rod.density,
        youngs_modulus=rod.youngs_modulus,
        shear_modulus=SHEAR_OVER_YOUNG * rod.youngs_modulus,
    )
    sim.append(cosserat)
    sim.constrain(cosserat).using(
        ea.OneEndFixedBC, constrained_position_idx=(0,), constrained_director_idx=(0,)
    )
    sim.add_forcing_to(cosserat).using(
        ea.GravityForces, acc_gravity=np.array([0.0, -rod.gravity, 0.0])
    )
    sim.dampen(cosserat).using(
        ea.AnalyticalLinearDamper, uniform_damping_constant=damping, time_step=dt
    )
    sim.finalize()
    return sim, cosserat


def relax_cantilever(
    rod: Cantilever,
    n_elements: int = 60,
    *,
    tip_speed_tol: float = 1e-5,
    check_every: int = 1000,
    max_steps: int = 20_000_000,
    dt: float | None = None,
    damping: float | None = None,
) -> dict:
    """Relax a straight horizontal cantilever under gravity in PyElastica.

    Node 0 and the director of the first element are fixed (``OneEndFixedBC``), gravity acts
    along ``-y``, and a uniform analytical linear damper removes the kinetic energy. Every
    ``check_every`` steps the tip speed is compared with ``tip_speed_tol``.

    Parameters
    ----------
    rod : Cantilever
        The physical rod.
    n_elements : int
        Number of elements (``n_elements + 1`` nodes).
    tip_speed_tol : float
        At rest when the tip speed is below this, m/s.
    check_every : int
        Time steps between checks.
    max_steps : int
        Give up after this many steps.
    dt, damping : float, optional
        Time step (s) and uniform damping constant (1/s); default :func:`time_step` and
        :func:`critical_damping`.

    Returns
    -------
    dict
        ``wall_s`` (set-up and stepping, after any compilation), ``steps``, ``simulated_s``,
        ``dt_s``, ``damping_per_s``, ``tip_over_L`` (x, y), ``tip_speed`` (m/s), ``at_rest``.

    Raises
    ------
    ImportError
        If PyElastica is not installed.
    """
    ea = load_pyelastica()
    if ea is None:
        raise ImportError(INSTALL_HINT)
    dt = time_step(rod, n_elements) if dt is None else float(dt)
    damping = critical_damping(rod) if damping is None else float(damping)
    start = time.perf_counter()
    sim, cosserat = _build(ea, rod, n_elements, dt, damping)
    stepper = ea.PositionVerlet()
    t = np.float64(0.0)
    steps = 0
    speed = math.inf
    while steps < max_steps:
        for _ in range(min(check_every, max_steps - steps)):
            t = stepper.step(sim, t, dt)
        steps += min(check_every, max_steps - steps)
        speed = float(np.linalg.norm(cosserat.velocity_collection[:, -1]))
        if not math.isfinite(speed) or speed < tip_speed_tol:
            break
    wall = time.perf_counter() - start
    tip = cosserat.position_collection[:2, -1] / rod.length
    return {
        "wall_s": wall,
        "steps": steps,
        "simulated_s": float(t),
        "dt_s": dt,
        "damping_per_s": damping,
        "tip_over_L": [float(tip[0]), float(tip[1])],
        "tip_speed": speed,
        "tip_speed_tol": tip_speed_tol,
        "at_rest": bool(math.isfinite(speed) and speed < tip_speed_tol),
    }


def warm_up(rod: Cantilever, n_elements: int = 60, steps: int = 10) -> float:
    """Run a few steps so that PyElastica's Numba kernels are compiled; returns the wall time."""
    start = time.perf_counter()
    relax_cantilever(rod, n_elements, max_steps=steps, check_every=steps)
    return time.perf_counter() - start


RAMP_PERIODS = 1.0
"""Gravity (and a tip load) rise over this many periods ``2 pi / omega_1`` of the first bending
mode, as ``(1 - cos(pi t / T)) / 2``: slowly beside the critically damped first mode, so that
the rod follows its loading branch from the natural shape."""
DIVERGED = 100.0
"""A node faster than this many rod lengths per ``1 / omega_1`` means the time step diverged."""
REST_TOL = 1e-6
"""At rest when the largest node speed over ``omega_1`` (the distance still to go of a mode
decaying at the rate ``omega_1``) is below this fraction of the rod's length."""


def rotary_inertia_factor(rod: Cantilever, dl: float) -> float:
    """Factor on each element's rotational inertia that keeps its rotation modes well below
    the axial wave, ``omega = 2 c_E / dl`` (the time step's limit).

    With the inertia ``rho I dl`` of a solid element the shear-rotation mode is
    ``omega = 2 c_G / r`` (:func:`time_step`), above the axial wave once ``dl > r c_E / c_G``,
    and the bending-rotation mode of neighbouring elements turning in turn is about
    ``2 sqrt(2) c_E / dl``. Both scale as ``1 / sqrt(factor)``; the statics do not depend on the
    inertia, so a larger one changes how the rod settles, not where. Returns
    ``max(8, 2 (dl / r)^2)``: the two modes at most 0.41 and 0.5 times the axial wave. At the
    axial wave, a straight 20-element rod of ``dl = 2.5 r`` diverged; at 0.58 and 0.71 times
    it, the curled tendril of ``bench peers`` at 100 elements of ``dl = 2 r`` did.
    """
    return max(8.0, 2.0 * (dl / rod.radius) ** 2)


def natural_time_step(rod: Cantilever, dl: float, factor: float) -> float:
    """:data:`DT_SAFETY` times the explicit limit ``2 / omega`` of the stiffest mode, the
    shear-rotation mode with the inertia raised by ``factor`` or the axial wave, in s."""
    c_shear = math.sqrt(SHEAR_OVER_YOUNG * rod.youngs_modulus / rod.density)
    c_axial = math.sqrt(rod.youngs_modulus / rod.density)
    return DT_SAFETY * min(rod.radius * math.sqrt(factor) / c_shear, dl / c_axial)


def clamped_nodes(points: np.ndarray, n_elements: int) -> tuple[np.ndarray, np.ndarray, float]:
    """PyElastica's nodes on the smooth curve through ``points``, clamped at its first point.

    PyElastica's ``OneEndFixedBC`` holds node 0 and the director of element 0; the first bending
    strain is at node 1, so the rod it models is clamped at the middle of element 0, in that
    element's direction (clamped at node 0, a straight cantilever of 20 elements sags 9.6% short
    of ``w L^4 / 8 EI``; at the middle, 0.02% short). The
    nodes are therefore at arc lengths ``sigma_j = (j - 1/2) h``, ``h = L / (n - 1/2)``, along the
    smooth curve (:func:`rodbench.model.continuum.smooth_curve`) of length ``L``: element 0
    straddles the first point, node 0 on the curve's extension before it, and the chord of
    element 0 is the curve's tangent there to ``O(h^2)``.

    Returns
    -------
    nodes : ndarray, shape (n + 1, 2)
    sigma : ndarray, shape (n + 1,)
        The nodes' arc lengths (the material coordinate, 0 at the clamp).
    length : float
        ``L``, the arc length of the curve from its first point to its last.
    """
    curve = smooth_curve(points)
    h = curve.length / (n_elements - 0.5)
    sigma = (np.arange(n_elements + 1) - 0.5) * h
    return curve.xy(sigma), sigma, curve.length


def _planar_rod(ea: ModuleType, nodes: np.ndarray, rod: Cantilever, factor: float):
    """A Cosserat rod through ``nodes`` in the x-y plane, stress-free there, its rotational
    inertia raised by ``factor``."""
    n = nodes.shape[0] - 1
    position = np.zeros((3, n + 1))
    position[:2] = nodes.T
    tangent = np.diff(position, axis=1)
    tangent /= np.linalg.norm(tangent, axis=0)
    normal = np.array([0.0, 0.0, 1.0])
    directors = np.zeros((3, 3, n))
    directors[0] = normal[:, None]
    directors[1] = np.cross(tangent.T, normal).T
    directors[2] = tangent
    logging.disable(logging.WARNING)  # its inertia of a thin rod is "smaller than tolerance"
    try:
        cosserat = ea.CosseratRod.straight_rod(
            n, position[:, 0], tangent[:, 0], normal, float(np.linalg.norm(
                np.diff(position, axis=1), axis=0).sum()), rod.radius, rod.density,
            youngs_modulus=rod.youngs_modulus,
            shear_modulus=SHEAR_OVER_YOUNG * rod.youngs_modulus,
            position=position, directors=directors,
        )
    finally:
        logging.disable(logging.NOTSET)
    cosserat.compute_internal_forces_and_torques(np.float64(0.0))
    cosserat.rest_kappa[:] = cosserat.kappa
    cosserat.mass_second_moment_of_inertia[:] *= factor
    cosserat.inv_mass_second_moment_of_inertia[:] /= factor
    return cosserat


def _ramped_loads(ea: ModuleType) -> type:
    """The forcing that raises gravity on every node and a force on the last node together,
    by the factor ``(1 - cos(pi t / ramp)) / 2`` up to ``t = ramp``, then 1."""

    class RampedLoads(ea.NoForces):
        def __init__(self, gravity: float, tip_force: float, ramp: float) -> None:
            super().__init__()
            self.gravity, self.tip_force, self.ramp = gravity, tip_force, ramp

        def apply_forces(self, system: Any, time: float = 0.0) -> None:
            factor = 0.5 - 0.5 * math.cos(math.pi * min(1.0, float(time) / self.ramp))
            system.external_forces[1] -= factor * self.gravity * system.mass
            system.external_forces[1, -1] -= factor * self.tip_force

    return RampedLoads


def relax_natural(
    points: np.ndarray,
    rod: Cantilever,
    n_elements: int,
    *,
    tip_force: float = 0.0,
    ramp_periods: float = RAMP_PERIODS,
    rest_tol: float = REST_TOL,
    max_steps: int = 20_000_000,
) -> dict:
    """Build the smooth curve through ``points`` as a stress-free Cosserat rod, clamp it at its
    first point and raise gravity slowly until it is at rest.

    The rod (:func:`clamped_nodes`, ``n_elements`` elements) is stress-free in the natural
    shape (rest curvatures from its directors, rest lengths from its nodes); gravity along
    ``-y`` on every node and ``tip_force`` (N, along ``-y``) on the last node rise together over
    ``ramp_periods`` periods of the first bending mode ``omega_1`` of the straight rod
    (:func:`critical_damping`), a uniform damper critically damps that mode, and the run stops
    when the largest node speed over ``omega_1`` is below ``rest_tol`` L after the ramp. Element
    rotational inertias are raised by :func:`rotary_inertia_factor`, the time step is
    :func:`natural_time_step`.

    Parameters
    ----------
    points : array_like, shape (M, 2)
        The natural shape in m, the clamp's point first.
    rod : Cantilever
        The material and radius; its ``length`` is not used (the curve's is).
    n_elements : int
        Number of elements.

    Returns
    -------
    dict
        ``nodes`` (n + 1, 2) at rest and ``sigma`` (their arc lengths from the clamp along the
        natural curve), ``length`` (m), ``steps``, ``simulated_s``, ``dt_s``, ``wall_s``,
        ``inertia_factor``, ``at_rest``, ``max_axial_strain`` and ``max_shear_strain`` (of the
        rod at rest: how far it is from inextensible and unshearable).

    Raises
    ------
    ImportError
        If PyElastica is not installed.
    """
    ea = load_pyelastica()
    if ea is None:
        raise ImportError(INSTALL_HINT)
    start = time.perf_counter()
    nodes, sigma, length = clamped_nodes(points, n_elements)
    material = Cantilever(rod.youngs_modulus, length, rod.radius, rod.density, rod.gravity)
    dl = float(sigma[1] - sigma[0])
    factor = rotary_inertia_factor(material, dl)
    dt = natural_time_step(material, dl, factor)
    omega_1 = critical_damping(material) / 2.0
    ramp = ramp_periods * 2.0 * math.pi / omega_1
    sim = _simulator(ea)
    cosserat = _planar_rod(ea, nodes, material, factor)
    sim.append(cosserat)
    sim.constrain(cosserat).using(
        ea.OneEndFixedBC, constrained_position_idx=(0,), constrained_director_idx=(0,)
    )
    sim.add_forcing_to(cosserat).using(_ramped_loads(ea), gravity=rod.gravity,
                                       tip_force=tip_force, ramp=ramp)
    sim.dampen(cosserat).using(ea.AnalyticalLinearDamper,
                               uniform_damping_constant=2.0 * omega_1, time_step=dt)
    sim.finalize()
    stepper = ea.PositionVerlet()
    check_every = max(1, int(0.05 * ramp / ramp_periods / dt))
    t = np.float64(0.0)
    steps = 0
    at_rest = False
    while steps < max_steps:
        for _ in range(check_every):
            t = stepper.step(sim, t, dt)
        steps += check_every
        speed = float(np.abs(cosserat.velocity_collection).max())
        if not math.isfinite(speed) or speed > DIVERGED * omega_1 * length:
            break
        if t > ramp and speed / omega_1 < rest_tol * length:
            at_rest = True
            break
    return {
        "nodes": cosserat.position_collection[:2].T.copy(),
        "sigma": sigma,
        "length": length,
        "steps": steps,
        "simulated_s": float(t),
        "dt_s": dt,
        "wall_s": time.perf_counter() - start,
        "inertia_factor": factor,
        "at_rest": at_rest,
        "max_axial_strain": float(np.abs(cosserat.dilatation - 1.0).max()),
        "max_shear_strain": float(np.abs(cosserat.sigma[:2]).max()),
    }
