"""Search ranges of solver hyperparameters, declared beside their defaults, for tuning.

A solver's ``search_space`` maps parameter names to a :class:`Range` (a number between two
bounds, optionally on a log scale, optionally an integer) or a :class:`Choice` (one of a few
values). ``rodbench tune`` turns them into Optuna distributions.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Range:
    """A number in ``[low, high]``; ``log`` samples on a log scale, ``integer`` rounds."""

    low: float
    high: float
    log: bool = False
    integer: bool = False

    def __post_init__(self) -> None:
        if not self.low < self.high or (self.log and self.low <= 0):
            raise ValueError(f"bad range [{self.low}, {self.high}] (log={self.log})")

    def distribution(self, optuna: Any) -> Any:
        """The Optuna distribution of this range."""
        if self.integer:
            return optuna.distributions.IntDistribution(int(self.low), int(self.high), log=self.log)
        return optuna.distributions.FloatDistribution(self.low, self.high, log=self.log)


@dataclass(frozen=True)
class Choice:
    """One of ``options``."""

    options: tuple[Any, ...]

    def distribution(self, optuna: Any) -> Any:
        """The Optuna distribution of this choice."""
        return optuna.distributions.CategoricalDistribution(self.options)
