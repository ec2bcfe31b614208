"""Command modules of the ``rodbench`` command line, one per command.

:data:`SUMMARIES` holds each command's one-line help, so that ``rodbench --help`` lists the
commands without importing their modules (:func:`rodbench.cli.build_parser`).
"""

from rodbench.defaults import PAPER_OUT

SUMMARIES: dict[str, str] = {
    "run": "run solvers on a problem suite",
    "reference": "run an experiment file (the reference runs) and rebuild its report",
    "report": "write the report of a run folder (or of several, merged)",
    "export": "write run folders in IOHprofiler's format (IOHanalyzer loads it)",
    "design": "find the natural shape that deforms into a target under gravity",
    "designable": "the dl/L_gb and materials with which a target can be made",
    "forward": "deform a natural shape under gravity",
    "list": "list problem families and suites, a family's instances, or solvers",
    "show": "plot a problem's target shape to a PNG",
    "paper": (f"regenerate the paper's figures (into {PAPER_OUT}; -o reports/paper --full "
              "refreshes the committed ones)"),
    "bench": "benchmark the forward models, solvers, objective and loading branch",
    "tune": "tune a solver's hyperparameters into a named preset",
}
"""Each command's one-line help, in the order ``--help`` lists them."""
