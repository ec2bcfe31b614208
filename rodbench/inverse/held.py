"""Designs for a rod held at both ends: the family of exact designs and a choice within it.

This module designs a held rod (target in, natural shape out); :mod:`rodbench.model.held`
solves one forward.

The far support's reaction is unknown (docs/physics.md, section 10), so the closed form of
section 4 leaves it free: with the reaction ``R = (R_x, R_y)`` acting at the far node like a
point force, and for a clamped far end the moment ``M`` there, the moment at node j is

    tau_j = M - sum_{l=j}^{e} (V_l cos(theta_l) + H_l sin(theta_l)
                               + R_x sin(theta_l) - R_y cos(theta_l)),

``e = N-3`` clamped (the last edge is held, its equation is the support's) and ``e = N-2``
with ``M = 0`` pinned. Every reaction gives a natural shape
``kappabar_j = kappa_j - tau_j / (b_j s_j)``, ``s_j = 1 + kappa_j^2 / 4``, that holds the target
in equilibrium: a family of dimension 3 (clamped) or 2 (pinned), affine in ``p = (R_x, R_y[,
M])``. A criterion picks one member:

- ``least-stress``: the least sum of squared bending moments once assembled,
  ``sum_j (b_j (kappa_j - kappabar_j))^2 = sum_j (tau_j / s_j)^2``;
- ``straightest``: the natural shape closest to straight, ``sum_j kappabar_j^2`` (the natural
  curvatures ``2 tan(phi_j / 2)`` of the natural turning angles ``phi_j``; to second order in
  the angles, ``sum_j phi_j^2``).

Both are linear least-squares problems in ``p``, solved exactly. A member is kept when it is
stable (the inertia of the bordered Hessian at the target), reached (the forward solve of
:func:`rodbench.model.held.solve_held` lands on the target within the tolerance of
eq. 7) and holds the stiffness margin (docs/physics.md, section 9); otherwise the members on
growing shells of the criterion around its optimum are tried, best first.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rodbench.defaults import CRITERIA
from rodbench.inverse.held_stability import stable_candidates
from rodbench.inverse.margin import assess_margin
from rodbench.inverse.reach import reaches
from rodbench.model.held import held_stability
from rodbench.model.metrics import error_eq7
from rodbench.model.scene import Scene
from rodbench.model.scene_static import solve_scene

SHELLS = (0.02, 0.05, 0.1, 0.2, 0.4, 0.8)
"""Radii of the shells searched around the optimum, in units of the criterion's root value at
zero reaction (``sqrt(Q(0))``): a member at radius ``r`` has ``Q = Q* + r^2 Q(0)``."""
DIRECTIONS = 12
"""Directions tried on each shell: the ``2 k`` axes of the criterion's metric and seeded random
ones."""
FAR_END_TOL = 1e-6
"""Largest distance, over ``L``, between the target's far node and the support (and, clamped,
difference of its last edge's angle, radians) for a target that meets the support."""


