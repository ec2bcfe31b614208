"""What the benchmark holds, as rows: families, suites, a family's instances, solvers.

``rodbench list`` prints these; from Python they are the same rows to filter or tabulate.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from rodbench.benchmark.family import get_family
from rodbench.benchmark.solver import solver_registry
from rodbench.benchmark.suites import SUITES, Suite, family_names


@dataclass(frozen=True)
class FamilyEntry:
    """A problem family: its name, how many instances it has, what it poses."""

    name: str
    n_instances: int
    description: str


@dataclass(frozen=True)
class InstanceEntry:
    """An instance of a family: ``family/instance`` (what ``show`` takes), its node count and
    its description."""

    name: str
    n_nodes: int
    description: str


@dataclass(frozen=True)
class SolverEntry:
    """A registered solver, or a namespace of solvers (``ng:NAME``).

    ``names`` says, for a namespace, which names it takes; it is ``None`` for a solver.
    """

    name: str
    family: str
    available: bool
    requires: tuple[str, ...]
    parameters: Mapping[str, Any]
    names: str | None = None


def list_families() -> list[FamilyEntry]:
    """The registered problem families, the built-in ones first in their order.

    Returns
    -------
    list of FamilyEntry
        Name, number of instances and description of each family.
    """
    return [FamilyEntry(name, len(family.instances()), family.description)
            for name, family in ((name, get_family(name)) for name in family_names())]


def list_suites() -> list[Suite]:
    """The named, versioned suites (:data:`rodbench.benchmark.suites.SUITES`), in order.

    Returns
    -------
    list of Suite
        Each with its ``label`` (``NAME@vVERSION``), ``members`` and ``description``.
    """
    return list(SUITES.values())


def list_instances(family: str) -> list[InstanceEntry]:
    """The instances of one family, each generated to read its size and description.

    Parameters
    ----------
    family : str
        A registered family's name.

    Returns
    -------
    list of InstanceEntry
        One per instance, in the family's order.

    Raises
    ------
    InputError
        When no family has that name (the sentence lists them).
    """
    source = get_family(family)
    entries = []
    for instance in source.instances():
        problem = source.make(instance)
        entries.append(InstanceEntry(problem.name, problem.n_nodes, problem.description))
    return entries


def list_solvers() -> list[SolverEntry]:
    """The registered solvers by name, then the registered namespaces of solvers.

    Returns
    -------
    list of SolverEntry
        Name, family, availability here (and what it needs), default parameters; a
        namespace's entry is named ``PREFIX:NAME`` and says in ``names`` which names it takes.
    """
    entries = [_entry(name, solver_registry[name]) for name in solver_registry]
    entries.extend(_entry(f"{prefix}:NAME", base, base.names)
                   for prefix, base in solver_registry.namespaces.items())
    return entries


def _entry(name: str, cls: Any, names: str | None = None) -> SolverEntry:
    return SolverEntry(name, cls.family, bool(cls.available()), tuple(cls.requires),
                       dict(cls.parameters), names)
