"""The Python API: what the ``design`` and ``forward`` commands do, as functions.

:func:`design` and :func:`forward` take shapes as CSV paths or (N, 2) arrays in the user's
units and frame and answer in them; the commands are thin wrappers of these functions, so both
share one code path and the same error sentences. :func:`load_results` and
:func:`write_report` read run folders and write their report.
"""

from rodbench.api.design import DesignResult, design
from rodbench.api.forward import ForwardResult, forward
from rodbench.api.results import load_results, write_report

__all__ = ["DesignResult", "ForwardResult", "design", "forward", "load_results",
           "write_report"]
