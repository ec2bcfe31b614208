"""The verdict of a design: empty when it reaches its target, else how far it misses and why.

One place for the wording, so that :func:`rodbench.design`, ``rodbench design`` and the
self-contact step say a miss the same way. A verdict's first line says it in at most
:data:`HEADLINE_CHARS` characters: the miss in the target's units and over ``L`` and the reason
in a few words (no rod holds the target, the loaded rod settles elsewhere, the budget was
spent, the solver stopped short); the lines after it give the details (the eq. 7 error against
its tolerance, the reason in full, what else was found).
"""

from __future__ import annotations

import numpy as np

from rodbench.benchmark.solver import SolveResult
from rodbench.inverse.reach import reaches
from rodbench.pipeline.closed_form import ClosedForm

UNITS_HINT_DL_OVER_LGB = 1.0
"""``dl / L_gb`` above which the verdict asks whether the shape's units are the material's: a
rod whose every edge is longer than its gravito-bending length holds almost no shape but a
hanging one (docs/physics.md, section 2)."""
HEADLINE_CHARS = 200
"""The longest first line of a verdict."""


def miss_words(deviation: float, length: float) -> str:
    """``misses the target by D in its units (d L)``: the largest node distance ``deviation``
    (over ``L``) in the target's units and over ``L``."""
    return f"misses the target by {deviation * length:.3g} in its units ({deviation:.3g} L)"


def worded(headline: str, details: str) -> str:
    """A verdict: ``headline`` on the first line (cut to :data:`HEADLINE_CHARS` characters),
    ``details`` on the lines after it."""
    if len(headline) > HEADLINE_CHARS:
        headline = headline[:HEADLINE_CHARS - 3] + "..."
    return f"{headline}\n{details}" if details else headline


def headline_of(verdict: str) -> str:
    """A verdict's first line."""
    return verdict.split("\n", 1)[0]


def details_of(verdict: str) -> str:
    """A verdict's lines after the first (empty where it has one line)."""
    return verdict.partition("\n")[2]


def reason_of(verdict: str) -> str:
    """The reason in a few words of a verdict's first line (after the miss)."""
    return headline_of(verdict).split("): ", 1)[-1]


def verdict_of(error: float, deviation: float, tolerance: float, closed_form: ClosedForm,
               solved: SolveResult, dl_over_lgb: float, converged: bool = True) -> str:
    """Empty when the design reaches the target (:func:`rodbench.inverse.reach.reaches`:
    eq. 7 error within ``tolerance``, the loaded rod ``converged``); else the miss (largest node
    distance ``deviation`` over ``L``, and in the target's units) and why: no rod holds the
    target, the loaded rod settles elsewhere (``closed_form.note``), the budget was spent, or
    the solver stopped short. Above :data:`UNITS_HINT_DL_OVER_LGB` it asks whether the shape's
    units are the material's."""
    if reaches(error, tolerance, converged):
        return ""
    notes = f" ({solved.message})" if solved.message else ""
    if closed_form.held_note:  # a held family is tried member by member: it shows no more
        reason = ("no rod can hold it" if closed_form.held_note.startswith("no rod can")
                  else "no member tried is stable, reached and holds the margin")
        why = closed_form.held_note
    elif not closed_form.stable:
        reason = "no rod can hold it"
        why = f"no rod can hold it as a stable equilibrium at dl/L_gb = {dl_over_lgb:.4g}"
    elif not closed_form.reached:
        reason = "not reached, the loaded rod settles elsewhere"
        why = f"not reached: {closed_form.note}"
    elif solved.status == "budget":
        reason = "the budget was spent"
        why = reason + notes
    else:
        reason = "the solver stopped short"
        why = reason + notes
    if not converged:
        why += "; the loaded rod's forward solve did not converge"
    headline = f"{miss_words(deviation, closed_form.length)}: {reason}"
    if dl_over_lgb > UNITS_HINT_DL_OVER_LGB:
        headline += f"; dl/L_gb = {dl_over_lgb:.3g}: are the units the material's?"
        why += (f"; dl/L_gb = {dl_over_lgb:.4g} is more than a rod of this length holds: are "
                "the shape's units those of the material (a shape drawn in millimetres with "
                "an SI material makes dl 1000 times too long)?")
    return worded(headline, f"eq. 7 error {error:.3g}, tolerance {tolerance:.3g}: {why}")


def joined(verdict: str, said: str, headline: str = "") -> str:
    """``said`` appended to ``verdict``'s details; where the verdict is empty, ``said`` as the
    details under ``headline`` (``said`` alone without one)."""
    if verdict:
        return f"{verdict}; {said}" if "\n" in verdict else worded(verdict, said)
    return worded(headline, said) if headline else said


def written_words(reached: bool, natural_turning: np.ndarray, n_evals: int, solver: str,
                  message: str) -> str:
    """What ``design`` wrote, named as it is: the design; the straight rod (a budget spent
    before the solver evaluated one, where no rod holds the target); the closed-form design
    answered instead; a design no search refined; or the closest design found."""
    if reached:
        return "wrote the design"
    if not np.any(natural_turning):
        return "wrote the straight rod: the budget ended before a design was evaluated"
    if message.endswith("the closed-form design answered instead"):
        return "wrote the closed-form design: the budget ended before the search evaluated one"
    if n_evals == 0:  # no search ran (statics in a scene): the closed form, as it is
        return f"wrote the {solver} design, which no search refined"
    return "wrote the closest design found"
