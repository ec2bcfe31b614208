"""The closest design clear of self-contact (docs/physics.md, section 11).

Where the exact design of a target passes through itself, every design clear of itself misses
the target (the closed form is unique). Two steps find a close one:

1. :func:`line_search`: along ``natural_t = (1 - t) natural + t turning_target`` from the
   design (``t = 0``) to the target's own shape, the first clear ``t`` of equal steps, then
   bisection towards the last step that was not clear;
2. :func:`polish`: Levenberg-Marquardt on the node residuals of eq. (7) plus a penalty
   ``w max(0, D - d_ij)`` on each pair of natural edges closer than ``D = 2 r (1 + delta)``
   (more than ``pi r`` apart along the rod), a step taken only where the new design stays
   clear at the diameter ``2 r`` and its forward solve is a stable equilibrium.

A design is *clear* when neither its natural nor its deformed shape touches itself and it holds
with the stiffness margin (docs/physics.md, section 9). Where the design the search starts from
keeps to the smoothness rule of the target (:mod:`rodbench.inverse.smoothness`, docs/physics.md,
section 4.3), a clear design keeps to it too and a polish step that breaks it is refused, so a
smooth closest design stays smooth. Lengths are in units of ``dl``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rodbench.defaults import CONTACT_FREE_BISECTIONS, CONTACT_FREE_STEPS
from rodbench.inverse.margin import assess_margin
from rodbench.inverse.smoothness import SmoothRule
from rodbench.model import _contact_kernels as contact_kernels
from rodbench.model.contact import self_contact
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.geometry import turning_to_xy, turning_to_xy_jacobian
from rodbench.model.inextensible import solve_static
from rodbench.model.metrics import error_eq7, node_residuals
from rodbench.model.sensitivity import residual_jacobian

CLEARANCE = 0.1
"""``delta``: the penalty acts from ``2 r (1 + delta)``, a tenth of a diameter before contact,
so that a step meets the penalty's slope before it reaches the wall."""
PENALTY = 10.0
"""``w``: penalty per unit of ``dl`` inside the clearance, against node residuals over ``L``
(units of ``L``): ten times a residual of the same length."""
MAX_TURNING = 0.95 * np.pi
"""Largest natural turning angle a step of :func:`polish` may reach: a turning angle is one
only inside ``(-pi, pi)``, and a step beyond it is refused like one that touches."""
POLISH_ITERATIONS = 40
"""Levenberg-Marquardt iterations of :func:`polish` (each one forward solve and its Jacobian,
more where a step is refused)."""


@dataclass(frozen=True)
class Candidate:
    """A design and how it fares: ``clear`` and its eq. (7) error."""

    natural: np.ndarray
    clear: bool
    error: float
    t: float = 1.0


@dataclass(frozen=True)
class ContactFreeRod:
    """The problem in units of ``dl``: target, ``dl/L_gb``, clamp angle, radius, margin, and
    the smoothness rule a design keeps to (None: none)."""

    target: np.ndarray
    dl_over_lgb: float
    theta0: float
    radius: float
    margin: float
    rule: SmoothRule | None = None

    def smooth(self, natural: np.ndarray) -> bool:
        return self.rule is None or self.rule.allows(natural)

    def solve(self, natural: np.ndarray, ratio: float | None = None) -> Equilibrium:
        return solve_static(natural, self.dl_over_lgb if ratio is None else ratio, self.theta0)

    def touches(self, natural: np.ndarray, deformed: np.ndarray) -> bool:
        return (self_contact(turning_to_xy(natural, self.theta0), self.radius).found
                or self_contact(deformed, self.radius).found)

    def judge(self, natural: np.ndarray, t: float = 1.0) -> Candidate:
        """Clear: holds with the margin, neither shape touches itself and it keeps to the
        rule."""
        check = assess_margin(natural, self.dl_over_lgb, self.margin, self.solve)
        eq = check.nominal
        clear = bool(check.holds and not self.touches(natural, eq.xy) and self.smooth(natural))
        error = float(error_eq7(eq.xy, self.target)) if eq.ok else np.inf
        return Candidate(natural, clear, error, t)


def line_search(rod: ContactFreeRod, start: np.ndarray, end: np.ndarray) -> Candidate | None:
    """The first clear ``t`` of :data:`~rodbench.defaults.CONTACT_FREE_STEPS` steps from
    ``start`` towards ``end``, bisected :data:`~rodbench.defaults.CONTACT_FREE_BISECTIONS`
    times towards the last step that was not; None when no step is clear."""

    def at(t: float) -> Candidate:
        return rod.judge((1.0 - t) * start + t * end, t)

    low, found = 0.0, None
    for t in np.linspace(0.0, 1.0, CONTACT_FREE_STEPS + 1)[1:]:
        found = at(float(t))
        if found.clear:
            break
        low = float(t)
    if found is None or not found.clear:
        return None
    for _ in range(CONTACT_FREE_BISECTIONS):
        middle = at(0.5 * (low + found.t))
        if middle.clear:
            found = middle
        else:
            low = middle.t
    return found


