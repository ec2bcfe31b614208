"""The paper's extensible dynamic discrete-elastic-rod (DER) model (paper section 2.1).

The rod starts at rest in its natural shape, clamped at node 0 with its first edge at angle
``theta0`` (paper assumptions 1-2), and falls under gravity: implicit Euler (paper eq. 3a-3c)
with viscous damping ``F_damp = -c M qdot``, each step solved by Newton with the exact banded
Hessian of the stretching (eq. 1) and bending (eq. 2) energies, factored by a band Cholesky in
``O(N)``. The simulation stops when the free end moves slower than a threshold (paper
assumption 4).

Units: lengths ``dl``, energies ``EI / dl``, masses ``rho A dl``, time
``T = sqrt(rho A dl^4 / EI)`` (so speeds are in ``dl / T = sqrt(EI / (rho A dl^2))``, which is
6.7 m/s for the paper's default rod: E = 1.78e7 Pa, r = 1 mm, rho = 1000 kg/m^3, dl = 1 cm).
Stretching stiffness ``k_s = EA dl^2 / EI = 4 / (r/dl)^2``; gravity per unit mass
``gamma = (dl / L_gb)^3 / 2``. As ``r/dl -> 0`` the equilibrium tends to that of the
inextensible model :func:`rodbench.model.inextensible.solve_static`.

Defaults (all from the slowest mode of the rod, ``L = N - 1``)::

    omega = sqrt((3.516 / L^2)^2 + gamma / L)     first cantilever bending frequency plus a
                                                  pendulum term for gravity-dominated rods
    damping c = 2 omega                           critical damping of that mode
    time_step h = 0.25 / omega                    ~25 steps per period of the slowest mode;
                                                  implicit Euler damps the faster modes
    tip_speed_tol = 1e-7 * omega * L              the free end moving 1e-7 of the rod length
                                                  per 1/omega (the paper's 1e-6 m/s is
                                                  1e-7 to 5e-7 of this for its rods)

With critical damping the slowest mode decays like ``exp(-omega t)``: a rod relaxes in about
``20 / omega``, i.e. 70-150 steps (3-5 Newton iterations each) whatever its length.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from rodbench.errors import InputError
from rodbench.model import _der_kernels as kernels
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.held import check_reach, far_end_path
from rodbench.model.parameters import gravity_weight
from rodbench.model.scene import NodeLoads, Scene
from rodbench.validation import check_scalar, check_turning

CANTILEVER_EIGENVALUE = 3.516
"""``(beta_1 L)^2`` of the first clamped-free mode: ``omega_1 = 3.516 sqrt(EI / (rho A L^4))``."""
DAMPING_FACTOR = 2.0
"""Default damping ``c`` over ``omega``: critical damping of the slowest mode."""
STEP_FACTOR = 0.25
"""Default time step ``h`` times ``omega``."""
TIP_SPEED_FACTOR = 1e-7
"""Default tip-speed threshold over ``omega * L`` (dl/T)."""
MAX_STEPS = 20000
"""Default time-step limit (a relaxation with the defaults takes a few hundred)."""
MIN_STEPS = 5
"""Steps always taken before the tip speed is tested (the rod starts at rest)."""
MAX_NEWTON = 30
"""Newton iterations per time step before the step is halved."""
RESIDUAL_TOL = 1e-3
"""Loose static check: largest force of the potential over the weight scale, see ``residual``."""
FORCE_FLOOR = 1e-11
"""Round-off floor of the force scale, times ``(1 + k_s) N`` (matters only for near-zero g)."""
STABLE_TOL = 1e-13
"""Smallest Cholesky pivot of the potential's Hessian, over its largest diagonal, counted as
positive (the stretching stiffness makes the largest diagonal ``~ 2 k_s``)."""


HELD_RAMP = 80.0
"""Duration of each stage of a held far end's path, times ``1 / omega``: bringing the far end
to its support, then raising the loads (about 320 time steps each)."""

TIP_MASS_SHARE = 0.2427
"""Share of a cantilever's own mass that moves with its tip in its first mode (Rayleigh):
``omega^2 = 3 EI / (L^3 (M + 0.2427 rho A L))`` with a tip mass ``M``."""


def slowest_frequency(n_nodes: int, dl_over_lgb: float, tip_mass: float = 0.0) -> float:
    """Estimate of the slowest angular frequency of the rod, in ``1 / T``.

    ``omega = sqrt((3.516 / L^2)^2 + gamma / L)``, ``L = N - 1``: the first clamped-free
    bending mode of a straight rod, plus a pendulum term ``gamma / L`` (gravity per unit mass
    over length) that dominates for rods much longer than ``L_gb``. A point mass ``tip_mass``
    (a fraction of the rod's own mass) lowers the bending term by
    ``0.2427 / (0.2427 + tip_mass)`` (:data:`TIP_MASS_SHARE`).
    """
    length = n_nodes - 1.0
    gamma = gravity_weight(dl_over_lgb)
    bending = (CANTILEVER_EIGENVALUE / length**2) ** 2
    if tip_mass > 0.0:
        bending *= TIP_MASS_SHARE / (TIP_MASS_SHARE + tip_mass)
    return math.sqrt(bending + gamma / length)


def simulate_der(
    natural_turning: np.ndarray,
    dl_over_lgb: float,
    theta0: float = 0.0,
    *,
    radius_over_dl: float = 0.1,
    time_step: float | None = None,
    damping: float | None = None,
    tip_speed_tol: float | None = None,
    max_steps: int | None = None,
    scene: Scene | None = None,
) -> Equilibrium:
    """Rest shape of the extensible DER rod after dynamic relaxation under gravity.

    Parameters
    ----------
    natural_turning : array_like, shape (N-2,)
        Natural (undeformed) turning angles, each in ``(-pi, pi)``; rest edge lengths are all
        ``dl``.
    dl_over_lgb : float
        Edge length over the gravito-bending length (paper eq. 5), positive.
    theta0 : float
        Orientation of the clamped first edge.
    radius_over_dl : float, default 0.1
        Rod radius over edge length (the paper's 1 mm / 1 cm); sets the stretching stiffness
        ``EA dl^2 / EI = 4 / radius_over_dl^2``.
    time_step : float, optional
        Nominal implicit Euler step ``h`` in units of ``T``; default ``0.25 / omega`` (see the
        module docstring for ``omega``). Failed steps are halved and regrown automatically.
    damping : float, optional
        Viscous damping rate ``c`` (``F_damp = -c M qdot``) in ``1 / T``; default
        ``2 omega``.
    tip_speed_tol : float, optional
        Stop once the free end moves slower than this, in ``dl / T`` (paper assumption 4);
        default ``1e-7 omega (N - 1)``.
    max_steps : int, optional
        Time-step limit; default 20000.
    scene : Scene, optional
        A scene (docs/physics.md, section 10): stiffness and weight profiles (the stretching
        stiffness of an edge scales with the mean weight factor of its nodes, its
        cross-section for one density), point masses (inertia and weight), point forces, the
        gravity scale and the far end's support. With a free far end the loads are applied
        at once, as gravity is. A held far end holds node ``N-1`` (pinned) or its whole last
        edge, nodes ``N-2`` and ``N-1`` (clamped, as node 0's first edge is), and follows the
        static solver's path in time: over ``80 / omega`` the far end is brought from where
        the natural shape puts it to its support with no load, then over ``80 / omega`` every
        load rises linearly from zero. The default (None) is the paper's model, unchanged.

    Returns
    -------
    Equilibrium
        ``xy`` are the final node coordinates (edges are slightly stretched, ``|e| != 1``) and
        ``turning`` the signed angles between consecutive edges. ``iterations`` counts time
        steps. ``residual`` is the largest entry of the gradient of the potential (the static
        force residual, units ``EI / dl^2``) over the rod's weight ``gamma (N - 1.5)`` plus a
        round-off floor ``1e-11 (1 + k_s) N``. ``converged`` means the tip-speed criterion was
        met and ``residual <= 1e-3`` (a momentary rest that is no equilibrium is not
        converged). ``stable`` means converged and the banded Hessian of the potential (no
        mass term) is positive definite: every Cholesky pivot is above 1e-13 of its largest
        diagonal entry. ``info`` holds ``time`` (simulated, units ``T``), ``time_step``,
        ``damping``, ``tip_speed_tol``, ``omega``, ``max_strain`` (largest ``||e| - 1|``),
        ``tip_speed``, ``newton_iterations``, ``step_halvings``, ``smallest_pivot`` and
        ``step_failed`` (a step failed even at ``1e-8 h``). With a held far end
        ``tip_speed`` is the speed of the fastest free node (the rule stops once it is below
        ``tip_speed_tol``, after the path), and ``info["reaction"]`` the force the support
        exerts on the rod, ``sum_k dE/dX_k`` over the held nodes (units ``EI / dl^2``, as
        :func:`~rodbench.model.held.solve_held`'s).

    Raises
    ------
    InputError
        For turning angles that are not finite or not in ``(-pi, pi)``, fewer than 3 nodes,
        a non-positive or non-finite ``dl_over_lgb``, ``radius_over_dl``, ``time_step``,
        ``damping`` (zero allowed) or ``tip_speed_tol``, a non-finite ``theta0``, a
        ``max_steps`` that is not a positive integer, or a held far end that leaves no free
        node or that the rod cannot reach.
    """
    natural = check_turning(natural_turning)
    ratio = check_scalar("dl_over_lgb", dl_over_lgb, True)
    theta0 = check_scalar("theta0", theta0, False)
    radius = check_scalar("radius_over_dl", radius_over_dl, True)
    n_nodes = natural.size + 2
    gamma = gravity_weight(ratio)
    ks = 4.0 / radius**2
    point_mass = 0.0 if scene is None else sum(m for _, m in scene.point_masses)
    omega = slowest_frequency(n_nodes, ratio, point_mass)
    h = STEP_FACTOR / omega if time_step is None else check_scalar("time_step", time_step, True)
    if damping is None:
        c = DAMPING_FACTOR * omega
    else:
        c = check_scalar("damping", damping, False)
        if c < 0.0:
            raise InputError(f"damping must be zero or positive, got {c!r}")
    if tip_speed_tol is None:
        v_tol = TIP_SPEED_FACTOR * omega * (n_nodes - 1)
    else:
        v_tol = check_scalar("tip_speed_tol", tip_speed_tol, True)
    if max_steps is None:
        max_steps = MAX_STEPS
    elif (
        isinstance(max_steps, bool) or not isinstance(max_steps, int | np.integer) or max_steps < 1
    ):
        raise InputError(f"max_steps must be a positive integer, got {max_steps!r}")
    max_steps = int(max_steps)

    xy = np.empty((n_nodes, 2))
    stats = np.empty(kernels.N_STATS)
    held: dict[str, list[float]] = {}
    if scene is None or scene.is_default:
        kernels.relax(
            natural, theta0, gamma, ks, h, c, v_tol, max_steps, MIN_STEPS, MAX_NEWTON, xy, stats
        )
        load = gamma * (n_nodes - 1.5)
    else:
        nodes = _scene_nodes(scene, n_nodes, ratio)
        free, path = _far_end(natural, theta0, scene)
        ramp = 0.0 if free == n_nodes else HELD_RAMP / omega
        kernels.relax_scene(natural, theta0, ks, nodes.weight, nodes.bend, nodes.stretch,
                            nodes.force, nodes.mass, free, path, ramp, h, c, v_tol, max_steps,
                            MIN_STEPS, MAX_NEWTON, xy, stats)
        load = float(np.abs(nodes.weight[2:]).sum() + np.abs(nodes.force[2:]).sum())
        if free < n_nodes:
            held["reaction"] = _reaction(xy, natural, ks, nodes, free).tolist()
    turning = np.empty(natural.size)
    kernels.turning_from_positions(xy, turning)
    scale = load + FORCE_FLOOR * (1.0 + ks) * n_nodes
    residual = float(stats[kernels.STATIC_GRADIENT_MAX]) / scale
    converged = bool(stats[kernels.TIP_CRITERION_MET]) and residual <= RESIDUAL_TOL
    pivot = float(stats[kernels.SMALLEST_PIVOT])
    return Equilibrium(
        turning=turning,
        xy=xy,
        converged=converged,
        stable=converged and pivot > STABLE_TOL,
        iterations=int(stats[kernels.STEPS]),
        residual=residual,
        theta0=theta0,
        info={
            "time": float(stats[kernels.TIME]),
            "time_step": h,
            "damping": c,
            "tip_speed_tol": v_tol,
            "omega": omega,
            "max_strain": float(stats[kernels.MAX_STRAIN]),
            "tip_speed": float(stats[kernels.TIP_SPEED]),
            "newton_iterations": int(stats[kernels.NEWTON_ITERATIONS]),
            "step_halvings": int(stats[kernels.STEP_HALVINGS]),
            "smallest_pivot": pivot,
            "step_failed": bool(stats[kernels.STEP_FAILED]),
            **held,
        },
    )


def _scene_nodes(scene: Scene, n_nodes: int, dl_over_lgb: float) -> NodeLoads:
    """The scene per node (:meth:`Scene.node_loads`)."""
    if not isinstance(scene, Scene):
        raise InputError(f"scene must be a rodbench.Scene, got {type(scene).__name__}")
    return scene.node_loads(n_nodes, dl_over_lgb)


def _far_end(natural: np.ndarray, theta0: float, scene: Scene) -> tuple[int, np.ndarray]:
    """The first held node ``F`` and the far end's path of
    :func:`~rodbench.model.held.far_end_path` (zeros for a free far end, ``F = N``).

    Pinned, ``F = N - 1``; clamped, ``F = N - 2``: the whole last edge is held. At least one
    node (node 2) must stay free.
    """
    n_nodes = natural.size + 2
    if scene.support == "clamped-free":
        return n_nodes, np.zeros(6)
    clamped = scene.support == "clamped-clamped"
    free = n_nodes - (2 if clamped else 1)
    if free < 3:
        raise InputError(f"a {scene.support} rod of {n_nodes} nodes has no free node between "
                         f"its supports; give it at least {5 if clamped else 4}")
    path = far_end_path(natural, theta0, scene)
    check_reach(path, natural, clamped)
    return free, path


def _reaction(xy: np.ndarray, natural: np.ndarray, ks: float, nodes: NodeLoads,
              free: int) -> np.ndarray:
    """The support's force on the rod at rest, ``R = sum_{k >= F} dE/dX_k`` over the held
    nodes: what balances the potential's pull on them (units ``EI / dl^2``)."""
    n_nodes = xy.shape[0]
    grad = np.empty(2 * (n_nodes - 2))
    kappabar = 2.0 * np.tan(0.5 * natural)
    kernels.gradient_hessian(xy, kappabar, ks, nodes.weight, nodes.bend, nodes.stretch,
                             nodes.force, grad, np.empty((1, kernels.BW + 1)), False)
    return grad[2 * (free - 2):].reshape(-1, 2).sum(axis=0)


def paper_equilibrium(eq: Equilibrium) -> Equilibrium:
    """A :func:`simulate_der` result judged by the paper's stopping rule alone.

    Converged when no time step failed and the free end came to rest (paper assumption 4)::

        converged = not step_failed and tip_speed < tip_speed_tol
        stable    = converged and smallest_pivot > STABLE_TOL

    The static force check of :func:`simulate_der` (``residual`` at most
    :data:`RESIDUAL_TOL` of the rod's weight) is dropped: short sub-rods of stiff rods come
    to rest at the right shape (within about 1e-7 dl) without meeting it, and penalising them
    steers searches to wrong angles. This is what the counted objective's DER model counts as
    a converged, stable run.

    Parameters
    ----------
    eq : Equilibrium
        A result of :func:`simulate_der` (its ``info`` holds ``step_failed``, ``tip_speed``,
        ``tip_speed_tol`` and ``smallest_pivot``).

    Returns
    -------
    Equilibrium
        ``eq`` with ``converged`` and ``stable`` by the rule above; the rest unchanged.
    """
    info = eq.info
    converged = not info["step_failed"] and info["tip_speed"] < info["tip_speed_tol"]
    return dataclasses.replace(
        eq, converged=converged, stable=converged and info["smallest_pivot"] > STABLE_TOL
    )
