"""What the inverse layer reads of a counted objective: two small protocols.

The fits of :mod:`rodbench.inverse` run the forward model only through a counted objective
(:class:`~rodbench.benchmark.objective.Objective` or the view of a design space,
:class:`~rodbench.benchmark.space.SpaceObjective`), but they need only a few of its members:
these protocols name them, so the inverse layer imports nothing of the benchmark's.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from rodbench.model.design_space import DesignSpace
from rodbench.model.equilibrium import Equilibrium
from rodbench.model.scene import Scene


class TurningObjective(Protocol):
    """A counted objective over the natural turning angles."""

    @property
    def dimension(self) -> int:
        """Number of natural turning angles, N - 2."""
        ...

    @property
    def solved(self) -> bool:
        """The best candidate so far meets the target to round-off."""
        ...

    @property
    def scene(self) -> Scene | None:
        """The scene every candidate is solved in (None: the default)."""
        ...

    def equilibrium(self, natural_turning: np.ndarray) -> Equilibrium:
        """The forward solve of one candidate (counts one)."""
        ...


class ParameterObjective(Protocol):
    """A counted objective over the parameters of a design space."""

    space: DesignSpace

    @property
    def solved(self) -> bool:
        """The best candidate so far meets the target to round-off."""
        ...

    @property
    def scene(self) -> Scene | None:
        """The problem's scene (None: the default)."""
        ...

    def evaluate_parameters(self, p: np.ndarray) -> tuple[Equilibrium, float]:
        """The forward solve of parameters ``p`` and its value (counts one)."""
        ...