def _penalty(rod: ContactFreeRod, natural: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Penalty residuals ``w (D - d_ij)`` of the natural edge pairs closer than ``D`` and
    their Jacobian: ``d d_ij = u . (dp - dq)`` at the closest points ``p``, ``q`` (``u`` the
    unit vector from ``q`` to ``p``; the closest parameters are stationary)."""
    reach = 2.0 * rod.radius * (1.0 + CLEARANCE)
    xy = turning_to_xy(natural, rod.theta0)
    near = self_contact(xy, 0.5 * reach)
    jac_xy = turning_to_xy_jacobian(natural, rod.theta0)[:, :, 4:]
    rows, values = [], []
    for (i, j), d in zip(near.pairs, near.distance, strict=True):
        _, s, t = contact_kernels.segment_distance(*xy[i], *xy[i + 1], *xy[j], *xy[j + 1])
        p = xy[i] + s * (xy[i + 1] - xy[i])
        q = xy[j] + t * (xy[j + 1] - xy[j])
        u = (p - q) / max(d, 1e-12)
        dp = (1 - s) * jac_xy[i] + s * jac_xy[i + 1]
        dq = (1 - t) * jac_xy[j] + t * jac_xy[j + 1]
        rows.append(-PENALTY * (u @ (dp - dq)))
        values.append(PENALTY * (reach - d))
    n = natural.size
    return np.array(values).reshape(-1), np.array(rows).reshape(-1, n)


def _system(rod: ContactFreeRod, natural: np.ndarray,
            eq: Equilibrium) -> tuple[np.ndarray, np.ndarray]:
    """Residuals (eq. 7's node residuals, then the penalty) and their Jacobian."""
    values, rows = _penalty(rod, natural)
    residual = np.concatenate([node_residuals(eq.xy, rod.target), values])
    jacobian = np.vstack([residual_jacobian(eq, natural, rod.dl_over_lgb), rows])
    return residual, jacobian


def polish(rod: ContactFreeRod, start: Candidate) -> Candidate:
    """Levenberg-Marquardt from a clear ``start`` on eq. (7)'s residuals and the clearance
    penalty, each step kept only where the design stays clear of contact with a stable forward
    solve and the sum of squares falls; the result is judged again (the margin) and returned
    where it is clear and closer than ``start``, else ``start``."""
    natural = start.natural.copy()
    eq = rod.solve(natural)
    residual, jacobian = _system(rod, natural, eq)
    damping = 1e-3
    for _ in range(POLISH_ITERATIONS):
        gradient = jacobian.T @ residual
        normal = jacobian.T @ jacobian
        step = np.linalg.solve(normal + damping * np.diag(np.diag(normal) + 1e-12), -gradient)
        trial = natural + step
        keeps = np.abs(trial).max() < MAX_TURNING and rod.smooth(trial)
        trial_eq = rod.solve(trial) if keeps else None
        if trial_eq is not None and trial_eq.ok and not rod.touches(trial, trial_eq.xy):
            trial_residual, trial_jacobian = _system(rod, trial, trial_eq)
            if trial_residual @ trial_residual < residual @ residual:
                natural, eq, residual, jacobian = trial, trial_eq, trial_residual, trial_jacobian
                damping = max(damping / 3.0, 1e-9)
                continue
        damping *= 4.0
        if damping > 1e8:
            break
    polished = rod.judge(natural, start.t)
    return polished if polished.clear and polished.error < start.error else start


def contact_free_design(target: np.ndarray, dl_over_lgb: float, theta0: float, radius: float,
                        margin: float, natural: np.ndarray,
                        target_turning: np.ndarray) -> Candidate | None:
    """The closest clear design found: :func:`line_search` from ``natural`` to
    ``target_turning``, then :func:`polish`; None when the line search finds none. Where
    ``natural`` keeps to the smoothness rule of ``target_turning``, so does the answer."""
    rule = SmoothRule.of(target_turning)
    rod = ContactFreeRod(target, dl_over_lgb, theta0, radius, margin,
                         rule if rule.allows(natural) else None)
    found = line_search(rod, np.asarray(natural, float), np.asarray(target_turning, float))
    return None if found is None else polish(rod, found)
