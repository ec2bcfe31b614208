"""The Python API: what the ``design``, ``forward`` and ``designable`` commands do, as functions.

A user-facing layer only: shapes in and out (CSV paths or (N, 2) arrays in the user's units and
frame), the material and the scene in the user's units, validation, and one call into the
library per public function: :func:`design` into the design pipeline
(:mod:`rodbench.pipeline`), :func:`designable` into its designability search, :func:`forward`
into the forward model, :func:`load_results` and :func:`write_report` into the runner's store
and the report. The commands are thin wrappers of these functions, so both share one code
path and the same error sentences.
"""

from rodbench.api.deformed import ForwardResult, forward
from rodbench.api.designable_range import designable
from rodbench.api.natural import design
from rodbench.api.results import load_results, write_report
from rodbench.pipeline.designability import Designability
from rodbench.pipeline.result import DesignResult

__all__ = ["DesignResult", "Designability", "ForwardResult", "design", "designable", "forward",
           "load_results", "write_report"]