@dataclass(frozen=True)
class ReactionFamily:
    """The affine family ``tau = base + G p`` of a target held at both ends (module docstring).

    Attributes
    ----------
    theta : ndarray, shape (N-1,)
        The target's edge angles.
    kappa, s, b : ndarray, shape (N-2,)
        Its curvatures, ``1 + kappa^2 / 4`` and the stiffness at each interior node.
    base : ndarray, shape (N-2,)
        The moments at zero reaction.
    gain : ndarray, shape (N-2, k)
        Their derivatives by ``p = (R_x, R_y[, M])``.
    """

    theta: np.ndarray
    kappa: np.ndarray
    s: np.ndarray
    b: np.ndarray
    base: np.ndarray
    gain: np.ndarray

    @property
    def dimension(self) -> int:
        """The family's dimension: 3 clamped, 2 pinned."""
        return self.gain.shape[1]

    def natural(self, p: np.ndarray) -> np.ndarray:
        """The natural turning angles of member ``p``, ``2 atan(kappabar / 2)``."""
        kappabar = self.kappa - (self.base + self.gain @ p) / (self.b * self.s)
        return 2.0 * np.arctan(0.5 * kappabar)

    def criterion(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """``(C, d)`` with the criterion ``Q(p) = |C p - d|^2`` (module docstring)."""
        if name == "least-stress":
            return self.gain / self.s[:, None], -self.base / self.s
        scale = self.b * self.s
        return self.gain / scale[:, None], self.kappa - self.base / scale


def held_family(turning: np.ndarray, theta0: float, dl_over_lgb: float,
                scene: Scene) -> ReactionFamily:
    """The family of exact designs of the target ``turning`` (clamp angle ``theta0``) held
    by ``scene``'s far support (module docstring)."""
    turning = np.asarray(turning, dtype=float)
    theta = theta0 + np.concatenate(([0.0], np.cumsum(turning)))
    loads = scene.loads(turning.size + 2, dl_over_lgb)
    sin_t, cos_t = np.sin(theta[1:]), np.cos(theta[1:])
    clamped = scene.support == "clamped-clamped"
    end = turning.size - (1 if clamped else 0)  # edges 1..end carry an equation
    load = loads.vertical[1:] * cos_t + loads.horizontal[1:] * sin_t

    def beyond(values: np.ndarray) -> np.ndarray:
        out = np.zeros(turning.size)
        out[:end] = np.cumsum(values[:end][::-1])[::-1]
        return out

    base = -beyond(load)
    columns = [-beyond(sin_t), beyond(cos_t)]
    if clamped:
        columns.append(np.ones(turning.size))
    kappa = 2.0 * np.tan(0.5 * turning)
    return ReactionFamily(theta, kappa, 1.0 + 0.25 * kappa**2, np.asarray(loads.stiffness, float),
                      base, np.column_stack(columns))


@dataclass(frozen=True)
class HeldMember:
    """One member of the family and how it fares.

    Attributes
    ----------
    criterion : str
        The criterion it was chosen by.
    parameters : ndarray, shape (k,)
        ``(R_x, R_y[, M])``: the far support's force (units ``EI / dl^2``, as
        ``info["reaction"]`` of the forward solve) and, clamped, its moment (``EI / dl``).
    value : float
        The criterion's value.
    natural : ndarray, shape (N-2,)
        Its natural turning angles.
    stable, reached, margin_held : bool
        Stable at the target, its forward solve lands on the target, and it holds the margin.
    error : float
        Eq. (7) error of its forward solve against the target (inf where it failed).
    """

    criterion: str
    parameters: np.ndarray
    value: float
    natural: np.ndarray
    stable: bool
    reached: bool
    margin_held: bool
    error: float

    @property
    def kept(self) -> bool:
        return self.stable and self.reached and self.margin_held

    def to_dict(self) -> dict:
        return {"criterion": self.criterion, "reaction": self.parameters[:2].tolist(),
                "moment": float(self.parameters[2]) if self.parameters.size == 3 else None,
                "value": self.value, "stable": self.stable, "reached": self.reached,
                "margin_held": self.margin_held, "error": self.error}


@dataclass(frozen=True)
class HeldDesign:
    """The design of a held target: the chosen member and each criterion's best.

    Attributes
    ----------
    dimension : int
        The family's dimension (3 clamped, 2 pinned).
    criterion : str
        The criterion used.
    chosen : HeldMember
        Its best kept member, or its optimum where none was kept (``chosen.kept`` false).
    members : tuple of HeldMember
        The best kept member of every criterion, the chosen one first (each reproduces the
        target).
    tried : int
        Members examined for the chosen criterion.
    stable_tried, reached_tried : int
        How many of them were stable at the target, and stable and reached.
    stable_members : bool or None
        The family's stability test (:mod:`rodbench.inverse.held_stability`), run where no
        member of the shells was kept: whether any member holds the target stably; None where
        it was not run.
    """

    dimension: int
    criterion: str
    chosen: HeldMember
    members: tuple[HeldMember, ...] = field(default_factory=tuple)
    tried: int = 0
    stable_tried: int = 0
    reached_tried: int = 0
    stable_members: bool | None = None

    @property
    def note(self) -> str:
        """Where no member was kept (empty otherwise): that no rod holds the target stably
        where the family's stability test shows it, else what was tried."""
        if self.chosen.kept:
            return ""
        if self.stable_members is False:
            return ("no rod can hold it as a stable equilibrium: the family's stability test "
                    "finds no member of the family of exact designs stable at the target")
        has = ("; the family has stable members (its stability test), none of those tried "
               "reached" if self.stable_members else "")
        return (f"no member tried of the family of exact designs was stable, reached and "
                f"holding the margin: tried {self.tried} members ({self.stable_tried} stable at "
                f"the target, {self.reached_tried} of them reached){has}; this is the "
                f"{self.criterion} optimum")

    def to_dict(self) -> dict:
        return {"family_dimension": self.dimension, "criterion": self.criterion,
                "reaction": self.chosen.to_dict(), "members_tried": self.tried,
                "members_stable": self.stable_tried, "members_reached": self.reached_tried,
                "stable_members": self.stable_members,
                "members": [m.to_dict() for m in self.members]}


def _candidates(c: np.ndarray, d: np.ndarray, seed: int = 0) -> list[np.ndarray]:
    """The optimum of ``|C p - d|^2`` then members on the shells of :data:`SHELLS` around it,
    in order of the criterion."""
    optimum = np.linalg.lstsq(c, d, rcond=None)[0]
    metric = c.T @ c
    values, vectors = np.linalg.eigh(metric)
    floor = max(values.max(), 1e-300) * 1e-12
    whiten = vectors / np.sqrt(np.maximum(values, floor))  # p = whiten u: |C p|^2 = |u|^2
    k = c.shape[1]
    rng = np.random.default_rng(seed)
    axes = np.vstack([np.eye(k), -np.eye(k)])
    extra = rng.standard_normal((max(DIRECTIONS - 2 * k, 0), k))
    directions = np.vstack([axes, extra / np.linalg.norm(extra, axis=1, keepdims=True)])
    root = max(float(np.linalg.norm(d)), 1e-12)
    out = [optimum]
    for radius in SHELLS:
        out.extend(optimum + root * radius * (whiten @ u) for u in directions)
    return out


def _examine(family: ReactionFamily, name: str, p: np.ndarray, value: float, target: np.ndarray,
             dl_over_lgb: float, scene: Scene, margin: float, tolerance: float) -> HeldMember:
    """A member with its stability, its reach and its margin (forward solves only where the
    previous test passed)."""
    natural = family.natural(p)
    stable = bool(np.all(np.abs(natural) < np.pi)
                  and held_stability(family.theta, natural, p[:2], dl_over_lgb, scene)[0])
    reached = held = False
    error = np.inf
    if stable:
        def solve(nat: np.ndarray, ratio: float):
            return solve_scene(nat, ratio, family.theta[0], scene)

        check = assess_margin(natural, dl_over_lgb, 0.0, solve)
        error = error_eq7(check.nominal.xy, target) if check.nominal.ok else np.inf
        reached = reaches(error, tolerance)
        held = reached and (margin == 0.0
                            or assess_margin(natural, dl_over_lgb, margin, solve).holds)
    return HeldMember(name, p, value, natural, stable, reached, held, float(error))


def choose(family: ReactionFamily, name: str, target: np.ndarray, dl_over_lgb: float,
           scene: Scene, margin: float, tolerance: float,
           keep: Callable[[HeldMember], bool] = lambda m: m.kept,
           ) -> tuple[HeldMember, tuple[HeldMember, ...]]:
    """The best member by criterion ``name`` that ``keep`` accepts, trying the shells of
    :func:`_candidates` in order; the optimum itself where none is kept. Also the members
    examined, in order."""
    c, d = family.criterion(name)
    examined: list[HeldMember] = []
    for p in _candidates(c, d):
        member = _examine(family, name, p, float(np.sum((c @ p - d) ** 2)), target,
                          dl_over_lgb, scene, margin, tolerance)
        examined.append(member)
        if keep(member):
            return member, tuple(examined)
    return examined[0], tuple(examined)


def design_held(
    turning: np.ndarray, theta0: float, target: np.ndarray, dl_over_lgb: float, scene: Scene,
    criterion: str = "least-stress", margin: float = 0.0, tolerance: float = 1e-9,
) -> HeldDesign:
    """The design of a target held at both ends by ``scene``, chosen by ``criterion``.

    Parameters
    ----------
    turning : array_like, shape (N-2,)
        The target's turning angles.
    theta0 : float
        Clamp angle.
    target : array_like, shape (N, 2)
        The target's nodes in units of ``dl``, node 0 at the origin.
    dl_over_lgb : float
        Edge length over the gravito-bending length.
    scene : Scene
        A ``clamped-clamped`` or ``clamped-pinned`` scene whose support the target meets.
    criterion : {"least-stress", "straightest"}
        The criterion of the module docstring.
    margin : float
        The stiffness margin a kept member holds (docs/physics.md, section 9).
    tolerance : float
        Eq. (7) error within which a member's forward solve reaches the target.

    Returns
    -------
    HeldDesign
        The chosen member (``chosen.kept`` false where no member examined was kept: then the
        criterion's optimum) and the best kept member of each criterion.
    """
    if criterion not in CRITERIA:
        raise ValueError(f"criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")
    family = held_family(turning, theta0, dl_over_lgb, scene)
    chosen, examined = choose(family, criterion, target, dl_over_lgb, scene, margin, tolerance)
    exists = None
    if not chosen.kept:
        c, d = family.criterion(criterion)
        exists, towards = stable_candidates(family, chosen.parameters, dl_over_lgb, scene)
        for p in towards:
            member = _examine(family, criterion, p, float(np.sum((c @ p - d) ** 2)), target,
                              dl_over_lgb, scene, margin, tolerance)
            examined += (member,)
            if member.kept:
                chosen = member
                break
    members = [chosen] if chosen.kept else []
    for other in CRITERIA:
        if other != criterion and chosen.kept:
            member, _ = choose(family, other, target, dl_over_lgb, scene, margin, tolerance)
            members += [member] if member.kept else []
    return HeldDesign(family.dimension, criterion, chosen, tuple(members), len(examined),
                      sum(m.stable for m in examined), sum(m.reached for m in examined), exists)


def far_end_miss(theta: np.ndarray, scene: Scene) -> float:
    """How far the target's far end is from the support: its far node's distance over ``L``
    and, clamped, its last edge's angle difference, the larger."""
    length = float(theta.size)
    point = np.array([np.cos(theta).sum(), np.sin(theta).sum()]) / length
    miss = float(np.hypot(*(point - np.array(scene.far_end[:2]))))
    if scene.support == "clamped-clamped":
        miss = max(miss, abs(float(theta[-1]) - scene.far_end[2]))
    return miss
