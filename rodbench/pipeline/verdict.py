"""The verdict of a design: empty when it reaches its target, else how far it misses and why.

One place for the wording, so that :func:`rodbench.design`, ``rodbench design`` and the
self-contact step say a miss the same way: the miss in the target's units and over ``L``, the
eq. (7) error against its tolerance, then the reason (no rod holds the target, the loaded rod
settles elsewhere, the budget was spent, or the solver stopped short).
"""

from __future__ import annotations

from rodbench.benchmark.solver import SolveResult
from rodbench.pipeline.closed_form import ClosedForm

UNITS_HINT_DL_OVER_LGB = 1.0
"""``dl / L_gb`` above which the verdict asks whether the shape's units are the material's: a
rod whose every edge is longer than its gravito-bending length holds almost no shape but a
hanging one (docs/physics.md, section 2)."""


def verdict_of(error: float, deviation: float, tolerance: float, closed_form: ClosedForm,
            solved: SolveResult, dl_over_lgb: float) -> str:
    """Empty when the design reaches the target (eq. 7 error within ``tolerance``); else the
    miss (largest node distance ``deviation`` over ``L``, and in the target's units) and why:
    no rod holds the target, the loaded rod settles elsewhere (``closed_form.note``), the
    budget was spent, or the solver stopped short. Above :data:`UNITS_HINT_DL_OVER_LGB` it asks
    whether the shape's units are the material's."""
    if error <= tolerance:
        return ""
    notes = f" ({solved.message})" if solved.message else ""
    if closed_form.held_note:  # a held family is tried member by member: it shows no more
        why = closed_form.held_note
    elif not closed_form.stable:
        why = f"no rod can hold it as a stable equilibrium at dl/L_gb = {dl_over_lgb:.4g}"
    elif not closed_form.reached:
        why = f"not reached: {closed_form.note}"
    elif solved.status == "budget":
        why = "the budget was spent" + notes
    else:
        why = "the solver stopped short" + notes
    if dl_over_lgb > UNITS_HINT_DL_OVER_LGB:
        why += (f"; dl/L_gb = {dl_over_lgb:.4g} is more than a rod of this length holds: are "
                "the shape's units those of the material (a shape drawn in millimetres with "
                "an SI material makes dl 1000 times too long)?")
    return (f"misses the target by {deviation * closed_form.length:.3g} in its units "
            f"({deviation:.3g} L; eq. 7 error {error:.3g}, tolerance {tolerance:.3g}): {why}")


def joined(verdict: str, said: str) -> str:
    """``said`` appended to ``verdict`` (or alone where the verdict is empty)."""
    return f"{verdict}; {said}" if verdict else said
