"""Self-contact of a design (docs/physics.md, section 11): report it, and look past it.

:func:`rodbench.design` checks its natural and its deformed shape with
:func:`rodbench.model.contact.self_contact` at the rod's radius: the :class:`~rodbench.Rod`'s
where the material is physical, ``radius_over_dl`` times the edge length where it is given,
else the paper's rods' :data:`~rodbench.defaults.RADIUS_OVER_DL` (stated as assumed). Where the
radius is known and the design passes through itself,
:func:`rodbench.inverse.contact_free.contact_free_design` looks for the closest design clear
of itself that still holds with the stiffness margin.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from rodbench.api.material import RodLike, as_rod
from rodbench.defaults import RADIUS_OVER_DL
from rodbench.errors import InputError
from rodbench.inverse.contact_free import contact_free_design
from rodbench.model.contact import SelfContact, self_contact
from rodbench.validation import check_real


@dataclass(frozen=True)
class ContactRadius:
    """The radius the self-contact check uses, the target's units, and where it comes from:
    ``"rod"`` (the material's), ``"radius_over_dl"`` (given) or ``"assumed"``
    (:data:`~rodbench.defaults.RADIUS_OVER_DL` times ``dl``)."""

    radius: float
    source: str

    @property
    def known(self) -> bool:
        return self.source != "assumed"

    def text(self, dl: float) -> str:
        """The radius in a sentence: whose it is, its value and in units of ``dl``."""
        if self.source == "assumed":
            return (f"the assumed radius {RADIUS_OVER_DL:g} dl = {self.radius:.3g} "
                    "(radius_over_dl, --radius-over-dl, states it)")
        whose = "the rod's radius" if self.source == "rod" else "the radius given"
        return f"{whose} {self.radius:.3g} ({self.radius / dl:.3g} dl)"


def contact_radius(rod: RodLike | None, radius_over_dl: float | None, dl: float) -> ContactRadius:
    """The radius of the check: the rod's, else ``radius_over_dl * dl``, else the assumed one.

    Raises
    ------
    InputError
        When both a rod and ``radius_over_dl`` are given, or it is not positive.
    """
    if rod is not None and radius_over_dl is not None:
        raise InputError("give the radius once: the rod's material has one, so leave out "
                         "radius_over_dl (--radius-over-dl)")
    if rod is not None:
        return ContactRadius(as_rod(rod).radius, "rod")
    if radius_over_dl is not None:
        return ContactRadius(check_real("radius_over_dl", radius_over_dl, "positive") * dl,
                             "radius_over_dl")
    return ContactRadius(RADIUS_OVER_DL * dl, "assumed")


@dataclass(frozen=True)
class DesignContact:
    """Self-contact of a design's natural and deformed shapes.

    Attributes
    ----------
    radius : ContactRadius
        The radius checked and where it comes from.
    natural, deformed, target : SelfContact
        Where each shape passes through itself (the target's units; ``places`` are arc lengths
        from the clamp).
    note : str
        How the answer was changed for contact (empty when it was not).
    """

    radius: ContactRadius
    natural: SelfContact
    deformed: SelfContact
    target: SelfContact
    note: str = ""

    @property
    def found(self) -> bool:
        return self.natural.found or self.deformed.found

    def sentence(self, dl: float) -> str:
        """``"the natural shape passes through itself at the rod's radius ...: 2 places
        (...)"``; empty where neither shape does."""
        parts = [f"the {name} shape passes through itself ({contact.describe()})"
                 for name, contact in (("natural", self.natural), ("deformed", self.deformed))
                 if contact.found]
        if not parts:
            return ""
        return f"{' and '.join(parts)} at {self.radius.text(dl)}"

    def to_dict(self) -> dict[str, Any]:
        return {
            "natural_self_contact": self.natural.found,
            "deformed_self_contact": self.deformed.found,
            "self_contact": {
                "radius": self.radius.radius,
                "radius_source": self.radius.source,
                "natural": self.natural.to_dict(),
                "deformed": self.deformed.to_dict(),
                "target": self.target.to_dict(),
                "note": self.note,
            },
        }


def check_contact(natural_xy: np.ndarray, deformed_xy: np.ndarray, target_xy: np.ndarray,
                  radius: ContactRadius) -> DesignContact:
    """:func:`~rodbench.model.contact.self_contact` of the three shapes at ``radius``."""
    return DesignContact(radius, self_contact(natural_xy, radius.radius),
                         self_contact(deformed_xy, radius.radius),
                         self_contact(target_xy, radius.radius))


def _with(result: Any, contact: DesignContact, verdict: str) -> Any:
    return replace(result, contact=contact, verdict=verdict)


def settle_contact(result: Any, problem: Any, radius: ContactRadius, margin: float,
                   remeasure: Callable[[np.ndarray], Any], avoid: bool = True) -> Any:
    """The design with its :class:`DesignContact` and a verdict that says where it passes
    through itself. Where the radius is known and it does, the closest clear design instead
    (:func:`rodbench.inverse.contact_free.contact_free_design`, measured by
    ``remeasure(natural_turning)``), or the design
    with the sentence that none was found.

    ``result`` is a :class:`rodbench.DesignResult` and ``problem`` its
    :class:`~rodbench.benchmark.problem.Problem` (units of ``dl``).
    """
    dl = result.length / (result.n_nodes - 1)
    contact = check_contact(result.natural_xy, result.deformed, result.target, radius)
    sentence = contact.sentence(dl)
    if not contact.found:
        return _with(result, contact, result.verdict)
    if not radius.known or not avoid:  # avoid false: a design space keeps its design
        return _with(result, contact, _joined(result.verdict, sentence))
    if contact.target.found:
        note = f"{sentence}; the target itself passes through itself: no rod reaches it"
        return _with(result, replace(contact, note=note), _joined(result.verdict, note))
    if problem.scene is not None:
        note = (f"{sentence}; the search for a design free of self-contact models the rod's "
                "own weight only, not this scene, so this is the plain design")
        return _with(result, replace(contact, note=note), _joined(result.verdict, note))
    found = contact_free_design(problem.target, problem.dl_over_lgb, problem.theta0,
                                radius.radius / dl, margin, result.natural_turning,
                                result.target_turning)
    if found is None:
        note = (f"{sentence}; no design free of self-contact was found between it and the "
                "target's own shape, so this is the closest design")
        return _with(result, replace(contact, note=note), _joined(result.verdict, note))
    clear = remeasure(found.natural)
    note = (f"in the plain design {sentence}; answered instead the closest "
            "design found free of self-contact (a line search from that design towards the "
            "target's own shape, then Levenberg-Marquardt with a clearance penalty), holding "
            f"the {margin:.0%} stiffness margin")
    if result.verdict:  # the plain design missed too: the clear one's miss and why come first
        verdict = _joined(clear.verdict, note)
    else:
        verdict = (f"{note}, which misses the target by "
                   f"{clear.max_deviation * clear.length:.3g} in its units "
                   f"({clear.max_deviation:.3g} L; eq. 7 error {clear.error:.3g})")
    clear_contact = replace(check_contact(clear.natural_xy, clear.deformed, clear.target,
                                          radius), note=note)
    return _with(clear, clear_contact, verdict)


def _joined(verdict: str, said: str) -> str:
    return f"{verdict}; {said}" if verdict else said
