"""The problem-family plug-in contract and its registry.

A family is a small class with a ``name`` and a one-line ``description``: its
:meth:`ProblemFamily.instances` lists the instance ids, and :meth:`ProblemFamily.build` makes
one instance from an id and a seed, deterministically. Families register with the
:func:`register_family` decorator or, from other installed packages, through the entry-point
group ``rodbench.problems``; the built-in ones are the modules of :mod:`rodbench.problems`.
"""

from __future__ import annotations

from typing import ClassVar

from rodbench.benchmark.problem import Problem
from rodbench.benchmark.registry import Registry
from rodbench.errors import InputError

ENTRY_POINT_GROUP = "rodbench.problems"


class ProblemFamily:
    """Base class of problem families.

    Class attributes
    ----------------
    name : str
        Registry name, e.g. ``"random-smooth"``; problem ids read ``name/instance@seed``.
    description : str
        One line on what the family holds.
    best_known : dict
        Instance -> ``(error, how it was found)``: the lowest eq. (7) error known for
        instances without an exact answer; the report shows each solver's gap to it.
    """

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    best_known: ClassVar[dict[str, tuple[float, str]]] = {}

    def instances(self) -> list[str]:
        """Instance ids, in a fixed order."""
        raise NotImplementedError

    def build(self, instance: str, seed: int) -> Problem:
        """Instance ``instance`` drawn with ``seed``; the same arguments give the same problem.

        Called by :meth:`make` with a known instance id only.
        """
        raise NotImplementedError

    def make(self, instance: str, seed: int = 0) -> Problem:
        """Instance ``instance`` drawn with ``seed``.

        Raises
        ------
        InputError
            When the family has no instance ``instance``, listing the ones it has.
        """
        known = self.instances()
        if instance not in known:
            raise InputError(
                f"family {self.name!r} has no instance {instance!r}; instances: {', '.join(known)}"
            )
        return self.build(instance, int(seed))


family_registry: Registry[type[ProblemFamily]] = Registry(
    "problem family", "rodbench.problems", ENTRY_POINT_GROUP
)
"""The families: the public modules of :mod:`rodbench.problems` and the entry-point group."""
register_family = family_registry.register
"""Class decorator that registers a problem family under its ``name``."""


def get_family(name: str) -> ProblemFamily:
    """The registered family ``name``, instantiated.

    Raises
    ------
    InputError
        When no family of that name is registered, listing the ones that are.
    """
    if name not in family_registry:
        raise InputError(f"no problem family {name!r}; families: {', '.join(family_registry)}")
    return family_registry[name]()
