"""Peer solvers for ``bench forward --peers``: PyElastica (Cosserat rods, explicit dynamics).

PyElastica has no static solver: the cantilever is relaxed by damped dynamics (position Verlet,
:class:`elastica.AnalyticalLinearDamper`) until the tip is at rest. All PyElastica code of
rodbench lives in this module; PyElastica is optional (``pip install -e ".[peers]"``).
"""

from __future__ import annotations

import importlib
import math
import time
from types import ModuleType

import numpy as np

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


def _build(ea: ModuleType, rod: Cantilever, n_elements: int, dt: float, damping: float):
    class Simulator(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
        pass

    sim = Simulator()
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
