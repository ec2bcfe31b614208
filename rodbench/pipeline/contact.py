"""Self-contact of a design (docs/physics.md, section 11): the radius it is checked at, and
where the natural, the deformed and the target shape pass through themselves.

:func:`rodbench.design` checks its natural and its deformed shape with
:func:`rodbench.model.contact.self_contact` at the rod's radius: the :class:`~rodbench.Rod`'s
where the material is physical, ``radius_over_dl`` times the edge length where it is given,
else the paper's rods' :data:`~rodbench.defaults.RADIUS_OVER_DL` (stated as assumed). The step
that looks past a contact is :func:`rodbench.pipeline.steps.settle_contact`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rodbench.defaults import RADIUS_OVER_DL
from rodbench.model.contact import SelfContact, self_contact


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


def find_contact(natural_xy: np.ndarray, deformed_xy: np.ndarray, target_xy: np.ndarray,
                  radius: ContactRadius) -> DesignContact:
    """:func:`~rodbench.model.contact.self_contact` of the three shapes at ``radius``."""
    return DesignContact(radius, self_contact(natural_xy, radius.radius),
                         self_contact(deformed_xy, radius.radius),
                         self_contact(target_xy, radius.radius))
